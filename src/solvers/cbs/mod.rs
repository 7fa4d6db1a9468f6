//! Conflict-Based Search (Sharon et al. 2015) with the improvements of ICBS and CBSH, under
//! the project's separation rule and both objectives.
//!
//! The one idea: plan each agent alone and resolve the conflicts between their paths lazily,
//! one at a time, by branching on which of the two agents gives way (a constraint tree).
//! Conflicts are whatever [`crate::SeparationRule`] says — vertex, swap and, at separation
//! 0.8, the right-angle following conflict — so constraints forbid *moves* ("agent i may not
//! go from a to b during step t") and, where a shared cell is the cause, cells.
//!
//! - [`constraint`] — the constraints and the per-agent table the low level queries;
//! - [`conflict`] — conflict detection between two paths and the split (proved complete by an
//!   exhaustive test);
//! - [`cat`] — the conflict-avoidance table for low-level tie-breaking;
//! - [`low_level`] — space-time A* for one agent;
//! - [`mdd`] — which times every optimal path of an agent shares one cell (cardinality);
//! - [`heuristic`] — minimum vertex cover for the CG heuristic;
//! - [`high_level`] — the best-first search over the constraint tree.
//!
//! CBS is optimal: the first conflict-free node it takes is proved optimal. It proves
//! infeasibility only when the constraint tree runs out, which is rare: on an instance with no
//! plan (two agents that must swap in a dead-end corridor) the tree is infinite under either
//! objective, and the search ends at the time limit or node cap.

pub mod cat;
pub mod conflict;
pub mod constraint;
pub mod heuristic;
pub mod high_level;
pub mod low_level;
pub mod mdd;

use crate::model::Problem;
use crate::solver::{Objective, Param, Run, Settings, SolveError, Solver};

use high_level::{End, Options, Search};

/// Conflict-Based Search, registered as `cbs`.
pub struct Cbs;

const PARAMS: &[Param] = &[
    Param {
        name: "prioritize",
        default: "true",
        help: "split cardinal, then semi-cardinal conflicts first (classified with MDDs)",
    },
    Param {
        name: "bypass",
        default: "true",
        help: "adopt a child's path when it costs no more and has fewer conflicts",
    },
    Param {
        name: "heuristic",
        default: "cg",
        help: "high-level heuristic: `none` or `cg` (min vertex cover of cardinal conflicts)",
    },
    Param {
        name: "cat",
        default: "true",
        help: "break low-level ties by fewest conflicts with the other agents' paths",
    },
];

impl Cbs {
    /// The options `settings` asks for.
    pub fn options(settings: &Settings) -> Result<Options, SolveError> {
        let heuristic: String = settings.param("heuristic", "cg".to_string())?;
        let cg = match heuristic.as_str() {
            "cg" => true,
            "none" => false,
            other => {
                return Err(SolveError::Settings(format!(
                    "parameter `heuristic`: unknown value `{other}` (known: none, cg)"
                )));
            }
        };
        Ok(Options {
            prioritize: settings.param("prioritize", true)?,
            bypass: settings.param("bypass", true)?,
            cg,
            cat: settings.param("cat", true)?,
        })
    }
}

impl Solver for Cbs {
    fn name(&self) -> &'static str {
        "cbs"
    }

    fn description(&self) -> &'static str {
        "Conflict-Based Search (optimal; ICBS cardinal conflicts, bypass, CG heuristic)"
    }

    fn capabilities(&self) -> crate::solver::Capabilities {
        crate::solver::Capabilities {
            proves_optimality: true,
            meant_for: (1, 128),
            ..crate::solver::Capabilities::DEFAULT
        }
    }

    fn params(&self) -> &'static [Param] {
        PARAMS
    }

    fn objectives(&self) -> &'static [Objective] {
        &[Objective::Cost, Objective::Soc]
    }

    fn solve(&self, problem: &Problem, settings: &Settings, run: &Run) -> Result<(), SolveError> {
        let opts = Cbs::options(settings)?;
        let mut search = Search::new(problem, settings.objective, opts);
        match search.run(run, settings.max_nodes, settings.max_iterations)? {
            End::Optimal | End::Stopped => {}
            End::Exhausted => run.prove_infeasible(),
        }
        Ok(())
    }
}
