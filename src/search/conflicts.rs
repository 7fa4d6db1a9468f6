//! Where two agents' paths break the separation rule: the one pairwise check that CBS's
//! conflicts, independence detection's group conflicts and MA-RRT\*'s shortcuts stand on.
//!
//! A path is the agent's cell at every second from 0, resting on its last cell afterwards
//! ([`cell_at`]); step `t` is the pair of moves from second `t` to `t + 1`. Steps are
//! checked up to the longer path's end: after it both agents rest, and a valid instance's
//! goals keep the separation. The rule is the solvers' tabulated one
//! ([`SeparationRule::conflict`]); pairs of cells farther apart than its radius are skipped
//! without a lookup.

use crate::model::{Cell, Grid, SeparationRule, cell_at};

/// The first step `t < before` at which paths `pi` and `pj` conflict, if any. `before` lets
/// a caller that already knows an earlier conflict elsewhere stop there (`usize::MAX`: the
/// whole paths).
pub fn first_conflict(
    grid: &Grid,
    rule: &SeparationRule,
    pi: &[Cell],
    pj: &[Cell],
    before: usize,
) -> Option<usize> {
    let steps = (pi.len().max(pj.len()) - 1).min(before);
    let r = rule.radius();
    (0..steps).find(|&t| {
        let (a0, b0) = (cell_at(pi, t), cell_at(pj, t));
        let (ax, ay) = grid.xy(a0);
        let (bx, by) = grid.xy(b0);
        (ax as i32 - bx as i32).abs() <= r
            && (ay as i32 - by as i32).abs() <= r
            && rule.conflict(grid, a0, cell_at(pi, t + 1), b0, cell_at(pj, t + 1))
    })
}

/// Whether `q`, as one agent's path, keeps the separation with every path of `others` but
/// the one at `skip` (the agent's own, being replaced).
pub fn separated_from_all(
    grid: &Grid,
    rule: &SeparationRule,
    q: &[Cell],
    others: &[Vec<Cell>],
    skip: usize,
) -> bool {
    others
        .iter()
        .enumerate()
        .all(|(j, pj)| j == skip || first_conflict(grid, rule, q, pj, usize::MAX).is_none())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_right_angle_following_conflicts_at_0_8_only() {
        let grid = Grid::new(3, 3, |_, _| true);
        let c = |x, y| grid.cell_at(x, y).unwrap();
        // i moves right out of (1, 1) while j enters it from below, at step 1.
        let pi = [c(0, 1), c(1, 1), c(2, 1)];
        let pj = [c(1, 2), c(1, 2), c(1, 1), c(1, 0)];
        let strict = SeparationRule::new(0.8);
        let classic = SeparationRule::new(0.5);
        assert_eq!(
            first_conflict(&grid, &strict, &pi, &pj, usize::MAX),
            Some(1)
        );
        assert_eq!(
            first_conflict(&grid, &strict, &pi, &pj, 1),
            None,
            "before step 1"
        );
        assert_eq!(first_conflict(&grid, &classic, &pi, &pj, usize::MAX), None);
        let all = [pi.to_vec(), pj.to_vec()];
        assert!(!separated_from_all(&grid, &strict, &pi, &all, 0));
        assert!(separated_from_all(&grid, &classic, &pi, &all, 0));
    }
}
