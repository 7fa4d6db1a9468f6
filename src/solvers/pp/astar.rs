//! Space-time A* for one agent against the reservation of the agents before it.
//!
//! The one idea: after the last earlier agent has arrived (the reservation's horizon `H`)
//! the world no longer changes, so a state `(cell, t)` with `t ≥ H` is the same as
//! `(cell, H)`. Folding time there makes the state space finite — at most `cells × (H + 1)`
//! states — so the search either finds the agent's cheapest path or proves that, behind
//! these earlier agents, it has none. Steps cost 1 except a wait on the agent's own goal
//! under the paper's cost (SPEC §3), which is free; the BFS distance is the heuristic
//! (consistent: a step changes it by at most one and costs at least that, a free goal wait
//! leaves it at zero). A path ends on the goal at a time from which no earlier agent comes
//! near the goal again.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use rustc_hash::FxHashMap;

use super::reservation::Reservation;
use crate::model::{Cell, DistanceTable, Grid, Move, SeparationRule};
use crate::solver::Run;

/// How a single-agent search ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Outcome {
    /// The path is in the searcher's `path`, at this cost.
    Found(u32),
    /// No path exists behind the reserved agents.
    NoPath,
    /// No path cheaper than the bound exists (a path may exist above it).
    Pruned,
    /// The run must stop: deadline, cancel, iteration or node cap.
    Stopped,
}

#[derive(Clone, Copy)]
struct Node {
    cell: Cell,
    t: u32,
    g: u32,
    parent: u32,
}

/// The reusable buffers of the search, kept across agents and orders so that no search
/// allocates once they have grown.
pub(super) struct Searcher {
    nodes: Vec<Node>,
    /// `(t, cell)` → index of the cheapest node found for that state.
    best: FxHashMap<u64, u32>,
    open: BinaryHeap<Reverse<(u64, u32)>>,
    /// The last path found, start first, trailing goal waits trimmed.
    pub(super) path: Vec<Cell>,
    /// Expansions of all searches so far.
    pub(super) expansions: u64,
    /// The largest node count one search has held.
    pub(super) peak_nodes: usize,
}

/// What one search is asked.
pub(super) struct Query<'a> {
    pub(super) grid: &'a Grid,
    pub(super) rule: &'a SeparationRule,
    pub(super) dist: &'a DistanceTable,
    pub(super) start: Cell,
    pub(super) goal: Cell,
    /// Whether a wait on the goal is free (the paper's cost) or costs 1 (sum of costs).
    pub(super) free_goal_wait: bool,
    /// Only paths of cost strictly below this are wanted.
    pub(super) bound: u32,
    /// Stop when all searches together have expanded this many nodes.
    pub(super) max_expansions: u64,
    /// Stop when one search holds this many nodes.
    pub(super) max_nodes: usize,
}

/// How often the run's clock is read, in expansions.
const STOP_CHECK: u64 = 256;

impl Searcher {
    pub(super) fn new() -> Searcher {
        Searcher {
            nodes: Vec::new(),
            best: FxHashMap::default(),
            open: BinaryHeap::new(),
            path: Vec::new(),
            expansions: 0,
            peak_nodes: 0,
        }
    }

    /// Searches the cheapest path of `q.start → q.goal` behind the reservation `res`.
    pub(super) fn search(&mut self, q: &Query<'_>, res: &Reservation, run: &Run) -> Outcome {
        self.nodes.clear();
        self.best.clear();
        self.open.clear();
        let horizon = res.horizon();
        let rest_from = res.safe_rest_from(q.grid, q.rule, q.goal);
        let len = q.grid.len() as u64;
        let h0 = q.dist.get(q.start);
        if h0 == DistanceTable::UNREACHABLE {
            return Outcome::NoPath;
        }
        let mut pruned = false;
        if h0 >= q.bound {
            return Outcome::Pruned;
        }
        self.push(q.start, 0, 0, u32::MAX, h0, len);
        while let Some(Reverse((_, idx))) = self.open.pop() {
            let node = self.nodes[idx as usize];
            if self.best.get(&(node.t as u64 * len + node.cell.0 as u64)) != Some(&idx) {
                continue; // superseded by a cheaper node of the same state
            }
            self.expansions += 1;
            if (self.expansions.is_multiple_of(STOP_CHECK) && run.should_stop())
                || self.expansions >= q.max_expansions
            {
                return Outcome::Stopped;
            }
            if node.cell == q.goal && node.t >= rest_from {
                self.reconstruct(idx);
                return Outcome::Found(node.g);
            }
            let targets = q.grid.steps(node.cell);
            for m in Move::ALL {
                let to = targets[m.index()];
                if to == Cell::NONE || (m == Move::Wait && node.t >= horizon) {
                    // Blocked, or a wait in the frozen world: a self-loop.
                    continue;
                }
                let h = q.dist.get(to);
                if h == DistanceTable::UNREACHABLE {
                    continue;
                }
                let step = u32::from(!(m == Move::Wait && to == q.goal && q.free_goal_wait));
                let g = node.g + step;
                if g + h >= q.bound {
                    pruned = true;
                    continue;
                }
                if res.conflicts(q.grid, q.rule, node.cell, to, m, node.t) {
                    continue;
                }
                let t = (node.t + 1).min(horizon);
                let key = t as u64 * len + to.0 as u64;
                if let Some(&j) = self.best.get(&key)
                    && self.nodes[j as usize].g <= g
                {
                    continue;
                }
                self.push(to, t, g, idx, h, len);
            }
            if self.nodes.len() >= q.max_nodes {
                return Outcome::Stopped;
            }
        }
        if pruned {
            Outcome::Pruned
        } else {
            Outcome::NoPath
        }
    }

    #[inline]
    fn push(&mut self, cell: Cell, t: u32, g: u32, parent: u32, h: u32, len: u64) {
        let idx = self.nodes.len() as u32;
        self.nodes.push(Node { cell, t, g, parent });
        self.peak_nodes = self.peak_nodes.max(self.nodes.len());
        self.best.insert(t as u64 * len + cell.0 as u64, idx);
        // Lowest f first; among equal f the deepest (highest g), then the oldest node.
        let f = (g + h) as u64;
        self.open
            .push(Reverse(((f << 32) | (u32::MAX - g) as u64, idx)));
    }

    fn reconstruct(&mut self, mut idx: u32) {
        self.path.clear();
        while idx != u32::MAX {
            let n = self.nodes[idx as usize];
            self.path.push(n.cell);
            idx = n.parent;
        }
        self.path.reverse();
        // Free waits on the goal at the end change nothing: the agent rests there anyway.
        while self.path.len() >= 2
            && self.path[self.path.len() - 1] == self.path[self.path.len() - 2]
        {
            self.path.pop();
        }
    }
}
