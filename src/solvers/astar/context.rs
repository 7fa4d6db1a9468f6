//! The paths of the agents outside the group being planned, as time-indexed move tables.
//!
//! The one idea: another group's plan is a fixed path per agent that ends on its goal and
//! stays there, so from the time `H` its longest path ends onward it is one static picture.
//! Tabulating row `t` as every agent's move `t → t+1` for `t < H`, and row `H` as everyone
//! waiting on their last cell, answers "what do the others do during step `t`" for every `t`
//! with one clamped row read; and a search that must respect those paths needs time in its
//! state only up to `H`. Two tables: *hard* paths must not be conflicted (they are
//! constraints), *soft* paths are only counted (the conflict-avoidance table of ID).

use crate::model::Cell;

/// One table of paths, row `t` = each agent's move during step `t` (row `H` = all waiting).
#[derive(Default, Clone, Debug)]
struct Table {
    agents: usize,
    horizon: usize,
    moves: Vec<(Cell, Cell)>,
}

impl Table {
    fn set<'a>(&mut self, paths: impl Iterator<Item = &'a [Cell]> + Clone) {
        self.agents = paths.clone().count();
        self.horizon = paths
            .clone()
            .map(|p| p.len().saturating_sub(1))
            .max()
            .unwrap_or(0);
        self.moves.clear();
        for t in 0..=self.horizon {
            for p in paths.clone() {
                let last = p.len() - 1;
                self.moves.push((p[t.min(last)], p[(t + 1).min(last)]));
            }
        }
    }

    #[inline(always)]
    fn row(&self, t: usize) -> &[(Cell, Cell)] {
        let t = t.min(self.horizon);
        &self.moves[t * self.agents..(t + 1) * self.agents]
    }
}

/// The other groups' paths as seen by one group's search.
#[derive(Default, Clone, Debug)]
pub struct Context {
    hard: Table,
    soft: Table,
}

impl Context {
    /// No other paths: the group is planned alone.
    pub fn clear(&mut self) {
        self.set_hard(std::iter::empty());
        self.set_soft(std::iter::empty());
    }

    /// The paths the group must not conflict with. Each must be non-empty and end on its
    /// agent's goal.
    pub fn set_hard<'a>(&mut self, paths: impl Iterator<Item = &'a [Cell]> + Clone) {
        self.hard.set(paths);
    }

    /// The paths whose conflicts the group should avoid when it costs nothing.
    pub fn set_soft<'a>(&mut self, paths: impl Iterator<Item = &'a [Cell]> + Clone) {
        self.soft.set(paths);
    }

    /// The time from which every hard path is at rest (0 when there are none).
    #[inline(always)]
    pub fn hard_horizon(&self) -> usize {
        self.hard.horizon
    }

    /// Whether there are hard paths at all.
    #[inline(always)]
    pub fn has_hard(&self) -> bool {
        self.hard.agents > 0
    }

    /// The hard agents' moves during step `t` (clamped to the horizon).
    #[inline(always)]
    pub fn hard_row(&self, t: usize) -> &[(Cell, Cell)] {
        self.hard.row(t)
    }

    /// The soft agents' moves during step `t` (clamped to their horizon).
    #[inline(always)]
    pub fn soft_row(&self, t: usize) -> &[(Cell, Cell)] {
        self.soft.row(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_clamp_to_rest_on_the_goal() {
        let mut c = Context::default();
        let a = [Cell(1), Cell(2), Cell(3)];
        let b = [Cell(9)];
        c.set_hard([&a[..], &b[..]].into_iter());
        assert_eq!(c.hard_horizon(), 2);
        assert_eq!(c.hard_row(0), &[(Cell(1), Cell(2)), (Cell(9), Cell(9))]);
        assert_eq!(c.hard_row(1), &[(Cell(2), Cell(3)), (Cell(9), Cell(9))]);
        assert_eq!(c.hard_row(2), &[(Cell(3), Cell(3)), (Cell(9), Cell(9))]);
        assert_eq!(c.hard_row(50), c.hard_row(2));
        c.clear();
        assert!(!c.has_hard());
        assert!(c.hard_row(7).is_empty());
    }
}
