//! Conflicts between two agents' paths under the project's separation rule, and their split.
//!
//! A conflict is a pair of moves made in the same second whose closest approach
//! is not greater than the separation (`problem.rule()`: vertex, swap and, at 0.8, the
//! right-angle following conflict). A valid joint plan cannot contain both moves, so forbidding
//! agent i's move in one child and agent j's in the other loses no valid plan. Where the two
//! agents' cells after the step are themselves too close, every pair of moves into those cells
//! conflicts, so the stronger vertex constraints are used instead; the unit tests check both
//! splits exhaustively.

use crate::model::{Cell, Grid, SeparationRule, cell_at as at};
use crate::search::conflicts;

use super::constraint::Constraint;

/// How a conflict's children change cost (computed from the two agents' MDDs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Cardinality {
    /// Both children are more expensive.
    Cardinal = 0,
    /// One child is more expensive.
    SemiCardinal = 1,
    /// Neither child need be more expensive.
    NonCardinal = 2,
    /// Not classified (MDDs off).
    Unknown = 3,
}

/// The first conflict between two agents, as their moves during step `t`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Conflict {
    /// The lower-numbered agent.
    pub i: u32,
    /// The other agent.
    pub j: u32,
    /// The step.
    pub t: u32,
    /// Agent i's move `(from, to)`.
    pub a: (Cell, Cell),
    /// Agent j's move `(from, to)`.
    pub b: (Cell, Cell),
}

impl Conflict {
    /// The two children's constraints, on agent `i` and on agent `j`.
    pub fn split(&self, grid: &Grid, rule: &SeparationRule) -> (Constraint, Constraint) {
        split(grid, rule, self.t, self.a, self.b)
    }
}

/// The split of a conflict between move `a` of one agent and move `b` of another during step
/// `t`: vertex constraints at `t + 1` when the cells they end on are too close, otherwise
/// move constraints.
pub fn split(
    grid: &Grid,
    rule: &SeparationRule,
    t: u32,
    a: (Cell, Cell),
    b: (Cell, Cell),
) -> (Constraint, Constraint) {
    if rule.conflict_static(grid, a.1, b.1) {
        (
            Constraint::Vertex {
                cell: a.1,
                t: t + 1,
            },
            Constraint::Vertex {
                cell: b.1,
                t: t + 1,
            },
        )
    } else {
        (
            Constraint::Move {
                from: a.0,
                to: a.1,
                t,
            },
            Constraint::Move {
                from: b.0,
                to: b.1,
                t,
            },
        )
    }
}

/// The first step at which paths `pi` (agent `i`) and `pj` (agent `j`) conflict, if any.
pub fn first_conflict(
    grid: &Grid,
    rule: &SeparationRule,
    i: u32,
    pi: &[Cell],
    j: u32,
    pj: &[Cell],
) -> Option<Conflict> {
    let t = conflicts::first_conflict(grid, rule, pi, pj, usize::MAX)?;
    Some(Conflict {
        i,
        j,
        t: t as u32,
        a: (at(pi, t), at(pi, t + 1)),
        b: (at(pj, t), at(pj, t + 1)),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Move;

    /// Every move of an agent during one step on a 7×7 open grid, as `(from, to)`.
    fn all_moves(g: &Grid) -> Vec<(Cell, Cell)> {
        let mut out = Vec::new();
        for &c in g.free_cells() {
            for m in Move::ALL {
                if let Some(d) = g.step(c, m) {
                    out.push((c, d));
                }
            }
        }
        out
    }

    /// The split is complete: for every pair of agents' conflicting moves during a step, any
    /// pair of moves that breaks *both* children's constraints is itself a conflict. So every
    /// valid joint plan (which has no conflicting pair at any step) satisfies at least one of
    /// the two children, and CBS's split loses no solution. Exhaustive over all pairs of unit
    /// grid moves on an open 7×7 grid (every relative offset within the rule's radius).
    #[test]
    fn split_is_complete() {
        let g = Grid::new(7, 7, |_, _| true);
        let moves = all_moves(&g);
        for sep in [0.5, 0.8, 1.0] {
            let rule = SeparationRule::new(sep);
            let (mut conflicts, mut vertex) = (0, 0);
            for &a in &moves {
                for &b in &moves {
                    if !rule.conflict(&g, a.0, a.1, b.0, b.1) {
                        continue;
                    }
                    conflicts += 1;
                    let (ci, cj) = split(&g, &rule, 3, a, b);
                    vertex += matches!(ci, Constraint::Vertex { .. }) as usize;
                    // Each child forbids its own agent's conflicting move.
                    assert!(ci.forbids(a.0, a.1, 3) && cj.forbids(b.0, b.1, 3));
                    for &a2 in &moves {
                        if !ci.forbids(a2.0, a2.1, 3) {
                            continue;
                        }
                        for &b2 in &moves {
                            if cj.forbids(b2.0, b2.1, 3) {
                                assert!(
                                    rule.conflict(&g, a2.0, a2.1, b2.0, b2.1),
                                    "sep {sep}: split of {a:?}/{b:?} forbids valid {a2:?}/{b2:?}"
                                );
                            }
                        }
                    }
                    // Constraints only ever concern step 3 (vertex: time 4).
                    assert!(!ci.forbids(a.0, a.1, 2) && !ci.forbids(a.0, a.1, 4));
                }
            }
            assert!(
                conflicts > 0 && vertex > 0 && vertex < conflicts,
                "sep {sep}"
            );
        }
    }

    /// The CAT's shortcut for separations below 1: a conflicting pair of moves always shares a
    /// cell (one agent's cell at `t` or `t + 1` is among the other's two cells).
    #[test]
    fn small_separation_conflicts_share_a_cell() {
        let g = Grid::new(7, 7, |_, _| true);
        let moves = all_moves(&g);
        for sep in [0.5, 0.8, 0.99] {
            let rule = SeparationRule::new(sep);
            for &a in &moves {
                for &b in &moves {
                    if rule.conflict(&g, a.0, a.1, b.0, b.1) {
                        assert!(
                            [a.0, a.1].contains(&b.0) || [a.0, a.1].contains(&b.1),
                            "{a:?} {b:?}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn finds_the_right_angle_conflict_only_at_0_8() {
        // Agent 0 goes right along the top row; agent 1 comes up into (1,0) as 0 leaves it.
        let g = Grid::new(3, 2, |_, _| true);
        let c = |x, y| g.cell_at(x, y).unwrap();
        let p0 = [c(0, 0), c(1, 0), c(2, 0)];
        let p1 = [c(1, 1), c(1, 1), c(1, 0)];
        for (sep, want) in [(0.5, None), (0.8, Some(1))] {
            let rule = SeparationRule::new(sep);
            let found = first_conflict(&g, &rule, 0, &p0, 1, &p1).map(|k| k.t);
            assert_eq!(found, want, "sep {sep}");
        }
    }
}
