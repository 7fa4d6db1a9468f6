//! CBS's low level: space-time A* for one agent under its constraints.
//!
//! The one idea: a state is (cell, time); the BFS distance table is a perfect heuristic for
//! the unconstrained problem and a consistent one under constraints; among equally cheap
//! states the one whose path conflicts least with the other agents (the [`Cat`]) goes first.
//! A path may end only on the goal at or after [`ConstraintTable::finish_min`], since a
//! resting agent must not break a later constraint on its goal. Once every constraint and
//! every other agent's move lies in the past, states that differ only in time have the same
//! future, so time is capped there: that bounds the search, which then ends with "no path"
//! when the constraints leave none.
//!
//! Costs follow the objective: under `cost` (SPEC §3) a wait on the agent's own goal is free
//! (also when it leaves again later), under `soc` every step counts until the agent arrives
//! for good, which equals the time of the final state since a path may not rest on its goal
//! through a constraint on it.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use rustc_hash::FxHashMap;

use crate::model::{Cell, Grid, SeparationRule};
use crate::solver::{Objective, Run};

use super::cat::Cat;
use super::constraint::ConstraintTable;

/// The step cost of `v → w` for an agent whose goal is `goal`.
#[inline(always)]
pub fn step_cost(objective: Objective, goal: Cell, v: Cell, w: Cell) -> u32 {
    match objective {
        Objective::Cost => u32::from(!(v == goal && w == goal)),
        Objective::Soc => 1,
    }
}

/// What one low-level search found.
#[derive(Debug)]
pub enum Outcome {
    /// An optimal path under the constraints, and its cost.
    Path(Vec<Cell>, u32),
    /// The constraints leave no path.
    NoPath,
    /// The run had to stop first.
    Stopped,
}

#[derive(Clone, Copy, Debug)]
struct Node {
    cell: Cell,
    t: u32,
    g: u32,
    conflicts: u32,
    parent: u32,
}

/// One agent's task for the low level.
pub struct Query<'a> {
    /// The map.
    pub grid: &'a Grid,
    /// The separation rule (for the conflict-avoidance table).
    pub rule: &'a SeparationRule,
    /// Distances to the goal.
    pub dist: &'a [u32],
    /// Where the agent starts.
    pub start: Cell,
    /// Where it must end.
    pub goal: Cell,
    /// Its constraints.
    pub constraints: &'a ConstraintTable,
    /// The objective whose cost is minimised.
    pub objective: Objective,
}

/// The low-level search with its buffers, reused from one call to the next.
#[derive(Default)]
pub struct LowLevel {
    nodes: Vec<Node>,
    /// Min-heap on (f, conflicts, -g, node): cheapest first, then fewest conflicts, then
    /// deepest, then oldest, so the search is deterministic.
    open: BinaryHeap<Reverse<(u32, u32, u32, u32)>>,
    /// (time capped, cell) → best node so far (`CLOSED` once expanded).
    seen: Seen,
    /// Expansions of every call so far.
    pub expansions: u64,
}

impl LowLevel {
    /// A shortest path for `q`'s agent under its constraints, ties broken by `cat`.
    pub fn search(&mut self, q: &Query, cat: &Cat, run: &Run) -> Outcome {
        self.nodes.clear();
        self.open.clear();
        let ct = q.constraints;
        // From this time on, constraints and other agents are static: time is capped.
        let cap = ct
            .free_from()
            .max(cat.horizon() as u32 + 1)
            .max(ct.finish_min());
        self.seen.reset(q.grid.len(), cap);
        let h0 = q.dist[q.start.index()];
        self.push(q.start, 0, 0, 0, u32::MAX, h0, cap);
        let mut since_check = 0u32;
        while let Some(Reverse((_, _, _, idx))) = self.open.pop() {
            let n = self.nodes[idx as usize];
            let key = self.seen.key(n.cell, n.t.min(cap));
            if self.seen.get(key) != idx {
                continue; // superseded by a better entry for the same state
            }
            self.seen.set(key, CLOSED);
            self.expansions += 1;
            since_check += 1;
            if since_check >= 512 {
                since_check = 0;
                if run.should_stop() {
                    return Outcome::Stopped;
                }
            }
            if n.cell == q.goal && n.t >= ct.finish_min() {
                return Outcome::Path(self.path(idx), n.g);
            }
            let steps = q.grid.steps(n.cell);
            for &w in steps.iter() {
                if w == Cell::NONE || !ct.allows(n.cell, w, n.t) {
                    continue;
                }
                let h = q.dist[w.index()];
                if h == u32::MAX {
                    continue;
                }
                let g = n.g + step_cost(q.objective, q.goal, n.cell, w);
                let c = n.conflicts + cat.count(q.grid, q.rule, n.cell, w, n.t as usize);
                self.push(w, n.t + 1, g, c, idx, h, cap);
            }
        }
        Outcome::NoPath
    }

    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn push(&mut self, cell: Cell, t: u32, g: u32, conflicts: u32, parent: u32, h: u32, cap: u32) {
        let key = self.seen.key(cell, t.min(cap));
        let idx = self.nodes.len() as u32;
        match self.seen.get(key) {
            CLOSED => return,
            ABSENT => {}
            old => {
                let o = &self.nodes[old as usize];
                if (o.g, o.conflicts) <= (g, conflicts) {
                    return;
                }
            }
        }
        self.seen.set(key, idx);
        self.nodes.push(Node {
            cell,
            t,
            g,
            conflicts,
            parent,
        });
        self.open
            .push(Reverse((g + h, conflicts, u32::MAX - g, idx)));
    }

    fn path(&self, mut idx: u32) -> Vec<Cell> {
        let mut out = Vec::with_capacity(self.nodes[idx as usize].t as usize + 1);
        while idx != u32::MAX {
            let n = &self.nodes[idx as usize];
            out.push(n.cell);
            idx = n.parent;
        }
        out.reverse();
        out
    }
}

/// A state that has been expanded.
const CLOSED: u32 = u32::MAX;
/// A state never reached.
const ABSENT: u32 = u32::MAX - 1;

/// The largest dense table, in entries (8 bytes each); larger searches use a hash map.
const DENSE_MAX: usize = 1 << 22;

/// The map from a state to its best node: a dense array indexed by `t · cells + cell` whose
/// entries (`generation << 32 | node`) count only when stamped with the current search's
/// generation, so it is never cleared, or a hash map when the time-expanded grid is too large
/// for an array.
#[derive(Default)]
struct Seen {
    dense: Vec<u64>,
    generation: u32,
    use_dense: bool,
    cells: u64,
    sparse: FxHashMap<u64, u32>,
}

impl Seen {
    fn reset(&mut self, cells: usize, cap: u32) {
        let need = cells * (cap as usize + 1);
        self.cells = cells as u64;
        self.use_dense = need <= DENSE_MAX;
        if self.use_dense {
            if self.dense.len() < need {
                // A fresh zeroed allocation is lazily zeroed by the system (no memset), and
                // stamps of 0 are never current: nothing needs copying.
                self.dense = vec![0; need.next_power_of_two().min(DENSE_MAX)];
            }
            self.generation = self.generation.wrapping_add(1);
            if self.generation == 0 {
                self.dense.iter_mut().for_each(|e| *e = 0);
                self.generation = 1;
            }
        } else {
            self.sparse.clear();
        }
    }

    #[inline(always)]
    fn key(&self, cell: Cell, t: u32) -> u64 {
        u64::from(t) * self.cells + u64::from(cell.0)
    }

    #[inline(always)]
    fn get(&self, key: u64) -> u32 {
        if self.use_dense {
            let e = self.dense[key as usize];
            if (e >> 32) as u32 == self.generation {
                e as u32
            } else {
                ABSENT
            }
        } else {
            self.sparse.get(&key).copied().unwrap_or(ABSENT)
        }
    }

    #[inline(always)]
    fn set(&mut self, key: u64, v: u32) {
        if self.use_dense {
            self.dense[key as usize] = (u64::from(self.generation) << 32) | u64::from(v);
        } else {
            self.sparse.insert(key, v);
        }
    }
}
