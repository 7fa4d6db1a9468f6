//! The conflict-avoidance table: the other agents' paths, indexed by (time, cell).
//!
//! The one idea: the low level breaks ties between equally cheap paths by how many conflicts
//! with the other agents' current paths they cause, which makes the constraint tree far
//! smaller. The table keeps, for every time up to the longest path and every cell, one agent
//! standing there (past its end an agent rests on its goal), so counting the conflicts of a
//! move is a few array reads plus the separation rule on the candidates found. Below a
//! separation of 1, two conflicting moves always share a cell (checked by a test in
//! `conflict.rs`), so four reads suffice; otherwise the rule's whole window is scanned.

use crate::model::{Cell, Grid, SeparationRule};

use super::conflict::at;

/// The table. Reused across low-level searches: building it writes one entry per path cell.
#[derive(Debug, Default)]
pub struct Cat {
    cells: usize,
    horizon: usize,
    /// `occ[t * cells + c]` is `agent + 1` of an agent on `c` at `t`, or 0.
    occ: Vec<u32>,
    /// Buffers for the paths; the first `len` are in use.
    paths: Vec<Vec<Cell>>,
    len: usize,
}

impl Cat {
    /// Empties the table.
    pub fn clear(&mut self) {
        for p in &mut self.paths[..self.len] {
            for t in 0..=self.horizon {
                self.occ[t * self.cells + at(p, t).index()] = 0;
            }
            p.clear();
        }
        self.len = 0;
        self.horizon = 0;
    }

    /// Fills the table with `paths`, for a grid of `cells` cells.
    pub fn fill<'a>(&mut self, cells: usize, paths: impl Iterator<Item = &'a [Cell]>) {
        self.clear();
        self.cells = cells;
        let mut n = 0;
        for p in paths {
            if self.paths.len() <= n {
                self.paths.push(Vec::new());
            }
            self.paths[n].extend_from_slice(p);
            self.horizon = self.horizon.max(p.len() - 1);
            n += 1;
        }
        self.len = n;
        let need = (self.horizon + 1) * cells;
        if self.occ.len() < need {
            // The table is all zeros after `clear`: a fresh, lazily zeroed one is the same.
            self.occ = vec![0; need.next_power_of_two()];
        }
        for k in 0..n {
            let p = &self.paths[k];
            for t in 0..=self.horizon {
                self.occ[t * cells + at(p, t).index()] = k as u32 + 1;
            }
        }
    }

    /// Whether the table is empty.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The last time at which some agent in the table still moves.
    pub fn horizon(&self) -> usize {
        self.horizon
    }

    #[inline(always)]
    fn who(&self, c: Cell, t: usize) -> u32 {
        self.occ[t.min(self.horizon) * self.cells + c.index()]
    }

    /// How many agents in the table the move `v → w` during step `t` conflicts with.
    #[inline]
    pub fn count(&self, grid: &Grid, rule: &SeparationRule, v: Cell, w: Cell, t: usize) -> u32 {
        if self.len == 0 {
            return 0;
        }
        let mut n = 0;
        if rule.separation() < 1.0 {
            let cand = [
                self.who(v, t),
                self.who(w, t),
                self.who(v, t + 1),
                self.who(w, t + 1),
            ];
            for (k, &b) in cand.iter().enumerate() {
                if b == 0 || cand[..k].contains(&b) {
                    continue;
                }
                let p = &self.paths[b as usize - 1];
                if rule.conflict(grid, v, w, at(p, t), at(p, t + 1)) {
                    n += 1;
                }
            }
        } else {
            let r = rule.radius() as i64;
            let (x, y) = grid.xy(v);
            for dy in -r..=r {
                for dx in -r..=r {
                    if let Some(c) = grid.cell_at(x as i64 + dx, y as i64 + dy) {
                        let b = self.who(c, t);
                        if b != 0 {
                            let p = &self.paths[b as usize - 1];
                            if rule.conflict(grid, v, w, at(p, t), at(p, t + 1)) {
                                n += 1;
                            }
                        }
                    }
                }
            }
        }
        n
    }
}
