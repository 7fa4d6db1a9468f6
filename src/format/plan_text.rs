//! The plan file of the field's MAPF tools: lacam's output, which Kei18's mapf-visualizer
//! reads.
//!
//! A header of `key=value` lines (`agents=`, `map_file=`, `solver=`, `soc=`, `makespan=`,
//! `sum_of_loss=`, `starts=`, `goals=`, …), then `solution=` and one line per time step,
//! `t:(x,y),(x,y),...,` with every agent's cell in agent order. The visualizer reads only the
//! lines holding `:(`; a pose may carry an orientation, `(x,y,X_PLUS),`, which is read and
//! ignored. lacam's `sum_of_loss` (a step counts unless the agent waits on its goal) is this
//! project's `cost`, and its `soc` and `makespan` are this project's.

use super::error::FormatError;

/// A plan file read back: its header fields in file order, and one path per agent.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlanText {
    /// The `key=value` lines before `solution=`.
    pub header: Vec<(String, String)>,
    /// Per agent, its cell `[x, y]` at every time step.
    pub paths: Vec<Vec<[i64; 2]>>,
}

impl PlanText {
    /// The header value of `key`, if present.
    pub fn get(&self, key: &str) -> Option<&str> {
        self.header
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }
}

/// Writes `paths` (per agent, its cells per second; shorter paths rest on their last cell) as
/// a plan file, with `header` lines first. Every path must be non-empty.
pub fn write_plan_text(header: &[(&str, String)], paths: &[Vec<[i64; 2]>]) -> String {
    let mut s = String::new();
    for (k, v) in header {
        s.push_str(&format!("{k}={v}\n"));
    }
    let row = |cells: &mut dyn Iterator<Item = [i64; 2]>| {
        cells
            .map(|[x, y]| format!("({x},{y}),"))
            .collect::<String>()
    };
    s.push_str(&format!(
        "starts={}\n",
        row(&mut paths.iter().map(|p| p[0]))
    ));
    s.push_str(&format!(
        "goals={}\n",
        row(&mut paths.iter().map(|p| p[p.len() - 1]))
    ));
    s.push_str("solution=\n");
    let horizon = paths.iter().map(Vec::len).max().unwrap_or(0);
    for t in 0..horizon {
        let mut cells = paths.iter().map(|p| p[t.min(p.len() - 1)]);
        s.push_str(&format!("{t}:{}\n", row(&mut cells)));
    }
    s
}

/// Reads a plan file; `source` names it in errors. Needs `solution=` and at least one time
/// step, every step with the same number of agents, numbered `0, 1, 2, …` — unless the header
/// says `solved=0` (a run that found no plan), whose solution is empty.
pub fn parse_plan_text(text: &str, source: &str) -> Result<PlanText, FormatError> {
    let mut header = Vec::new();
    let mut lines = text.lines().enumerate();
    let mut found = false;
    for (i, line) in lines.by_ref() {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let Some((k, v)) = line.split_once('=') else {
            return Err(FormatError::line(
                source,
                i + 1,
                "expected a `key=value` header line or `solution=`",
            ));
        };
        if k.trim() == "solution" {
            found = true;
            break;
        }
        header.push((k.trim().to_owned(), v.trim().to_owned()));
    }
    if !found {
        return Err(FormatError::whole(
            source,
            "no `solution=` line: not a plan file (lacam's output format)",
        ));
    }
    let mut paths: Vec<Vec<[i64; 2]>> = Vec::new();
    let mut steps = 0usize;
    for (i, line) in lines {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let at = |m: String| FormatError::line(source, i + 1, m);
        let (t, rest) = line
            .split_once(':')
            .ok_or_else(|| at("expected `t:(x,y),(x,y),...`".into()))?;
        if t.trim().parse::<usize>().ok() != Some(steps) {
            return Err(at(format!("expected time step {steps}, found `{t}`")));
        }
        let cells = parse_row(rest).map_err(at)?;
        if steps == 0 {
            if cells.is_empty() {
                return Err(at("a time step with no agents".into()));
            }
            paths = cells.iter().map(|&c| vec![c]).collect();
        } else if cells.len() != paths.len() {
            return Err(at(format!(
                "{} agents at this step, {} at step 0",
                cells.len(),
                paths.len()
            )));
        } else {
            for (p, c) in paths.iter_mut().zip(cells) {
                p.push(c);
            }
        }
        steps += 1;
    }
    let plan = PlanText { header, paths };
    if steps == 0 && plan.get("solved") != Some("0") {
        return Err(FormatError::whole(
            source,
            "`solution=` is followed by no time step (and the header does not say `solved=0`)",
        ));
    }
    Ok(plan)
}

/// `(x,y),(x,y,ORIENTATION),` → the cells.
pub(super) fn parse_row(text: &str) -> Result<Vec<[i64; 2]>, String> {
    let mut out = Vec::new();
    let mut rest = text.trim();
    while !rest.is_empty() {
        let inner = rest
            .strip_prefix('(')
            .and_then(|r| r.split_once(')'))
            .ok_or_else(|| format!("expected `(x,y),` at `{}`", head(rest)))?;
        let (pose, after) = inner;
        let mut parts = pose.split(',').map(str::trim);
        let coord = |p: Option<&str>| {
            p.and_then(|v| v.parse::<i64>().ok())
                .ok_or_else(|| format!("`({pose})`: coordinates must be whole numbers"))
        };
        let (x, y) = (coord(parts.next())?, coord(parts.next())?);
        if parts.count() > 1 {
            return Err(format!("`({pose})`: expected (x,y) or (x,y,ORIENTATION)"));
        }
        out.push([x, y]);
        rest = after.trim_start();
        rest = rest.strip_prefix(',').unwrap_or(rest).trim_start();
    }
    Ok(out)
}

/// The first few characters of `text`, for a message.
fn head(text: &str) -> String {
    text.chars().take(12).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_lacams_output() {
        let text = "agents=2\nmap_file=random-32-32-20.map\nsolver=planner\nsolved=1\nsoc=3\n\
                    starts=(0,0),(2,1),\ngoals=(1,0),(2,0),\nsolution=\n\
                    0:(0,0),(2,1),\n1:(1,0),(2,0,Y_MINUS),\n";
        let p = parse_plan_text(text, "p.txt").unwrap();
        assert_eq!(p.get("map_file"), Some("random-32-32-20.map"));
        assert_eq!(p.get("soc"), Some("3"));
        assert_eq!(p.paths, vec![vec![[0, 0], [1, 0]], vec![[2, 1], [2, 0]]]);
    }

    #[test]
    fn writes_what_it_reads_with_short_paths_resting() {
        let paths = vec![vec![[0, 0], [1, 0], [2, 0]], vec![[0, 1]]];
        let text = write_plan_text(&[("agents", "2".into())], &paths);
        assert!(text.contains("solution=\n0:(0,0),(0,1),\n1:(1,0),(0,1),\n2:(2,0),(0,1),\n"));
        let back = parse_plan_text(&text, "p").unwrap();
        assert_eq!(back.paths[0], paths[0]);
        assert_eq!(back.paths[1], vec![[0, 1]; 3]);
    }

    #[test]
    fn errors_name_the_line() {
        let e = |t: &str| parse_plan_text(t, "p.txt").unwrap_err().to_string();
        assert_eq!(
            e("soc=1\n"),
            "p.txt: no `solution=` line: not a plan file (lacam's output format)"
        );
        assert_eq!(
            e("solution=\n0:(0,0),\n2:(1,0),\n"),
            "p.txt:3: expected time step 1, found `2`"
        );
        assert!(e("solution=\n0:(0,0),\n1:(1,0),(1,1),\n").starts_with("p.txt:3: 2 agents"));
        assert!(e("solution=\n0:(a,0),\n").contains("whole numbers"));
        assert!(e("solution=\n").contains("no time step"));
        assert!(e("solved=1\nsolution=\n").contains("no time step"));
        let unsolved = parse_plan_text("agents=3\nsolved=0\nsoc=0\nsolution=\n", "p").unwrap();
        assert!(unsolved.paths.is_empty());
        assert!(e("junk\n").starts_with("p.txt:1:"));
    }
}
