//! CBS constraints: what one child of a constraint-tree split forbids one agent to do.
//!
//! A conflict under the separation rule is a pair of *moves* made in the same
//! second, so the basic constraint forbids one move (`from → to` during step `t`, a wait when
//! `from == to`); where the two agents' cells at `t + 1` are themselves too close, the stronger
//! vertex constraint (not on `cell` at time `t`) is used. An agent's constraints are gathered
//! into a [`ConstraintTable`] that the low level queries in O(1), and that also knows the
//! earliest time the agent may finish on its goal (after the last constraint that a resting
//! agent would break).

use rustc_hash::FxHashSet;

use crate::model::{Cell, cell_at};
use crate::search::spacetime::HardConstraints;

/// One constraint on one agent.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Constraint {
    /// The agent may not be on `cell` at time `t`.
    Vertex {
        /// The forbidden cell.
        cell: Cell,
        /// The time.
        t: u32,
    },
    /// The agent may not move `from → to` during step `t` (from time `t` to `t + 1`);
    /// `from == to` forbids a wait.
    Move {
        /// The cell at `t`.
        from: Cell,
        /// The cell at `t + 1`.
        to: Cell,
        /// The step.
        t: u32,
    },
}

impl Constraint {
    /// Whether the move `from → to` during step `t` breaks this constraint.
    #[inline]
    pub fn forbids(&self, from: Cell, to: Cell, t: u32) -> bool {
        match *self {
            Constraint::Vertex { cell, t: ct } => ct == t + 1 && cell == to,
            Constraint::Move {
                from: f,
                to: g,
                t: ct,
            } => ct == t && f == from && g == to,
        }
    }

    /// Whether a path breaks this constraint (the agent rests on its last cell forever).
    pub fn violated_by(&self, path: &[Cell]) -> bool {
        let at = |t: usize| cell_at(path, t);
        match *self {
            Constraint::Vertex { cell, t } => at(t as usize) == cell,
            Constraint::Move { from, to, t } => at(t as usize) == from && at(t as usize + 1) == to,
        }
    }
}

/// One agent's constraints, indexed for the low level.
#[derive(Clone, Debug, Default)]
pub struct ConstraintTable {
    vertex: FxHashSet<(Cell, u32)>,
    moves: FxHashSet<(Cell, Cell, u32)>,
    /// The earliest time at which the agent may arrive on its goal for good.
    finish_min: u32,
    /// One past the latest time any constraint mentions: from then on the agent is free.
    free_from: u32,
}

impl ConstraintTable {
    /// The table of `constraints` for an agent whose goal is `goal`.
    pub fn new<'a>(goal: Cell, constraints: impl IntoIterator<Item = &'a Constraint>) -> Self {
        let mut table = ConstraintTable::default();
        for c in constraints {
            table.add(goal, *c);
        }
        table
    }

    fn add(&mut self, goal: Cell, c: Constraint) {
        match c {
            Constraint::Vertex { cell, t } => {
                self.vertex.insert((cell, t));
                self.free_from = self.free_from.max(t + 1);
                if cell == goal {
                    // Resting on the goal at time t would break it: finish after t.
                    self.finish_min = self.finish_min.max(t + 1);
                }
            }
            Constraint::Move { from, to, t } => {
                self.moves.insert((from, to, t));
                self.free_from = self.free_from.max(t + 2);
                if from == goal && to == goal {
                    // Resting would wait on the goal during step t.
                    self.finish_min = self.finish_min.max(t + 1);
                }
            }
        }
    }

    /// Whether the move `from → to` during step `t` is allowed.
    #[inline]
    pub fn allows(&self, from: Cell, to: Cell, t: u32) -> bool {
        (self.vertex.is_empty() || !self.vertex.contains(&(to, t + 1)))
            && (self.moves.is_empty() || !self.moves.contains(&(from, to, t)))
    }

    /// The earliest time at which the agent may end its path on its goal and rest there.
    #[inline]
    pub fn finish_min(&self) -> u32 {
        self.finish_min
    }

    /// From this time on no constraint applies: every state is free.
    #[inline]
    pub fn free_from(&self) -> u32 {
        self.free_from
    }

    /// Whether there are no constraints at all.
    pub fn is_empty(&self) -> bool {
        self.vertex.is_empty() && self.moves.is_empty()
    }
}

/// The space-time planner's view: constraints forbid moves, and the agent may rest on its
/// goal only after the last constraint that resting there would break.
impl HardConstraints for ConstraintTable {
    fn horizon(&self) -> u32 {
        self.free_from
    }

    #[inline]
    fn allows(&self, from: Cell, to: Cell, t: u32) -> bool {
        ConstraintTable::allows(self, from, to, t)
    }

    fn rest_from(&self, _goal: Cell) -> u32 {
        self.finish_min
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn goal_constraints_delay_the_finish() {
        let g = Cell(7);
        let t = ConstraintTable::new(
            g,
            &[
                Constraint::Vertex { cell: g, t: 4 },
                Constraint::Move {
                    from: g,
                    to: g,
                    t: 6,
                },
                Constraint::Vertex {
                    cell: Cell(3),
                    t: 9,
                },
            ],
        );
        assert_eq!(t.finish_min(), 7);
        assert_eq!(t.free_from(), 10);
        assert!(!t.allows(Cell(6), g, 3), "vertex at t+1");
        assert!(!t.allows(g, g, 6), "wait forbidden");
        assert!(t.allows(g, g, 5));
        let c = Constraint::Move {
            from: g,
            to: g,
            t: 6,
        };
        assert!(
            c.violated_by(&[Cell(1), g]),
            "resting agent waits at step 6"
        );
        assert!(!c.violated_by(&[Cell(1); 8]));
    }
}
