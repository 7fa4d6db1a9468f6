//! The planner's A\* mode: best-first search over `(cell, time)` states, time folded at the
//! fold (see [`super`]), so a state is `(cell, min(t, fold))`.
//!
//! The heuristic is the agent's BFS distance to its goal and, under `soc`, at least the time
//! still to pass before the path may end — the later of `finish_min` and the first time the
//! agent may rest on its goal for good (every step costs 1 there, waits included). Both bound
//! the cost to go, and the distance is exact where nothing is reserved, so behind
//! reservations that barely delay the agent the search expands little more than its path.
//!
//! Open-list order: lowest `f`, then fewest soft conflicts (`(g, conflicts)` is minimised
//! lexicographically, which the heuristic `(h, 0)` keeps consistent), then the deepest node,
//! then the oldest — deterministic. A state's best node is kept in the stamped closed table;
//! a node is expanded once per state.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::closed::{ABSENT, Closed};
use super::{HardConstraints, PathOutcome, PathQuery, SoftConstraints, fold_and_end, heuristic};
use crate::model::{Cell, DistanceTable};
use crate::solver::StopCheck;

/// Marks a state whose best node has been expanded.
const EXPANDED: u32 = u32::MAX - 1;

#[derive(Clone, Copy)]
struct TimeNode {
    cell: Cell,
    t: u32,
    g: u32,
    conflicts: u32,
    parent: u32,
}

/// The A\* mode's buffers.
#[derive(Default)]
pub struct AStar {
    nodes: Vec<TimeNode>,
    open: BinaryHeap<Reverse<u128>>,
    closed: Closed,
    expansions: u64,
}

#[inline(always)]
fn open_key(f: u32, conflicts: u32, g: u32, idx: u32) -> Reverse<u128> {
    Reverse(
        (f as u128) << 96
            | (conflicts as u128) << 64
            | ((u32::MAX - g) as u128) << 32
            | idx as u128,
    )
}

impl AStar {
    /// The expansions and stored nodes of the last search.
    pub(super) fn last_counts(&self) -> (u64, usize) {
        (self.expansions, self.nodes.len())
    }

    /// Answers `q`; the path goes into `path`.
    pub(super) fn search<H: HardConstraints, S: SoftConstraints>(
        &mut self,
        q: &PathQuery<'_>,
        hard: &H,
        soft: &S,
        stop: &mut StopCheck<'_>,
        path: &mut Vec<Cell>,
    ) -> PathOutcome {
        self.nodes.clear();
        self.open.clear();
        self.expansions = 0;
        let Some((hard_fold, end_min)) = fold_and_end(q, hard) else {
            return PathOutcome::NoPath;
        };
        // Soft counts change until their own horizon: fold no earlier.
        let fold = hard_fold.max(soft.horizon());
        // Keys are cell-major, so a search along a path touches few pages of the table.
        let stride = u64::from(fold) + 1;
        self.closed.reset(q.grid.len() * stride as usize);
        let h0 = heuristic(q, end_min, q.start, 0);
        if q.dist.get(q.start) == DistanceTable::UNREACHABLE {
            return PathOutcome::NoPath;
        }
        if h0 >= q.bound {
            return PathOutcome::Pruned;
        }
        let mut pruned = false;
        self.push(q.start, 0, 0, 0, u32::MAX, h0, stride);
        while let Some(Reverse(key)) = self.open.pop() {
            let idx = key as u32;
            let n = self.nodes[idx as usize];
            let state = u64::from(n.cell.0) * stride + u64::from(n.t);
            if self.closed.get(state) != idx {
                continue; // superseded by a better node of the same state, or expanded
            }
            self.closed.set(state, EXPANDED);
            self.expansions += 1;
            if stop.iteration() {
                return PathOutcome::Stopped;
            }
            if n.cell == q.goal && n.t >= end_min {
                self.reconstruct(idx, path);
                return PathOutcome::Found {
                    cost: n.g,
                    conflicts: n.conflicts,
                };
            }
            for &to in q.grid.steps(n.cell) {
                if to == Cell::NONE || q.dist.get(to) == DistanceTable::UNREACHABLE {
                    continue;
                }
                if !hard.allows(n.cell, to, n.t) {
                    continue;
                }
                let t = (n.t + 1).min(fold);
                let g = n.g + q.objective.step_cost(q.goal, n.cell, to);
                let h = heuristic(q, end_min, to, t);
                if g.saturating_add(h) >= q.bound {
                    pruned = true;
                    continue;
                }
                let c = n.conflicts + soft.count(n.cell, to, n.t);
                let key = u64::from(to.0) * stride + u64::from(t);
                match self.closed.get(key) {
                    EXPANDED => continue,
                    ABSENT => {}
                    old => {
                        let o = &self.nodes[old as usize];
                        if (o.g, o.conflicts) <= (g, c) {
                            continue;
                        }
                    }
                }
                self.push(to, t, g, c, idx, h, stride);
            }
            if self.nodes.len() >= q.max_nodes {
                return PathOutcome::NodeLimit;
            }
        }
        PathOutcome::exhausted(pruned)
    }

    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn push(
        &mut self,
        cell: Cell,
        t: u32,
        g: u32,
        conflicts: u32,
        parent: u32,
        h: u32,
        stride: u64,
    ) {
        let idx = self.nodes.len() as u32;
        self.nodes.push(TimeNode {
            cell,
            t,
            g,
            conflicts,
            parent,
        });
        self.closed
            .set(u64::from(cell.0) * stride + u64::from(t), idx);
        self.open.push(open_key(g + h, conflicts, g, idx));
    }

    fn reconstruct(&self, mut idx: u32, path: &mut Vec<Cell>) {
        path.clear();
        while idx != u32::MAX {
            let n = &self.nodes[idx as usize];
            path.push(n.cell);
            idx = n.parent;
        }
        path.reverse();
    }
}
