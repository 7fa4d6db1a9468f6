//! The single-agent space-time planner every decoupled solver stands on: the cheapest path of
//! one agent from its start to its goal under the separation rule, around what constrains it.
//!
//! A query ([`PathQuery`]) names the agent's start, goal, distance table and objective (the
//! one cost rule, [`Objective::step_cost`]), a cost bound and a "finish no earlier than"
//! time. What the agent must respect is generic:
//!
//! - **hard** constraints ([`HardConstraints`]): moves it may not make — other agents'
//!   reserved paths ([`PathTable`], for pp and ID) or CBS's constraints;
//! - **soft** constraints ([`SoftConstraints`]): a count of conflicts with other agents'
//!   paths, minimised among equally cheap paths (CBS's and ID's conflict-avoidance table).
//!
//! Two modes answer the same query ([`Mode`]): time-expanded A\* over `(cell, time)`
//! ([`astar`]), which honours soft counts, and SIPP ([`sipp`], Phillips & Likhachev 2011),
//! which searches `(cell, safe interval)` and stays fast behind long reservations; both are
//! exact. A path ends on the goal at a time `T ≥ finish_min` from which the agent rests there
//! for ever without breaking a hard constraint (an agent rests on its goal); its cost counts
//! the steps up to `T` under the objective.
//!
//! Once every hard constraint lies in the past (their [`HardConstraints::horizon`]) the world
//! no longer changes, so times at or past the *fold* (that horizon, or `finish_min` when
//! later) are one time: the state space is finite and "no path" is a proof.
//!
//! Caps: every expansion is one iteration of the caller's [`StopCheck`] (so
//! `max_iterations` counts expansions over all the searches of a solve), and
//! [`PathQuery::max_nodes`] bounds the nodes one search stores.
//!
//! `tests/spacetime.rs` checks both modes against a time-expanded Dijkstra written in the
//! test from the definitions: random 4×4 to 8×8 grids with obstacles, up to six arbitrary
//! reserved walks (which may cross each other), separations 0.5, 0.8 and 1.0, both
//! objectives and random `finish_min` — 1 800 answers, of which 1 182 paths (352 of them
//! detours) and 618 proofs that no path exists, all agreeing with the reference.

pub mod astar;
pub mod cells;
mod closed;
pub mod paths;
pub mod sipp;

pub use paths::PathTable;

use crate::model::{Cell, DistanceTable, Grid, Objective, SeparationRule};
use crate::solver::StopCheck;

/// What an agent may not do: moves forbidden at given times.
pub trait HardConstraints {
    /// The time from which nothing changes any more: [`HardConstraints::allows`] gives the
    /// same answer for every step `t ≥ horizon`.
    fn horizon(&self) -> u32;

    /// Whether the move `from → to` (a wait when equal) during step `t → t + 1` is allowed.
    fn allows(&self, from: Cell, to: Cell, t: u32) -> bool;

    /// [`HardConstraints::allows`] for a move between two safe stays: the agent may be on
    /// `from` at time `t` and on `to` at `t + 1` (both times lie in safe intervals of the
    /// cells, so no other agent is on either then). What SIPP asks of every move it
    /// makes; an implementation may skip the checks those stays answer already.
    fn allows_between_safe(&self, from: Cell, to: Cell, t: u32) -> bool {
        self.allows(from, to, t)
    }

    /// The earliest time from which the agent may rest on `goal` for ever (`u32::MAX`:
    /// never).
    fn rest_from(&self, goal: Cell) -> u32 {
        let h = self.horizon();
        if !self.allows(goal, goal, h) {
            return u32::MAX;
        }
        (0..h)
            .rev()
            .find(|&t| !self.allows(goal, goal, t))
            .map_or(0, |t| t + 1)
    }

    /// Appends to `out` every step `t < horizon` during which waiting on `cell` is not allowed
    /// (in any order, repeats allowed), up to the time it returns: from then on the agent can
    /// be on `cell` at no later time — it may neither wait there nor enter nor leave it —
    /// (`u32::MAX`: no such time). What SIPP cuts a cell's safe intervals at.
    fn unsafe_waits(&self, cell: Cell, out: &mut Vec<u32>) -> u32 {
        out.extend((0..self.horizon()).filter(|&t| !self.allows(cell, cell, t)));
        u32::MAX
    }
}

/// What an agent should avoid when it costs nothing: a count per move.
pub trait SoftConstraints {
    /// The time from which the counts no longer change with time.
    fn horizon(&self) -> u32;

    /// How many conflicts the move `from → to` during step `t → t + 1` causes.
    fn count(&self, from: Cell, to: Cell, t: u32) -> u32;
}

/// No constraints at all (hard or soft).
pub struct Free;

impl HardConstraints for Free {
    fn horizon(&self) -> u32 {
        0
    }
    fn allows(&self, _: Cell, _: Cell, _: u32) -> bool {
        true
    }
    fn rest_from(&self, _: Cell) -> u32 {
        0
    }
    fn unsafe_waits(&self, _: Cell, _: &mut Vec<u32>) -> u32 {
        u32::MAX
    }
}

impl SoftConstraints for Free {
    fn horizon(&self) -> u32 {
        0
    }
    fn count(&self, _: Cell, _: Cell, _: u32) -> u32 {
        0
    }
}

/// Which search answers a query.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Mode {
    /// Time-expanded A\* over `(cell, time)`; honours soft constraints.
    #[default]
    AStar,
    /// Safe-interval path planning over `(cell, safe interval)`; ignores soft constraints.
    Sipp,
}

crate::choice::choices!(Mode, "a search mode", { AStar => "astar", Sipp => "sipp" });

/// One single-agent planning task.
#[derive(Clone, Copy)]
pub struct PathQuery<'a> {
    /// The map.
    pub grid: &'a Grid,
    /// The separation rule (the soft and hard tables apply it; kept here for callers).
    pub rule: &'a SeparationRule,
    /// Distances to the goal: the heuristic.
    pub dist: &'a DistanceTable,
    /// Where the agent is at time 0.
    pub start: Cell,
    /// Where it must end, resting for ever.
    pub goal: Cell,
    /// The cost rule.
    pub objective: Objective,
    /// The path may end no earlier than this time.
    pub finish_min: u32,
    /// Only paths of cost strictly below this are wanted (`u32::MAX`: any).
    pub bound: u32,
    /// Give up ([`PathOutcome::NodeLimit`]) when one search stores this many nodes.
    pub max_nodes: usize,
}

/// How a single-agent search ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PathOutcome {
    /// The cheapest path is in [`PathPlanner::path`]: its cost, and its soft conflicts (ties
    /// among equally cheap paths go to the fewest).
    Found {
        /// The path's cost under the query's objective.
        cost: u32,
        /// Its soft-constraint count (always 0 in SIPP mode).
        conflicts: u32,
    },
    /// No path exists under the hard constraints.
    NoPath,
    /// No path cheaper than the bound exists (one may exist above it).
    Pruned,
    /// The caller's [`StopCheck`] said stop: deadline, cancel or iteration cap.
    Stopped,
    /// The search reached [`PathQuery::max_nodes`].
    NodeLimit,
}

impl PathOutcome {
    /// The end of a search whose open list ran empty: no path at all, or none under the
    /// bound when a successor was `pruned` by it.
    fn exhausted(pruned: bool) -> PathOutcome {
        if pruned {
            PathOutcome::Pruned
        } else {
            PathOutcome::NoPath
        }
    }
}

/// The planner: both modes' buffers, reused by every query so that searches do not allocate
/// once they have grown.
#[derive(Default)]
pub struct PathPlanner {
    astar: astar::AStar,
    sipp: sipp::Sipp,
    /// The last path found, start first, through its end time (trailing goal waits
    /// included; see [`crate::model::trim_final_waits`]).
    pub path: Vec<Cell>,
    /// Expansions of every search so far.
    pub expansions: u64,
    /// The most nodes one search has stored.
    pub peak_nodes: usize,
}

impl PathPlanner {
    /// A planner with empty buffers.
    pub fn new() -> PathPlanner {
        PathPlanner::default()
    }

    /// Answers `q` in `mode` under `hard` (and `soft`, in A\* mode), polling `stop`.
    pub fn search<H: HardConstraints, S: SoftConstraints>(
        &mut self,
        mode: Mode,
        q: &PathQuery<'_>,
        hard: &H,
        soft: &S,
        stop: &mut StopCheck<'_>,
    ) -> PathOutcome {
        let out = match mode {
            Mode::AStar => self.astar.search(q, hard, soft, stop, &mut self.path),
            Mode::Sipp => self.sipp.search(q, hard, stop, &mut self.path),
        };
        let (expansions, nodes) = match mode {
            Mode::AStar => self.astar.last_counts(),
            Mode::Sipp => self.sipp.last_counts(),
        };
        self.expansions += expansions;
        self.peak_nodes = self.peak_nodes.max(nodes);
        out
    }
}

/// The time at or past which every time is the same one, and the earliest end time; `None`
/// when the agent can never rest on its goal.
fn fold_and_end<H: HardConstraints>(q: &PathQuery<'_>, hard: &H) -> Option<(u32, u32)> {
    let rest = hard.rest_from(q.goal);
    if rest == u32::MAX {
        return None;
    }
    let end_min = q.finish_min.max(rest);
    Some((hard.horizon().max(end_min), end_min))
}

/// The heuristic of `(cell, t)`: the distance, and under `soc` also the time still to pass
/// before the path may end (every step costs 1 there, so both bound the cost to go).
#[inline(always)]
fn heuristic(q: &PathQuery<'_>, end_min: u32, cell: Cell, t: u32) -> u32 {
    heuristic_at(q, end_min, q.dist.get(cell), t)
}

/// [`heuristic`] of a cell whose distance `d` has been read already.
#[inline(always)]
fn heuristic_at(q: &PathQuery<'_>, end_min: u32, d: u32, t: u32) -> u32 {
    match q.objective {
        Objective::Cost => d,
        Objective::Soc => d.max(end_min.saturating_sub(t)),
    }
}
