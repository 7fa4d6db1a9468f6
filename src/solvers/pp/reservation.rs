//! The reservation table: what the agents planned so far do, as seen by the next one.
//!
//! The one idea: an earlier agent is either still on its way (its moves are listed per time
//! step, checked one by one against a candidate move with the project's separation rule) or
//! resting on its goal for good, and a resting agent is the same obstacle at every later time.
//! So rest is tabulated once per cell and move — "this move conflicts with some resting agent
//! from time `t` on" — and a conflict check is one array read plus a short loop over the
//! agents still moving at that time (on the paper's instances, at most nine).

use crate::model::{Cell, Grid, Move, SeparationRule};

/// The earlier agents' paths, indexed for conflict checks.
pub(super) struct Reservation {
    /// `moving[t]`: the moves `(from, to)` during step `t → t+1` of every earlier agent that
    /// has not yet arrived for good at time `t`.
    moving: Vec<Vec<(Cell, Cell)>>,
    /// Per `cell * 5 + move`: the earliest time from which that move conflicts with an
    /// earlier agent resting on its goal (`u32::MAX`: never).
    blocked_from: Vec<u32>,
    /// Entries of `blocked_from` that are set, to reset them without touching the rest.
    touched: Vec<usize>,
}

impl Reservation {
    /// An empty table for `grid`.
    pub(super) fn new(grid: &Grid) -> Reservation {
        Reservation {
            moving: Vec::new(),
            blocked_from: vec![u32::MAX; grid.len() * 5],
            touched: Vec::new(),
        }
    }

    /// Forgets every reserved path.
    pub(super) fn clear(&mut self) {
        for v in &mut self.moving {
            v.clear();
        }
        for &i in &self.touched {
            self.blocked_from[i] = u32::MAX;
        }
        self.touched.clear();
    }

    /// The time from which nothing moves any more: every earlier agent rests on its goal.
    pub(super) fn horizon(&self) -> u32 {
        // `moving` only grows, so trailing empty steps are left over from earlier orders.
        self.moving
            .iter()
            .rposition(|v| !v.is_empty())
            .map_or(0, |t| t as u32 + 1)
    }

    /// Reserves `path`, which ends on its agent's goal (trailing goal waits trimmed), the
    /// agent resting there forever after.
    pub(super) fn add(&mut self, grid: &Grid, rule: &SeparationRule, path: &[Cell]) {
        let arrival = path.len() - 1;
        if self.moving.len() < arrival {
            self.moving.resize_with(arrival, Vec::new);
        }
        for (t, w) in path.windows(2).enumerate() {
            self.moving[t].push((w[0], w[1]));
        }
        let goal = path[arrival];
        let (gx, gy) = grid.xy(goal);
        let r = rule.radius();
        for dy in -r..=r {
            for dx in -r..=r {
                let Some(c) = grid.cell_at(gx as i64 + dx as i64, gy as i64 + dy as i64) else {
                    continue;
                };
                for m in Move::ALL {
                    let Some(to) = grid.step(c, m) else { continue };
                    if rule.conflict(grid, c, to, goal, goal) {
                        let i = c.index() * 5 + m.index();
                        if self.blocked_from[i] == u32::MAX {
                            self.touched.push(i);
                        }
                        self.blocked_from[i] = self.blocked_from[i].min(arrival as u32);
                    }
                }
            }
        }
    }

    /// Whether moving `from → to` (primitive `m`) during step `t → t+1` conflicts with an
    /// earlier agent.
    #[inline]
    pub(super) fn conflicts(
        &self,
        grid: &Grid,
        rule: &SeparationRule,
        from: Cell,
        to: Cell,
        m: Move,
        t: u32,
    ) -> bool {
        if self.blocked_from[from.index() * 5 + m.index()] <= t {
            return true;
        }
        match self.moving.get(t as usize) {
            Some(moves) => moves
                .iter()
                .any(|&(a, b)| rule.conflict(grid, from, to, a, b)),
            None => false,
        }
    }

    /// The earliest time from which an agent may rest on `goal` forever: no earlier agent's
    /// move at that time or later comes too close to it. (Resting earlier agents never do:
    /// goals are pairwise separated.)
    pub(super) fn safe_rest_from(&self, grid: &Grid, rule: &SeparationRule, goal: Cell) -> u32 {
        for t in (0..self.moving.len()).rev() {
            if self.moving[t]
                .iter()
                .any(|&(a, b)| rule.conflict(grid, goal, goal, a, b))
            {
                return t as u32 + 1;
            }
        }
        0
    }
}
