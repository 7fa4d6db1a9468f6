//! Conflict-Based Search (Sharon et al. 2015) with the improvements of ICBS and CBSH, under
//! the project's separation rule and both objectives.
//!
//! Plan each agent alone and resolve the conflicts between their paths lazily,
//! one at a time, by branching on which of the two agents gives way (a constraint tree).
//! Conflicts are whatever [`crate::model::SeparationRule`] says — vertex, swap and, at separation
//! 0.8, the right-angle following conflict — so constraints forbid *moves* ("agent i may not
//! go from a to b during step t") and, where a shared cell is the cause, cells.
//!
//! - [`constraint`] — the constraints and the per-agent table the low level queries;
//! - [`conflict`] — conflict detection between two paths and the split (proved complete by an
//!   exhaustive test);
//! - the low level is the space-time planner ([`crate::search::spacetime`]) in A* mode under
//!   a [`constraint::ConstraintTable`], ties broken by a [`crate::search::spacetime::PathTable`]
//!   of the other agents' paths (the conflict-avoidance table), kept in sync from node to node
//!   by swapping only the paths that differ; a path may end on its goal only after the last
//!   constraint there, and time is folded once every constraint is past, so "no path" is a
//!   sound answer;
//! - [`mdd`] — which times every optimal path of an agent shares one cell (cardinality);
//! - [`heuristic`] — minimum vertex cover for the CG heuristic;
//! - [`high_level`] — the best-first search over the constraint tree.
//!
//! CBS is optimal: the first conflict-free node it takes is proved optimal. It proves
//! infeasibility only when the constraint tree runs out, which is rare: on an instance with no
//! plan (two agents that must swap in a dead-end corridor) the tree is infinite under either
//! objective, and the search ends at the time limit or node cap.
//!
//! Known limits: the rectangle, corridor and target symmetries are not reasoned about, so
//! CBS stalls where they abound (room-32-32-4 beyond 13 agents, the warehouse beyond about
//! 50), and at separation 0.8 on "staircase" right-angle conflicts.
//!
//! What each improvement buys, as the largest k proved optimal within 1 s on
//! `random-32-32-10` (even-1, separation 0.5, `soc`): all on, 66; without cardinal
//! prioritisation, 42; without the conflict-avoidance table, 42; without bypass, 63 (3.5× the
//! constraint-tree nodes on k = 1..42); without CG, 65 (CG halves the nodes on room-32-32-4
//! and random-32-32-20); plain CBS, the first three off, 42
//! (`docs/reports/2026-12-14-optimal-searches/`; `cargo test --release --test cbs_measure --
//! --ignored --nocapture`).

pub mod conflict;
pub mod constraint;
pub mod heuristic;
pub mod high_level;
pub mod mdd;

use crate::model::{Objective, Problem};
use crate::solver::{
    Algorithm, Capabilities, Declaration, Param, ParamKind, Settings, SolveContext, SolveError,
};

use high_level::{CbsSearch, Options, TreeOutcome};

/// Conflict-Based Search, registered as `cbs`.
pub struct Cbs;

const PRIORITIZE: Param = Param {
    name: "prioritize",
    default: "true",
    kind: ParamKind::Bool,
    help: "split cardinal, then semi-cardinal conflicts first (classified with MDDs)",
};
const BYPASS: Param = Param {
    name: "bypass",
    default: "true",
    kind: ParamKind::Bool,
    help: "adopt a child's path when it costs no more and has fewer conflicts",
};
const HEURISTIC: Param = Param {
    name: "heuristic",
    default: "cg",
    kind: ParamKind::Choice(&CbsHeuristic::NAMES),
    help: "high-level heuristic: `none` or `cg` (min vertex cover of cardinal conflicts)",
};
const CAT: Param = Param {
    name: "cat",
    default: "true",
    kind: ParamKind::Bool,
    help: "break low-level ties by fewest conflicts with the other agents' paths",
};

/// The high-level heuristic added to a constraint-tree node's cost.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CbsHeuristic {
    /// None: nodes are ordered by cost.
    None,
    /// A minimum vertex cover of the node's cardinal-conflict graph (Felner et al. 2018).
    Cg,
}
crate::choice::choices!(CbsHeuristic, "a CBS heuristic", { None => "none", Cg => "cg" });

impl Cbs {
    /// The options `settings` asks for.
    pub fn options(settings: &Settings) -> Result<Options, SolveError> {
        Ok(Options {
            prioritize: PRIORITIZE.read(settings)?,
            bypass: BYPASS.read(settings)?,
            cg: HEURISTIC.read::<CbsHeuristic>(settings)? == CbsHeuristic::Cg,
            cat: CAT.read(settings)?,
        })
    }
}

impl Algorithm for Cbs {
    /// What `cbs` is.
    const DECLARATION: Declaration = Declaration {
        name: "cbs",
        description: "Conflict-Based Search (optimal; ICBS cardinal conflicts, bypass, CG heuristic)",
        capabilities: Capabilities {
            proves_optimality: true,
            meant_for: (1, 128),
            ..Capabilities::DEFAULT
        },
        params: &[PRIORITIZE, BYPASS, HEURISTIC, CAT],
        objectives: &[Objective::Cost, Objective::Soc],
    };

    fn solve(problem: &Problem, settings: &Settings, ctx: &SolveContext) -> Result<(), SolveError> {
        let opts = Cbs::options(settings)?;
        let mut search = CbsSearch::new(problem, settings.objective, opts);
        match search.run(ctx, settings.max_nodes, settings.max_iterations)? {
            TreeOutcome::Optimal | TreeOutcome::Stopped => {}
            TreeOutcome::Exhausted => ctx.prove_infeasible(),
        }
        Ok(())
    }
}
