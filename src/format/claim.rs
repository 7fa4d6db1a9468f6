//! A plan someone claims solves an instance, and what else they claim about it — read from a
//! result line of this or another tool, or from a plan file — checked from scratch.
//!
//! A line needs only its `paths`; `name`, `algorithm`, `status`, `optimal`, `cost`, `soc`,
//! `makespan`, `lower_bound`, `first_cost`, `trace`, `num_agents`, `width`, `height`,
//! `separation` and the `objective` and `proved_by` of its `stats` are checked when present,
//! and any other field is left alone, so lines written by other tools validate as they are.
//!
//! A line is judged under the conditions it records: the plan is checked at the line's
//! `separation` (the one it was solved at, whatever the instance file says) and its trace
//! under its `objective`. A condition the checker is told (`marrt validate --separation`)
//! that disagrees with the line's is itself a finding, naming both.

use serde_json::Value;

use super::plan_text::PlanText;
use super::result_line::Status;
use crate::model::{Instance, Objective, Problem, validate_coords};

/// What a line or plan file claims.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Claim {
    /// The instance it is for, when it says.
    pub name: Option<String>,
    /// Who made it, when it says.
    pub algorithm: Option<String>,
    /// How the solve ended, when it says (absent: a plan is claimed).
    pub status: Option<Status>,
    /// What went wrong, for a line with status `error`.
    pub error: Option<String>,
    /// Whether the cost is claimed proved optimal.
    pub optimal: Option<bool>,
    /// Who proved it (`stats.proved_by` of a portfolio's line).
    pub proved_by: Option<String>,
    /// The objective the solve minimised (`stats.objective`).
    pub objective: Option<Objective>,
    /// The separation the plan was solved at.
    pub separation: Option<f64>,
    /// The number of agents recorded.
    pub num_agents: Option<u64>,
    /// The grid's width recorded.
    pub width: Option<u64>,
    /// The grid's height recorded.
    pub height: Option<u64>,
    /// The paper's cost claimed.
    pub cost: Option<u64>,
    /// The classic sum of costs claimed.
    pub soc: Option<u64>,
    /// The makespan claimed.
    pub makespan: Option<u64>,
    /// The lower bound claimed.
    pub lower_bound: Option<u64>,
    /// The objective of the first plan found, claimed.
    pub first_cost: Option<u64>,
    /// Improvements `[ms, cost]` claimed.
    pub trace: Vec<(f64, u64)>,
    /// The plan: per agent, its cells `[x, y]` per second.
    pub paths: Option<Vec<Vec<[i64; 2]>>>,
}

impl Claim {
    /// Reads a JSON line. It needs `paths`, unless its `status` says there is no plan.
    pub fn from_json_line(line: &str) -> Result<Claim, String> {
        let v: Value = serde_json::from_str(line).map_err(|e| {
            format!(
                "not a JSON object (column {}: {})",
                e.column(),
                super::instance_json::json_problem(&e)
            )
        })?;
        let obj = v.as_object().ok_or("not a JSON object")?;
        let stats = obj.get("stats").and_then(Value::as_object);
        let field = |k: &str| obj.get(k).filter(|v| !v.is_null());
        let stat = |k: &str| stats.and_then(|s| s.get(k)).filter(|v| !v.is_null());
        let string = |v: Option<&Value>, k: &str| -> Result<Option<String>, String> {
            v.map(|v| {
                v.as_str()
                    .map(str::to_owned)
                    .ok_or(format!("{k}: must be a string"))
            })
            .transpose()
        };
        let text = |k: &str| string(field(k), k);
        let count = |k: &str| -> Result<Option<u64>, String> {
            field(k)
                .map(|v| {
                    v.as_u64()
                        .ok_or(format!("{k}: must be a whole number >= 0"))
                })
                .transpose()
        };
        let status = match text("status")? {
            None => None,
            Some(s) => Some(
                serde_json::from_value::<Status>(Value::String(s.clone())).map_err(|_| {
                    format!("status: `{s}` is not solved, timeout, infeasible or error")
                })?,
            ),
        };
        let paths = match field("paths") {
            None => None,
            Some(p) => Some(
                serde_json::from_value(p.clone())
                    .map_err(|_| "paths: must be a list of paths, each a list of [x, y] cells")?,
            ),
        };
        let trace = match field("trace") {
            None => Vec::new(),
            Some(t) => serde_json::from_value(t.clone())
                .map_err(|_| "trace: must be a list of [ms, cost] pairs")?,
        };
        match (&paths, status) {
            (None, None) => return Err("no `paths`: a line must carry the plan to check".into()),
            (None, Some(Status::Solved)) => return Err("status solved but no paths".into()),
            _ => {}
        }
        let optimal = field("optimal")
            .map(|v| v.as_bool().ok_or("optimal: must be true or false"))
            .transpose()?;
        let separation = field("separation")
            .map(|v| v.as_f64().ok_or("separation: must be a number"))
            .transpose()?;
        let objective = string(stat("objective"), "stats.objective")?
            .map(|o| {
                o.parse::<Objective>()
                    .map_err(|e| format!("stats.objective: {e}"))
            })
            .transpose()?;
        Ok(Claim {
            name: text("name")?,
            algorithm: text("algorithm")?,
            status,
            error: text("error")?,
            optimal,
            proved_by: string(stat("proved_by"), "stats.proved_by")?,
            objective,
            separation,
            num_agents: count("num_agents")?,
            width: count("width")?,
            height: count("height")?,
            cost: count("cost")?,
            soc: count("soc")?,
            makespan: count("makespan")?,
            lower_bound: count("lower_bound")?,
            first_cost: count("first_cost")?,
            trace,
            paths,
        })
    }

    /// The claims of a plan file (lacam's `soc`, `makespan`, and `sum_of_loss` as the cost).
    pub fn from_plan_text(plan: &PlanText) -> Result<Claim, String> {
        let count = |k: &str| -> Result<Option<u64>, String> {
            plan.get(k)
                .map(|v| {
                    v.parse()
                        .map_err(|_| format!("{k}: `{v}` is not a whole number"))
                })
                .transpose()
        };
        // lacam writes `solved=0` and an empty solution for a run that found no plan.
        if plan.get("solved") == Some("0") {
            return Ok(Claim {
                algorithm: plan.get("solver").map(str::to_owned),
                status: Some(Status::Timeout),
                num_agents: count("agents")?,
                ..Claim::default()
            });
        }
        Ok(Claim {
            algorithm: plan.get("solver").map(str::to_owned),
            num_agents: count("agents")?,
            cost: count("sum_of_loss")?,
            soc: count("soc")?,
            makespan: count("makespan")?,
            paths: Some(plan.paths.clone()),
            ..Claim::default()
        })
    }
}

/// What a claim is checked under beyond what it records: the conditions the checker was told,
/// and what it knows of the solvers.
#[derive(Clone, Copy, Debug)]
pub struct CheckOptions {
    /// The separation the checker was told; a line recording another disagrees.
    pub separation: Option<f64>,
    /// The objective the checker was told; a line recording another disagrees.
    pub objective: Option<Objective>,
    /// Whether an algorithm of this name proves its plans optimal when it says so (`None`:
    /// not known, so its `optimal: true` is taken on trust).
    pub proves_optimality: fn(&str) -> Option<bool>,
}

impl Default for CheckOptions {
    fn default() -> CheckOptions {
        CheckOptions {
            separation: None,
            objective: None,
            proves_optimality: |_| None,
        }
    }
}

/// The verdict on one claim; every text starts with the `head` it was judged under.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    /// The plan is valid and every figure claimed about it holds.
    Valid(String),
    /// The claim has no plan to check: its status says so (`error` lines included).
    NoPlan(Status, String),
    /// The plan is not valid, or a figure claimed about it is not what the plan gives.
    Invalid(String),
    /// What the claim records disagrees with the instance or the conditions the checker was
    /// told: its number of agents, grid size, separation or objective, or an `optimal: true`
    /// it cannot back.
    Disagrees(String),
}

impl Verdict {
    /// The verdict's text.
    pub fn text(&self) -> &str {
        match self {
            Verdict::Valid(t)
            | Verdict::NoPlan(_, t)
            | Verdict::Invalid(t)
            | Verdict::Disagrees(t) => t,
        }
    }
}

/// Checks `claim` against `instance` from scratch (see [`judge`]): `Ok` for a valid plan or
/// a claim with no plan, `Err` for anything wrong; both start with `head`.
pub fn check_claim(instance: &Instance, claim: &Claim, head: &str) -> Result<String, String> {
    match judge(instance, claim, &CheckOptions::default(), head) {
        Verdict::Valid(t) | Verdict::NoPlan(_, t) => Ok(t),
        Verdict::Invalid(t) | Verdict::Disagrees(t) => Err(t),
    }
}

/// Judges `claim` against `instance` under the conditions the claim records (its separation,
/// its objective) and those `opts` was told: the recorded shape matches the instance, the plan
/// is valid under the separation rule, and every claimed figure is what the plan gives.
pub fn judge(instance: &Instance, claim: &Claim, opts: &CheckOptions, head: &str) -> Verdict {
    let disagree = |m: String| Verdict::Disagrees(format!("{head}: {m}"));
    let invalid = |m: String| Verdict::Invalid(format!("{head}: {m}"));
    if let (Some(line), Some(told)) = (claim.separation, opts.separation)
        && line != told
    {
        return disagree(format!(
            "the line records separation {line}, --separation says {told}"
        ));
    }
    if let (Some(line), Some(told)) = (claim.objective, opts.objective)
        && line != told
    {
        return disagree(format!(
            "the line records objective {line}, --objective says {told}"
        ));
    }
    let at_separation;
    let instance = match claim.separation {
        Some(s) if s != instance.separation() => match instance.with_separation(s) {
            Ok(i) => {
                at_separation = i;
                &at_separation
            }
            Err(e) => return disagree(format!("separation {s}: {e}")),
        },
        _ => instance,
    };
    let (w, h) = (instance.grid().width(), instance.grid().height());
    for (field, got, want) in [
        ("num_agents", claim.num_agents, instance.num_agents() as u64),
        ("width", claim.width, u64::from(w)),
        ("height", claim.height, u64::from(h)),
    ] {
        if let Some(got) = got
            && got != want
        {
            return disagree(format!("records {field} {got}, the instance has {want}"));
        }
    }
    let status = claim.status.unwrap_or(Status::Solved);
    if claim.optimal == Some(true) && status != Status::Solved {
        return disagree(format!(
            "claims optimal: true with status {}, which has no plan",
            status.as_str()
        ));
    }
    let paths = match (status, &claim.paths) {
        (Status::Error, _) => {
            let why = claim.error.as_deref().unwrap_or("no message");
            return Verdict::NoPlan(status, format!("{head}: error line: {why}"));
        }
        (Status::Solved, Some(p)) => p,
        (Status::Solved, None) => return invalid("status solved but no paths".into()),
        (s, _) => {
            return Verdict::NoPlan(
                s,
                format!("{head}: no plan to check (status {})", s.as_str()),
            );
        }
    };
    let m = match validate_coords(instance, paths) {
        Ok(m) => m,
        Err(e) => return invalid(format!("{e} (separation {})", instance.separation())),
    };
    for (field, got, want) in [
        ("cost", claim.cost, m.cost),
        ("soc", claim.soc, m.soc),
        ("makespan", claim.makespan, m.makespan),
    ] {
        if let Some(got) = got
            && got != want
        {
            return invalid(format!("reports {field} {got}, the paths give {want}"));
        }
    }
    let lb = Problem::new(instance.clone()).lower_bound();
    if claim.lower_bound.is_some() && claim.lower_bound != lb {
        return invalid(format!(
            "reports lower_bound {:?}, it is {lb:?}",
            claim.lower_bound
        ));
    }
    if lb.is_some_and(|lb| m.cost < lb) {
        return invalid(format!("cost {} is below the lower bound {lb:?}", m.cost));
    }
    if claim
        .trace
        .windows(2)
        .any(|w| w[1].1 >= w[0].1 || w[1].0 < w[0].0)
    {
        return invalid("trace is not strictly improving in time order".into());
    }
    if let (Some(first), Some(&(_, t0))) = (claim.first_cost, claim.trace.first())
        && first != t0
    {
        return invalid(format!(
            "reports first_cost {first}, its trace starts at {t0}"
        ));
    }
    let objective = claim.objective.or(opts.objective);
    let value = |o: Objective| match o {
        Objective::Cost => m.cost,
        Objective::Soc => m.soc,
    };
    // The trace records the objective the solve minimised; its last point is the plan returned.
    if let (Some(o), Some(&(_, last))) = (objective, claim.trace.last())
        && last != value(o)
    {
        return invalid(format!(
            "the trace ends at {last}, but the plan's {o} (the line's objective) is {}",
            value(o)
        ));
    }
    if claim.optimal == Some(true) {
        let at_bound = lb == Some(value(objective.unwrap_or(Objective::Cost)));
        let proves = |a: &str| (opts.proves_optimality)(a);
        let prover = claim.algorithm.as_deref().and_then(proves);
        let proved_by = claim.proved_by.as_deref().and_then(proves);
        if !at_bound && prover == Some(false) && proved_by != Some(true) {
            return disagree(format!(
                "claims optimal: true, but its {} {} is above the lower bound {} and `{}` \
                 proves no optimum{}",
                objective.unwrap_or(Objective::Cost),
                value(objective.unwrap_or(Objective::Cost)),
                lb.map_or("(none)".to_owned(), |b| b.to_string()),
                claim.algorithm.as_deref().unwrap_or_default(),
                claim
                    .proved_by
                    .as_deref()
                    .map_or(String::new(), |p| format!(
                        " (nor does `{p}`, its proved_by)"
                    ))
            ));
        }
    }
    Verdict::Valid(format!(
        "{head}: valid (cost {}, soc {}, makespan {}) at separation {}",
        m.cost,
        m.soc,
        m.makespan,
        instance.separation()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_foreign_line_needs_only_paths() {
        let c = Claim::from_json_line(r#"{"name": "x", "paths": [[[0, 0], [1, 0]]]}"#).unwrap();
        assert_eq!(c.name.as_deref(), Some("x"));
        assert_eq!(c.paths, Some(vec![vec![[0, 0], [1, 0]]]));
        let c = Claim::from_json_line(r#"{"paths": [[[0, 0]]], "tool": {"v": 2}}"#).unwrap();
        assert_eq!(c.name, None);
        let e = |l: &str| Claim::from_json_line(l).unwrap_err();
        assert!(e(r#"{"name": "x"}"#).contains("no `paths`"));
        assert!(e(r#"{"paths": [[0, 0]]}"#).starts_with("paths: must be"));
        assert!(e(r#"{"paths": [], "cost": -1}"#).starts_with("cost: must be"));
        assert!(e(r#"{"paths": [], "status": "done"}"#).contains("`done` is not solved"));
        assert!(e("nonsense").contains("bare word"));
        assert!(Claim::from_json_line(r#"{"status": "timeout", "paths": null}"#).is_ok());
    }
    /// A 3×2 open grid with one agent crossing the first row.
    fn corridor() -> Instance {
        let grid = crate::format::parse_map("type octile\nheight 2\nwidth 3\nmap\n...\n...\n", "m")
            .unwrap();
        Instance::from_coords("c", std::sync::Arc::new(grid), &[([0, 0], [2, 0])], 0.8).unwrap()
    }

    #[test]
    fn an_optimal_claim_above_the_bound_needs_a_prover() {
        // Cost 4 (a detour through the second row), lower bound 2.
        let line = |alg: &str, proved_by: &str| {
            format!(
                r#"{{"algorithm": "{alg}", "status": "solved", "optimal": true, "cost": 4,
                "paths": [[[0,0],[0,1],[1,1],[2,1],[2,0]]], "stats": {{"proved_by": {proved_by}}}}}"#
            )
            .replace('\n', " ")
        };
        let opts = CheckOptions {
            proves_optimality: |a| match a {
                "cbs" => Some(true),
                "pp" | "auto" => Some(false),
                _ => None,
            },
            ..CheckOptions::default()
        };
        let judge_line =
            |l: String| judge(&corridor(), &Claim::from_json_line(&l).unwrap(), &opts, "c");
        assert!(matches!(judge_line(line("cbs", "null")), Verdict::Valid(_)));
        assert!(matches!(
            judge_line(line("auto", r#""cbs""#)),
            Verdict::Valid(_)
        ));
        assert!(matches!(
            judge_line(line("other-tool", "null")),
            Verdict::Valid(_)
        ));
        for l in [line("pp", "null"), line("auto", r#""pp""#)] {
            let v = judge_line(l);
            assert!(
                matches!(&v, Verdict::Disagrees(t) if t.contains("cost 4 is above the lower bound 2")),
                "{v:?}"
            );
        }
    }
}
