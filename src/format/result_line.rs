//! The result line: one JSON object per solve, written by every solver and front end.
//!
//! ```json
//! {"name": "paper-30x30-n05-017", "algorithm": "ismarrt", "status": "solved",
//!  "optimal": false, "cost": 141, "soc": 143, "makespan": 44, "lower_bound": 137,
//!  "first_cost": 152, "first_solution_ms": 0.41, "best_solution_ms": 212.7, "time_ms": 5000.3,
//!  "paths": [[[0, 0], [1, 0], "..."], "..."], "trace": [[0.41, 152], [3.2, 147], [212.7, 141]],
//!  "seed": 1, "num_agents": 5, "width": 30, "height": 30, "separation": 0.8,
//!  "stats": {"iterations": 81234, "tree_vertices": 40211}, "error": null}
//! ```
//!
//! - `status`: `solved` (a valid plan is in `paths`), `timeout` (none found within the
//!   limits), `infeasible` (proved to have none; an unreachable goal is reported at once by
//!   every solver) or `error` (bad input or an internal failure; `error` says what).
//! - `cost`, `soc`, `makespan`, `lower_bound`: the metrics of [`crate::model`]'s
//!   [costs](crate::model#costs), recomputed by the validator from `paths`.
//! - `optimal` is true only when proved: the cost equals the lower bound, or an optimal
//!   search finished.
//! - `first_cost` and `first_solution_ms` describe the first plan found,
//!   `best_solution_ms` when the returned one was found, `time_ms` the whole solve;
//!   `trace` lists every improvement `[ms, cost]`, cost strictly falling.
//! - `paths`: per agent, its cell `[x, y]` at each second, ending at its goal.
//! - `stats`: the solver's settings and counters.
//! - `id` (an input's `id`), `label` (a job configuration's), `key` (a batch task's
//!   identity, for `--resume`) and `map` and `scen` (a Moving AI instance's file stems)
//!   appear when given. Absent values are `null`, never a made-up
//!   number.
//!
//! Every plan has passed the validator before its line is written; a plan that fails is an
//! `error` line. One struct, [`SolveResult`], is serialised the same way everywhere and read
//! back by the validator, `--resume` and the report.

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

/// How a solve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// A valid plan is in `paths`.
    Solved,
    /// No plan was found within the limits.
    Timeout,
    /// Proved to have no plan.
    Infeasible,
    /// Bad input or an internal failure; `error` says what.
    Error,
}

impl Status {
    /// The status as written in result lines.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Solved => "solved",
            Status::Timeout => "timeout",
            Status::Infeasible => "infeasible",
            Status::Error => "error",
        }
    }
}

/// One result line.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SolveResult {
    /// The input line's `id`, echoed when given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub id: Option<Value>,
    /// The instance's name.
    pub name: String,
    /// A Moving AI instance's map: the `.map` file's stem (`random-32-32-10`), known even
    /// when the file is missing. Absent for other instances.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub map: Option<String>,
    /// A Moving AI instance's scenario: the `.scen` file's stem
    /// (`random-32-32-10-random-1`). Absent for other instances.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scen: Option<String>,
    /// The task's identity in a batch (`marrt batch`, `marrt run`): what `--resume` matches
    /// to skip work already done. Absent for `solve` and `stream`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub key: Option<String>,
    /// The solver configuration's label (job files), when given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub label: Option<String>,
    /// The solver's name.
    pub algorithm: String,
    /// How the solve ended.
    pub status: Status,
    /// True only when the returned cost is proved optimal.
    pub optimal: bool,
    /// The paper's cost of the returned plan.
    pub cost: Option<u64>,
    /// Its classic sum of costs.
    pub soc: Option<u64>,
    /// Its makespan.
    pub makespan: Option<u64>,
    /// The lower bound (see [the costs](crate::model#costs)); `null` when infeasible or
    /// unreadable.
    pub lower_bound: Option<u64>,
    /// The cost of the first plan found.
    pub first_cost: Option<u64>,
    /// When the first plan was found, ms since the solve began.
    pub first_solution_ms: Option<f64>,
    /// When the returned plan was found.
    pub best_solution_ms: Option<f64>,
    /// The whole solve's time.
    pub time_ms: f64,
    /// The plan: per agent, its cells `[x, y]` per second.
    pub paths: Option<Vec<Vec<[i64; 2]>>>,
    /// Every improvement `[ms, cost]`, cost strictly falling.
    pub trace: Vec<(f64, u64)>,
    /// The master seed.
    pub seed: u64,
    /// Number of agents of the instance.
    #[serde(default)]
    pub num_agents: Option<usize>,
    /// Width of the instance's grid.
    #[serde(default)]
    pub width: Option<u32>,
    /// Height of the instance's grid.
    #[serde(default)]
    pub height: Option<u32>,
    /// The instance's separation (see [`crate::model::separation`]): results of one scenario
    /// at two separations stay apart.
    #[serde(default)]
    pub separation: Option<f64>,
    /// The solver's settings and counters.
    pub stats: Map<String, Value>,
    /// What went wrong, for `status: "error"`.
    pub error: Option<String>,
}

impl SolveResult {
    /// An empty result (status `timeout`, nothing found yet) for `name` solved by `algorithm`.
    pub fn new(name: &str, algorithm: &str, seed: u64) -> SolveResult {
        SolveResult {
            id: None,
            name: name.to_owned(),
            map: None,
            scen: None,
            key: None,
            label: None,
            algorithm: algorithm.to_owned(),
            status: Status::Timeout,
            optimal: false,
            cost: None,
            soc: None,
            makespan: None,
            lower_bound: None,
            first_cost: None,
            first_solution_ms: None,
            best_solution_ms: None,
            time_ms: 0.0,
            paths: None,
            trace: Vec::new(),
            seed,
            num_agents: None,
            width: None,
            height: None,
            separation: None,
            stats: Map::new(),
            error: None,
        }
    }

    /// An error result: the input could not be solved at all.
    pub fn error(
        name: &str,
        algorithm: &str,
        seed: u64,
        message: impl Into<String>,
    ) -> SolveResult {
        let mut r = SolveResult::new(name, algorithm, seed);
        r.status = Status::Error;
        r.error = Some(message.into());
        r
    }

    /// The line as compact JSON (no trailing newline).
    pub fn to_json_line(&self) -> String {
        serde_json::to_string(self).expect("a result always serialises")
    }

    /// Reads a result line.
    pub fn from_json_line(line: &str) -> Result<SolveResult, serde_json::Error> {
        serde_json::from_str(line)
    }
}
