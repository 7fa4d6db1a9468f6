//! What a [`PathTable`] answers: which agents conflict with a move, and the hard and soft
//! constraints its paths put on another agent (see [`crate::model::separation`]).

use crate::model::{Cell, Move, cell_at};
use crate::search::spacetime::{HardConstraints, SoftConstraints};

use super::{MULTI, PathTable, SCAN_MAX};

impl PathTable<'_> {
    /// Appends to `out` every agent in the table whose move during step `t` conflicts with
    /// `from → to` (an agent may appear more than once): who blocks that move.
    pub fn conflicting(&self, from: Cell, to: Cell, t: u32, out: &mut Vec<u32>) {
        self.any_conflict(from, to, t, |b| {
            out.push(b);
            false
        });
    }

    /// Calls `f(agent)` for every agent on `c` at `time` (moving through or resting), until
    /// `f` returns true; returns whether it did.
    #[inline(always)]
    fn any_on(&self, c: Cell, time: u32, mut f: impl FnMut(u32) -> bool) -> bool {
        let (line, rest) = self.lists(c);
        if line.is_empty() && rest.is_empty() {
            return false;
        }
        let mut i = line.len();
        if self.who_on {
            let at = time as usize * self.grid.len() + c.index();
            match self.who.get(at).copied().unwrap_or(0) {
                0 => {}
                MULTI => i = line.partition_point(|&(tb, _)| tb < time),
                e => {
                    if f(e - 1) {
                        return true;
                    }
                }
            }
        } else if !line.is_empty() {
            i = line.partition_point(|&(tb, _)| tb < time);
        }
        while i < line.len() && line[i].0 == time {
            if f(line[i].1) {
                return true;
            }
            i += 1;
        }
        rest.iter().any(|&(arrival, b)| arrival <= time && f(b))
    }

    /// Calls `f(agent)` for every agent in the table whose move during step `t` conflicts
    /// with `from → to`, until `f` returns true; returns whether it did.
    #[inline]
    fn any_conflict(&self, from: Cell, to: Cell, t: u32, mut f: impl FnMut(u32) -> bool) -> bool {
        if self.classic_rule {
            // The vertex + swap rule: whoever is on `to` after the step, whoever is on `from`
            // before it (unless counted already, having moved to `to`), and whoever swaps.
            // Each agent is reported once, as the general check below does.
            let next = |b: u32| cell_at(&self.paths[b as usize], t as usize + 1);
            return self.any_on(to, t + 1, &mut f)
                || self.any_on(from, t, |b| next(b) != to && f(b))
                || (from != to && self.any_on(to, t, |b| next(b) == from && f(b)));
        }
        if self.sharing_rule {
            // Below separation 1 two moves conflict only when one agent's cell before or
            // after the step is one of the other's: four timeline reads. An agent on several
            // of the four is checked from the first only.
            let slots = [(from, t), (to, t), (from, t + 1), (to, t + 1)];
            for (k, &(c, time)) in slots.iter().enumerate() {
                if (k == 1 || k == 3) && from == to {
                    continue;
                }
                let (line, rest) = self.lists(c);
                // The moving agents from `who` when it knows them, else the timeline.
                let (mut i, mut single) = (line.len(), u32::MAX);
                if self.who_on {
                    let at = time as usize * self.grid.len() + c.index();
                    match self.who.get(at).copied().unwrap_or(0) {
                        0 => {}
                        MULTI => i = line.partition_point(|&(tb, _)| tb < time),
                        e => single = e - 1,
                    }
                } else {
                    i = line.partition_point(|&(tb, _)| tb < time);
                }
                let mut r = 0;
                loop {
                    let b = if single != u32::MAX {
                        std::mem::replace(&mut single, u32::MAX)
                    } else if i < line.len() && line[i].0 == time {
                        i += 1;
                        line[i - 1].1
                    } else if r < rest.len() {
                        r += 1;
                        if rest[r - 1].0 > time {
                            continue;
                        }
                        rest[r - 1].1
                    } else {
                        break;
                    };
                    let p = &self.paths[b as usize];
                    let (b0, b1) = (cell_at(p, t as usize), cell_at(p, t as usize + 1));
                    let earlier = match k {
                        0 => false,
                        1 => b0 == from,
                        2 => b0 == from || b0 == to,
                        _ => b0 == from || b0 == to || b1 == from,
                    };
                    if !earlier && self.rule.conflict(self.grid, from, to, b0, b1) && f(b) {
                        return true;
                    }
                }
            }
            return false;
        }
        if self.agents.len() <= SCAN_MAX {
            // A few agents: checking each is cheaper than reading the timelines.
            for &b in &self.agents {
                let p = &self.paths[b as usize];
                let (b0, b1) = (cell_at(p, t as usize), cell_at(p, t as usize + 1));
                if self.rule.conflict(self.grid, from, to, b0, b1) && f(b) {
                    return true;
                }
            }
            return false;
        }
        let m = self
            .grid
            .steps(from)
            .iter()
            .position(|&c| c == to)
            .expect("a motion primitive");
        let (x, y) = self.grid.xy(from);
        for &(dx, dy) in &self.offsets[m] {
            let Some(c) = self
                .grid
                .cell_at(x as i64 + dx as i64, y as i64 + dy as i64)
            else {
                continue;
            };
            let (line, rest) = self.lists(c);
            if !line.is_empty() {
                let mut i = line.partition_point(|&(tb, _)| tb < t);
                while i < line.len() && line[i].0 == t {
                    let b = line[i].1;
                    let next = cell_at(&self.paths[b as usize], t as usize + 1);
                    if self.rule.conflict(self.grid, from, to, c, next) && f(b) {
                        return true;
                    }
                    i += 1;
                }
            }
            for &(arrival, b) in rest {
                if arrival <= t && self.rule.conflict(self.grid, from, to, c, c) && f(b) {
                    return true;
                }
            }
        }
        false
    }
}

impl HardConstraints for PathTable<'_> {
    fn horizon(&self) -> u32 {
        self.horizon
    }

    #[inline]
    fn allows(&self, from: Cell, to: Cell, t: u32) -> bool {
        !self.any_conflict(from, to, t, |_| true)
    }

    /// Below separation 1 a move conflicts only with an agent on one of its two cells
    /// before or after the step ([`PathTable::any_conflict`]); between two safe stays no
    /// other agent is on `from` at `t` or on `to` at `t + 1`, so only the agent leaving `to`
    /// and the one entering `from` are left to ask (under 0.8 about a third of SIPP's time
    /// went to the two lookups that always find nobody).
    #[inline]
    fn allows_between_safe(&self, from: Cell, to: Cell, t: u32) -> bool {
        if from == to || self.agents.len() <= SCAN_MAX {
            return self.allows(from, to, t);
        }
        let next = |b: u32| cell_at(&self.paths[b as usize], t as usize + 1);
        if self.classic_rule {
            // Only a swap is left: whoever is on `to` and moves to `from`.
            return !self.any_on(to, t, |b| next(b) == from);
        }
        if !self.sharing_rule {
            return self.allows(from, to, t);
        }
        let conflicts = |b: u32| {
            let p = &self.paths[b as usize];
            self.rule
                .conflict(self.grid, from, to, cell_at(p, t as usize), next(b))
        };
        !(self.any_on(to, t, conflicts) || self.any_on(from, t + 1, conflicts))
    }

    fn rest_from(&self, goal: Cell) -> u32 {
        if !self.allows(goal, goal, self.horizon) {
            return u32::MAX;
        }
        let mut waits = Vec::new();
        if self.unsafe_waits(goal, &mut waits) != u32::MAX {
            return u32::MAX;
        }
        waits.iter().max().map_or(0, |&t| t + 1)
    }

    /// An agent resting too close to `cell` is too close to every move that starts or ends
    /// there (the rule holds at the move's end points), so from its arrival on `cell` is
    /// dead.
    fn unsafe_waits(&self, cell: Cell, out: &mut Vec<u32>) -> u32 {
        let mut dead = u32::MAX;
        if self.agents.is_empty() {
            return dead;
        }
        if self.sharing_rule {
            // Below separation 1 a wait conflicts only with an agent on the cell before or
            // after the step, so the cell's own lists answer: each agent's times here and the
            // step before each (it arrives then, from here or from a neighbour).
            // The timeline is sorted by time, so the times come out sorted and once each
            // (SIPP then need not sort them); of the resting agents only the first to arrive
            // matters, as the cell is dead from then on.
            let (line, rest) = self.lists(cell);
            dead = rest
                .iter()
                .map(|&(arrival, _)| arrival)
                .min()
                .unwrap_or(u32::MAX);
            let before_dead = dead.checked_sub(1).filter(|_| dead != u32::MAX);
            let mut next = 0; // the least time not yet written
            let mut put = |u: u32, out: &mut Vec<u32>| {
                if u >= next {
                    if let Some(b) = before_dead.filter(|&b| b >= next && b < u) {
                        out.push(b);
                    }
                    out.push(u);
                    next = u + 1;
                }
            };
            for &(t, _) in line {
                if t > 0 {
                    put(t - 1, out);
                }
                put(t, out);
            }
            if let Some(b) = before_dead.filter(|&b| b >= next) {
                out.push(b);
            }
            return dead;
        }
        let (x, y) = self.grid.xy(cell);
        for &(dx, dy) in &self.offsets[Move::Wait.index()] {
            let Some(c) = self
                .grid
                .cell_at(x as i64 + dx as i64, y as i64 + dy as i64)
            else {
                continue;
            };
            let (line, rest) = self.lists(c);
            for &(t, b) in line {
                let next = cell_at(&self.paths[b as usize], t as usize + 1);
                if self.rule.conflict(self.grid, cell, cell, c, next) {
                    out.push(t);
                }
            }
            for &(arrival, _) in rest {
                if self.rule.conflict(self.grid, cell, cell, c, c) {
                    dead = dead.min(arrival);
                }
            }
        }
        dead
    }
}

impl SoftConstraints for PathTable<'_> {
    fn horizon(&self) -> u32 {
        self.horizon
    }

    #[inline]
    fn count(&self, from: Cell, to: Cell, t: u32) -> u32 {
        let mut n = 0;
        self.any_conflict(from, to, t, |_| {
            n += 1;
            false
        });
        n
    }
}
