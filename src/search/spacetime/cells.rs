//! The path of fewest conflicts within a length bound, searched over cells rather than
//! (cell, time) states: LaCAM's guide paths (see `crate::algorithms::lacam`).
//!
//! A cell is closed at its first, least conflicting, arrival; its time is the number of steps
//! to it. That keeps one search no larger than a search of the map, which is what lets a pass
//! over a thousand agents take a fraction of a second, at the price of exactness: a cell
//! closed by a path that arrives too late to reach the goal within the bound can hide a
//! later, feasible one (the caller then falls back to a bound of the shortest distance, where
//! every arrival is on time).

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::{PathTable, SoftConstraints};
use crate::model::{Cell, DistanceTable, Grid};
use crate::solver::StopCheck;

/// No cell: not yet reached by the search.
const UNSEEN: u32 = u32::MAX;

/// A search over cells for the path of fewest conflicts within a length bound, ties to the
/// shorter; its buffers are reused by every agent.
pub struct CellSearch {
    /// Per cell: the cell it was reached from once closed, [`UNSEEN`] before.
    parent: Vec<u32>,
    /// The cells closed by the current search (to reset `parent`).
    closed: Vec<Cell>,
    /// `(conflicts, f, cell)` packed, with the cell it was reached from.
    open: BinaryHeap<Reverse<(u128, u32)>>,
    /// The last path found, start first.
    path: Vec<Cell>,
}

impl CellSearch {
    /// A search for a map of `cells` cells.
    pub fn new(cells: usize) -> CellSearch {
        CellSearch {
            parent: vec![UNSEEN; cells],
            closed: Vec::new(),
            open: BinaryHeap::new(),
            path: Vec::new(),
        }
    }

    /// The path from `start` to `goal` of at most `bound` steps with the fewest conflicts
    /// with `others` (the step `t → t + 1` of a path is its `t`-th move), into `self.path`;
    /// its conflicts, or `None` when `stop` said stop or no path was found (`dist` is the
    /// agent's; with the start's distance as the bound one always is).
    #[allow(clippy::too_many_arguments)]
    pub fn run(
        &mut self,
        grid: &Grid,
        dist: &DistanceTable,
        start: Cell,
        goal: Cell,
        bound: u32,
        others: &PathTable<'_>,
        stop: &mut StopCheck<'_>,
    ) -> Option<u32> {
        let key = |conflicts: u32, f: u32, c: Cell| {
            (u128::from(conflicts) << 64) | (u128::from(f) << 32) | c.index() as u128
        };
        self.open.clear();
        self.open
            .push(Reverse((key(0, dist.get(start), start), UNSEEN)));
        let mut found = None;
        while let Some(Reverse((k, from))) = self.open.pop() {
            if stop.tick() {
                break;
            }
            let v = Cell(k as u32);
            if self.parent[v.index()] != UNSEEN {
                continue;
            }
            // The start's parent is itself, so that it reads as closed.
            self.parent[v.index()] = if from == UNSEEN { k as u32 } else { from };
            self.closed.push(v);
            let conflicts = (k >> 64) as u32;
            if v == goal {
                found = Some(conflicts);
                break;
            }
            let g = (k >> 32) as u32 - dist.get(v);
            for &u in &grid.steps(v)[1..] {
                if u == Cell::NONE || self.parent[u.index()] != UNSEEN || !dist.reaches(u) {
                    continue;
                }
                let f = g + 1 + dist.get(u);
                if f <= bound {
                    let c = conflicts + others.count(v, u, g);
                    self.open.push(Reverse((key(c, f, u), v.index() as u32)));
                }
            }
        }
        if found.is_some() {
            self.path.clear();
            let mut c = goal;
            while c != start {
                self.path.push(c);
                c = Cell(self.parent[c.index()]);
            }
            self.path.push(start);
            self.path.reverse();
        }
        for c in self.closed.drain(..) {
            self.parent[c.index()] = UNSEEN;
        }
        found
    }

    /// The path the last successful [`CellSearch::run`] found, start first.
    pub fn path(&self) -> &[Cell] {
        &self.path
    }
}
