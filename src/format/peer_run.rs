//! A run of another MAPF solver read back from its output file, so its plans can be validated
//! and reported beside marrt's: lacam's and lacam3's `result.txt`, and the path files of
//! CBSH2-RTC and MAPF-LNS2.
//!
//! - **lacam / lacam3** write a [plan file](super::plan_text): `key=value` lines — `agents=`,
//!   `map_file=` (the map's file name, without its directory), `solver=`, `solved=` (1 or 0),
//!   `soc=`, `sum_of_loss=` (this project's `cost`), `makespan=`, `comp_time=` (ms, the
//!   whole run), `seed=`, `starts=` and `goals=` (`(x,y),` per agent), and lacam3 alone
//!   `comp_time_initial_solution=` (ms to its first plan, `-1` for none) — then `solution=`
//!   and one `t:(x,y),(x,y),...` line per time step. An unsolved run has `solved=0` and an
//!   empty solution. The file names no scenario: the scenario is found by its agents.
//! - **CBSH2-RTC / MAPF-LNS2** (`--outputPaths`) write one line per agent,
//!   `Agent i: (row,col)->(row,col)->...->`, cells as **row, column — that is y, x** — and
//!   nothing else: no map, no times. Each path starts at its agent's start and ends at its
//!   goal.
//!
//! Both kinds describe the classic problem: vertex and swap conflicts only, which is
//! separation 0.5 in this project's rule ([`PEER_SEPARATION`]).

use super::error::FormatError;
use super::plan_text::{PlanText, parse_plan_text};

/// The separation the peers' plans are solved and validated at: the classic MAPF conflicts
/// (two agents on one cell, two agents swapping along one edge) are exactly this project's
/// rule at 0.5.
pub const PEER_SEPARATION: f64 = 0.5;

/// Which tool wrote a run, as the report names its series.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PeerKind {
    /// lacam (Okumura, AAAI 2023): a plan file without `comp_time_initial_solution`.
    Lacam,
    /// lacam3 (Okumura, AAMAS 2024): a plan file with `comp_time_initial_solution`.
    Lacam3,
    /// A CBSH2-RTC or MAPF-LNS2 path file (the two write the same format).
    PathFile,
}

impl PeerKind {
    /// The tool's name.
    pub fn name(self) -> &'static str {
        match self {
            PeerKind::Lacam => "lacam",
            PeerKind::Lacam3 => "lacam3",
            PeerKind::PathFile => "paths",
        }
    }
}

/// One peer run: what it solved and what it found.
#[derive(Clone, Debug, PartialEq)]
pub struct PeerRun {
    /// The tool that wrote it.
    pub kind: PeerKind,
    /// The map's file name the run names (`map_file=`), when it does.
    pub map_file: Option<String>,
    /// Its number of agents.
    pub agents: usize,
    /// The agents' starts and goals `[x, y]`, in agent order.
    pub endpoints: Vec<([i64; 2], [i64; 2])>,
    /// The plan, per agent its cells `[x, y]` per time step; `None` when the run found none.
    pub paths: Option<Vec<Vec<[i64; 2]>>>,
    /// The whole run's time, ms, when recorded.
    pub time_ms: Option<f64>,
    /// When the first plan was found, ms, when recorded.
    pub first_solution_ms: Option<f64>,
    /// The seed it was run with, when recorded.
    pub seed: Option<u64>,
    /// The costs it reports: `(cost, soc, makespan)` (lacam's `sum_of_loss`, `soc`,
    /// `makespan`), each when present.
    pub claimed: (Option<u64>, Option<u64>, Option<u64>),
}

/// Reads a peer's output file, if it is one: `Ok(None)` for text that is neither a plan
/// file nor a path file (a result-lines file, say); `source` names it in errors.
pub fn parse_peer_run(text: &str, source: &str) -> Result<Option<PeerRun>, FormatError> {
    let first = text.lines().map(str::trim).find(|l| !l.is_empty());
    match first {
        Some(l) if l.starts_with("Agent ") => parse_path_file(text, source).map(Some),
        Some(l) if !l.starts_with('{') && text.lines().any(|l| l.trim() == "solution=") => {
            let plan = parse_plan_text(text, source)?;
            from_plan_text(&plan, source).map(Some)
        }
        _ => Ok(None),
    }
}

/// The run a lacam or lacam3 plan file describes.
pub fn from_plan_text(plan: &PlanText, source: &str) -> Result<PeerRun, FormatError> {
    let field = |key: &str| {
        plan.get(key).ok_or_else(|| {
            FormatError::whole(source, format!("no `{key}=` line: not lacam's result.txt"))
        })
    };
    let number = |key: &str| -> Result<Option<f64>, FormatError> {
        plan.get(key)
            .map(|v| {
                v.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| {
                        FormatError::whole(source, format!("{key}: `{v}` is not a number"))
                    })
            })
            .transpose()
    };
    let count = |key: &str| -> Result<Option<u64>, FormatError> {
        plan.get(key)
            .map(|v| {
                v.parse::<u64>().map_err(|_| {
                    FormatError::whole(source, format!("{key}: `{v}` is not a whole number"))
                })
            })
            .transpose()
    };
    let agents = field("agents")?;
    let agents: usize = agents.parse().map_err(|_| {
        FormatError::whole(source, format!("agents: `{agents}` is not a whole number"))
    })?;
    let solved = match field("solved")? {
        "1" => true,
        "0" => false,
        v => {
            return Err(FormatError::whole(
                source,
                format!("solved: `{v}` is neither 1 nor 0"),
            ));
        }
    };
    let cells = |key: &str| -> Result<Vec<[i64; 2]>, FormatError> {
        super::plan_text::parse_row(field(key)?)
            .map_err(|e| FormatError::whole(source, format!("{key}: {e}")))
    };
    let (starts, goals) = (cells("starts")?, cells("goals")?);
    if starts.len() != agents || goals.len() != agents {
        return Err(FormatError::whole(
            source,
            format!(
                "agents={agents}, but {} starts and {} goals",
                starts.len(),
                goals.len()
            ),
        ));
    }
    let paths = match (solved, plan.paths.is_empty()) {
        (false, _) => None,
        (true, true) => {
            return Err(FormatError::whole(source, "solved=1 but no solution"));
        }
        (true, false) => Some(plan.paths.clone()),
    };
    let lacam3 = plan.get("comp_time_initial_solution").is_some();
    Ok(PeerRun {
        kind: if lacam3 {
            PeerKind::Lacam3
        } else {
            PeerKind::Lacam
        },
        map_file: plan.get("map_file").map(str::to_owned),
        agents,
        endpoints: starts.into_iter().zip(goals).collect(),
        time_ms: number("comp_time")?,
        // lacam is not anytime: its one plan is its first. lacam3 writes -1 for none.
        first_solution_ms: if !solved {
            None
        } else if lacam3 {
            number("comp_time_initial_solution")?.filter(|t| *t >= 0.0)
        } else {
            number("comp_time")?
        },
        seed: count("seed")?,
        claimed: if solved {
            (count("sum_of_loss")?, count("soc")?, count("makespan")?)
        } else {
            (None, None, None)
        },
        paths,
    })
}

/// Reads a CBSH2-RTC / MAPF-LNS2 path file: `Agent i: (row,col)->...`, agents numbered from 0
/// in order, each path non-empty.
pub fn parse_path_file(text: &str, source: &str) -> Result<PeerRun, FormatError> {
    let mut paths: Vec<Vec<[i64; 2]>> = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let at = |m: String| FormatError::line(source, i + 1, m);
        let rest = line
            .strip_prefix("Agent ")
            .and_then(|r| r.split_once(':'))
            .ok_or_else(|| at("expected `Agent i: (row,col)->(row,col)->...`".into()))?;
        let (id, cells) = rest;
        if id.trim().parse::<usize>().ok() != Some(paths.len()) {
            return Err(at(format!(
                "expected agent {}, found `{}`",
                paths.len(),
                id.trim()
            )));
        }
        let mut path = Vec::new();
        for cell in cells.split("->").map(str::trim).filter(|c| !c.is_empty()) {
            let inner = cell
                .strip_prefix('(')
                .and_then(|c| c.strip_suffix(')'))
                .ok_or_else(|| at(format!("expected `(row,col)`, found `{cell}`")))?;
            let coords: Vec<Option<i64>> =
                inner.split(',').map(|v| v.trim().parse().ok()).collect();
            match coords.as_slice() {
                [Some(row), Some(col)] => path.push([*col, *row]),
                _ => {
                    return Err(at(format!(
                        "`{cell}`: expected two whole numbers, (row,col)"
                    )));
                }
            }
        }
        if path.is_empty() {
            return Err(at(format!("agent {}: an empty path", paths.len())));
        }
        paths.push(path);
    }
    if paths.is_empty() {
        return Err(FormatError::whole(
            source,
            "no `Agent i:` line: not a path file",
        ));
    }
    Ok(PeerRun {
        kind: PeerKind::PathFile,
        map_file: None,
        agents: paths.len(),
        endpoints: paths.iter().map(|p| (p[0], p[p.len() - 1])).collect(),
        paths: Some(paths),
        time_ms: None,
        first_solution_ms: None,
        seed: None,
        claimed: (None, None, None),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_lacam3_solved_and_unsolved() {
        let solved = "agents=2\nmap_file=m.map\nsolver=planner\nsolved=1\nsoc=3\nmakespan=2\n\
                      sum_of_loss=3\ncomp_time=40\nseed=0\ncomp_time_initial_solution=4\n\
                      starts=(0,0),(2,1),\ngoals=(1,0),(2,0),\nsolution=\n0:(0,0),(2,1),\n\
                      1:(1,0),(2,0),\n";
        let r = parse_peer_run(solved, "r.txt").unwrap().unwrap();
        assert_eq!(r.kind, PeerKind::Lacam3);
        assert_eq!(r.map_file.as_deref(), Some("m.map"));
        assert_eq!(r.endpoints, vec![([0, 0], [1, 0]), ([2, 1], [2, 0])]);
        assert_eq!((r.time_ms, r.first_solution_ms), (Some(40.0), Some(4.0)));
        assert_eq!(r.claimed, (Some(3), Some(3), Some(2)));
        let unsolved = solved.replace("solved=1", "solved=0").replace(
            "comp_time_initial_solution=4",
            "comp_time_initial_solution=-1",
        );
        let unsolved = unsolved.split("solution=\n0:").next().unwrap().to_owned() + "solution=\n";
        let r = parse_peer_run(&unsolved, "r.txt").unwrap().unwrap();
        assert_eq!((r.paths, r.first_solution_ms), (None, None));
        let lacam = solved.replace("comp_time_initial_solution=4\n", "");
        let r = parse_peer_run(&lacam, "r.txt").unwrap().unwrap();
        assert_eq!((r.kind, r.first_solution_ms), (PeerKind::Lacam, Some(40.0)));
        let e = |t: String| parse_peer_run(&t, "r.txt").unwrap_err().to_string();
        assert!(e(solved.replace("agents=2", "agents=3")).contains("agents=3, but 2 starts"));
        assert!(e(solved.replace("solved=1", "solved=yes")).contains("solved: `yes`"));
        assert!(e(solved.replace("agents=2\n", "")).contains("no `agents=` line"));
        assert_eq!(parse_peer_run("{\"name\": 1}\n", "r").unwrap(), None);
    }

    #[test]
    fn reads_path_files_as_row_col() {
        let text = "Agent 0: (0,0)->(0,1)->(1,1)->\nAgent 1: (2,3)->\n";
        let r = parse_peer_run(text, "p.txt").unwrap().unwrap();
        assert_eq!(r.kind, PeerKind::PathFile);
        // (row, col) = (y, x).
        assert_eq!(
            r.paths,
            Some(vec![vec![[0, 0], [1, 0], [1, 1]], vec![[3, 2]]])
        );
        assert_eq!(r.endpoints, vec![([0, 0], [1, 1]), ([3, 2], [3, 2])]);
        let e = |t: &str| parse_path_file(t, "p.txt").unwrap_err().to_string();
        assert_eq!(
            e("Agent 1: (0,0)->\n"),
            "p.txt:1: expected agent 0, found `1`"
        );
        assert!(e("Agent 0: (0,0)->(x,1)->\n").contains("expected two whole numbers"));
        assert!(e("Agent 0: \n").contains("empty path"));
        assert!(e("Agent 0: (0,0)->\nnonsense\n").starts_with("p.txt:2:"));
    }
}
