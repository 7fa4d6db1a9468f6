//! A plan someone claims solves an instance, and what else they claim about it — read from a
//! result line of this or another tool, or from a plan file — checked from scratch.
//!
//! A line needs only its `paths`; `name`, `algorithm`, `status`, `cost`, `soc`, `makespan`,
//! `lower_bound` and `trace` are checked when present, and any other field is left alone, so
//! lines written by other tools validate as they are.

use serde_json::Value;

use super::plan_text::PlanText;
use super::result_line::Status;
use crate::model::{Instance, Problem, validate_coords};

/// What a line or plan file claims.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Claim {
    /// The instance it is for, when it says.
    pub name: Option<String>,
    /// Who made it, when it says.
    pub algorithm: Option<String>,
    /// How the solve ended, when it says (absent: a plan is claimed).
    pub status: Option<Status>,
    /// The paper's cost claimed.
    pub cost: Option<u64>,
    /// The classic sum of costs claimed.
    pub soc: Option<u64>,
    /// The makespan claimed.
    pub makespan: Option<u64>,
    /// The lower bound claimed.
    pub lower_bound: Option<u64>,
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
        let field = |k: &str| obj.get(k).filter(|v| !v.is_null());
        let text = |k: &str| -> Result<Option<String>, String> {
            field(k)
                .map(|v| {
                    v.as_str()
                        .map(str::to_owned)
                        .ok_or(format!("{k}: must be a string"))
                })
                .transpose()
        };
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
        Ok(Claim {
            name: text("name")?,
            algorithm: text("algorithm")?,
            status,
            cost: count("cost")?,
            soc: count("soc")?,
            makespan: count("makespan")?,
            lower_bound: count("lower_bound")?,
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
        Ok(Claim {
            algorithm: plan.get("solver").map(str::to_owned),
            cost: count("sum_of_loss")?,
            soc: count("soc")?,
            makespan: count("makespan")?,
            paths: Some(plan.paths.clone()),
            ..Claim::default()
        })
    }
}

/// Checks `claim` against `instance` from scratch: the plan is valid under the separation
/// rule and every claimed figure is what the plan gives. `Ok` is the verdict of a valid
/// claim, `Err` says what is wrong; both start with `head` (who claims what).
pub fn check_claim(instance: &Instance, claim: &Claim, head: &str) -> Result<String, String> {
    let paths = match (claim.status, &claim.paths) {
        (Some(s), _) if s != Status::Solved => {
            return Ok(format!("{head}: no plan to check (status {})", s.as_str()));
        }
        (_, None) => return Err(format!("{head}: status solved but no paths")),
        (_, Some(p)) => p,
    };
    let m = validate_coords(instance, paths).map_err(|e| format!("{head}: {e}"))?;
    for (field, got, want) in [
        ("cost", claim.cost, m.cost),
        ("soc", claim.soc, m.soc),
        ("makespan", claim.makespan, m.makespan),
    ] {
        if let Some(got) = got
            && got != want
        {
            return Err(format!(
                "{head}: reports {field} {got}, the paths give {want}"
            ));
        }
    }
    let lb = Problem::new(instance.clone()).lower_bound();
    if claim.lower_bound.is_some() && claim.lower_bound != lb {
        return Err(format!(
            "{head}: reports lower_bound {:?}, it is {lb:?}",
            claim.lower_bound
        ));
    }
    if lb.is_some_and(|lb| m.cost < lb) {
        return Err(format!(
            "{head}: cost {} is below the lower bound {lb:?}",
            m.cost
        ));
    }
    if claim
        .trace
        .windows(2)
        .any(|w| w[1].1 >= w[0].1 || w[1].0 < w[0].0)
    {
        return Err(format!(
            "{head}: trace is not strictly improving in time order"
        ));
    }
    Ok(format!(
        "{head}: valid (cost {}, soc {}, makespan {})",
        m.cost, m.soc, m.makespan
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
}
