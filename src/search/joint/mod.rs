//! The joint-state A\* machinery shared by JA, OD, ID and OA.
//!
//! All four baselines are the same A\* over the joint states of a *group* of agents — the
//! whole team for JA and OD, a subset for ID and OA — differing only in how a state is
//! expanded ([`Expansion::Joint`]: every combination of moves at once;
//! [`Expansion::Decomposed`]: one agent's move per expansion, Standley's operator
//! decomposition) and in what the group must respect: the other groups' fixed paths, as hard
//! constraints or as a conflict-avoidance count (both a
//! [`crate::search::spacetime::PathTable`]). The cost is the paper's
//! ([`crate::model::Objective::Cost`]: a wait on one's own goal is free), the heuristic the
//! sum of the agents' BFS distances (admissible and consistent), and the pieces are:
//!
//! - [`budget`] — the termination condition and counters shared by a solve's searches
//!   (`max_iterations` counts expansions; `max_nodes` caps the states one search stores);
//! - [`table`] — packed states in a flat arena with a deterministic hash index (closed set);
//! - [`search`] — the search itself and its outcome.
//!
//! The four prove what they return: `optimal: true` when a search finishes (the first
//! standard goal state popped is optimal), `infeasible` when a finite joint space is
//! exhausted — finite because the time a state carries is clamped where the other groups'
//! paths come to rest.
//!
//! Memory and time: `settings.max_nodes` caps the states one search stores (default
//! [`DEFAULT_MAX_NODES`], a few hundred MB at most); reaching it ends the solve with
//! `stats.stopped_by = "max_nodes"` (status `timeout` unless an earlier phase of OA already
//! offered a plan). The closed set grows, doubling and rehashing, between expansions only
//! when the deadline leaves room for the copy (estimated from the dearest growth so far); when
//! it does not, the search stops as at the deadline rather than overrun it.
//!
//! A group has at most [`MAX_GROUP`] agents (a state's meta word holds the next agent's index
//! in 8 bits). `ja`, `od`, `odid` and `oa` declare it as their hard limit
//! ([`crate::solver::Capabilities::max_agents`]), so a larger team is an `error` naming the
//! limit before the search starts, an unsupported input; no group merged from such a team can
//! exceed it, and `oa` never raises its cap past it. A search asked for a larger group, or
//! around paths longer than its time field holds, answers [`GroupOutcome::TooLarge`], which
//! the solvers report as the same error ([`too_large`]).

pub mod budget;
pub mod search;
pub mod table;

pub use budget::{Budget, JointCounters};
pub use search::{Expansion, Found, GroupOutcome, GroupQuery, GroupSearch, MAX_GROUP};

use crate::search::spacetime::PathTable;

use crate::solver::stats::StoppedBy;
use crate::solver::{Capabilities, Declaration, Settings, SolveError};

/// What every solver built on this search declares (each adds the agent counts it is meant
/// for): it proves optimality, and it plans at most [`MAX_GROUP`] agents together.
pub const CAPABILITIES: Capabilities = Capabilities {
    proves_optimality: true,
    max_agents: Some(MAX_GROUP),
    ..Capabilities::DEFAULT
};

/// The declaration of a solver built on this search: no parameters, the paper's cost (the
/// only objective the search minimises), and `capabilities` ([`CAPABILITIES`] and more).
pub const fn declaration(
    name: &'static str,
    description: &'static str,
    capabilities: Capabilities,
) -> Declaration {
    Declaration {
        capabilities,
        ..Declaration::new(name, description)
    }
}

/// The node cap of one search when `settings.max_nodes` is unset: 4 million stored states,
/// about 50–110 bytes each with the hash slots and the open list (1–10 agents), so a few
/// hundred MB at most — enough for every search that can finish within seconds.
pub const DEFAULT_MAX_NODES: u64 = 4_000_000;

/// The node cap of each search under `settings`.
pub fn node_cap(settings: &Settings) -> usize {
    settings
        .max_nodes
        .unwrap_or(DEFAULT_MAX_NODES)
        .min(u32::MAX as u64 / 2) as usize
}

/// Solves the whole team as one group (JA, OD): offers the optimal plan and proves it
/// optimal, proves infeasibility when the finite joint space is exhausted, or stops.
pub fn solve_whole(
    problem: &crate::model::Problem,
    settings: &Settings,
    ctx: &crate::solver::SolveContext,
    expansion: Expansion,
) -> Result<(), SolveError> {
    let agents: Vec<usize> = (0..problem.num_agents()).collect();
    let mut search = GroupSearch::new(problem);
    let mut budget = Budget::new(ctx, settings.max_iterations);
    let query = GroupQuery {
        agents: &agents,
        expansion,
        cost_cap: None,
        node_cap: node_cap(settings),
    };
    let none = PathTable::new(problem.grid(), problem.rule());
    let outcome = search.search(&query, &none, &none, &mut budget);
    budget.report(matches!(outcome, GroupOutcome::NodeLimit).then_some(StoppedBy::MaxNodes));
    match outcome {
        GroupOutcome::Found(found) => {
            ctx.offer(crate::model::Plan::new(found.paths));
            ctx.prove_optimal();
        }
        GroupOutcome::Exhausted => ctx.prove_infeasible(),
        GroupOutcome::NodeLimit | GroupOutcome::Stopped => {}
        GroupOutcome::TooLarge => return Err(too_large(agents.len())),
    }
    Ok(())
}

/// The error of a group larger than one search can hold.
pub fn too_large(agents: usize) -> SolveError {
    SolveError::Unsupported(format!(
        "a group of {agents} agents: the joint-state search plans at most {MAX_GROUP} together"
    ))
}
