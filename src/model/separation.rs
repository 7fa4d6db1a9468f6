//! The separation rule — the only conflict rule in the crate (defined in
//! [`crate::model`](crate::model#the-separation-rule-the-only-conflict-rule)).
//!
//! Two agents moving in straight lines at constant speed during one second have
//! a relative position `r + s·v`, `s ∈ [0, 1]`, whose smallest length has a closed form. That
//! formula is written once, in [`min_distance_sq`]; the validator calls it directly on any two
//! segments, and every solver calls it through [`SeparationRule`], which evaluates it once per
//! (relative offset, move of one agent, move of the other) on the unit grid and keeps the
//! answers in a table, so a solver's conflict check is a few array reads.
//!
//! On the unit grid both `r` and `v` are integer vectors, so the test is done in exact integer
//! arithmetic: `min |r + s·v|² = (|r|²|v|² − (r·v)²) / |v|²` at an interior minimum, and the
//! comparison with `d_sep²` multiplies out the denominator.

use super::grid::{Cell, Grid, Move};

/// The smallest squared distance between two points moving in straight lines at constant
/// speed over the same unit time interval: `a0 → a1` and `b0 → b1`.
///
/// This is the rule's formula (see [`crate::model`]): `r = a0 − b0`, `v = (a1 − a0) − (b1 − b0)`, minimum of
/// `|r + s·v|²` at `s* = clamp(−(r·v)/|v|², 0, 1)`, `s* = 0` when `v = 0`.
pub fn min_distance_sq(a0: [f64; 2], a1: [f64; 2], b0: [f64; 2], b1: [f64; 2]) -> f64 {
    let r = [a0[0] - b0[0], a0[1] - b0[1]];
    let v = [
        (a1[0] - a0[0]) - (b1[0] - b0[0]),
        (a1[1] - a0[1]) - (b1[1] - b0[1]),
    ];
    let vv = v[0] * v[0] + v[1] * v[1];
    let s = if vv == 0.0 {
        0.0
    } else {
        (-(r[0] * v[0] + r[1] * v[1]) / vv).clamp(0.0, 1.0)
    };
    let d = [r[0] + s * v[0], r[1] + s * v[1]];
    d[0] * d[0] + d[1] * d[1]
}

/// Whether two unit-time straight motions on the integer grid come closer than allowed, in
/// exact arithmetic: `r` is the relative offset at the start of the step and `v` the relative
/// displacement (both integer vectors). True means **conflict**: the smallest distance is not
/// greater than `separation`.
pub fn conflicts_exact(r: (i64, i64), v: (i64, i64), separation_sq: f64) -> bool {
    let rr = r.0 * r.0 + r.1 * r.1;
    let vv = v.0 * v.0 + v.1 * v.1;
    let rv = r.0 * v.0 + r.1 * v.1;
    // Squared minimum distance as a fraction num / den.
    let (num, den) = if vv == 0 || rv >= 0 {
        // Minimum at s = 0.
        (rr, 1)
    } else if -rv >= vv {
        // Minimum at s = 1: |r + v|².
        let (x, y) = (r.0 + v.0, r.1 + v.1);
        (x * x + y * y, 1)
    } else {
        (rr * vv - rv * rv, vv)
    };
    // Conflict when num / den <= d², i.e. not strictly greater.
    (num as f64) <= separation_sq * den as f64
}

/// The largest separation an instance may have, in cells.
///
/// The rule's table and the solvers' neighbourhood scans grow with the square of the
/// separation (a separation of 100 is a table of about a megabyte), so it is capped well above
/// any separation a team of agents on a grid uses; a larger one is refused as bad input
/// rather than exhausting memory.
pub const MAX_SEPARATION: f64 = 100.0;

/// The separation rule of one instance, tabulated for the unit grid.
///
/// `conflict(a_from, a_to, b_from, b_to)` is true when agents making those two moves in the
/// same second break the separation. Only offsets with `|dx|, |dy| <= radius` can conflict,
/// where `radius = ⌊d_sep⌋ + 2` (each agent moves at most 1, so the distance can shrink by at
/// most 2 in a step); the table covers exactly that square.
#[derive(Clone, Debug)]
pub struct SeparationRule {
    separation: f64,
    radius: i32,
    side: usize,
    /// Indexed by `((dy + R) * side + (dx + R)) * 25 + move_a * 5 + move_b`.
    table: Vec<bool>,
}

impl SeparationRule {
    /// Tabulates the rule for a separation distance `d_sep` in `(0, MAX_SEPARATION]`
    /// ([`MAX_SEPARATION`]; an [`crate::model::Instance`] has one).
    pub fn new(separation: f64) -> SeparationRule {
        assert!(
            separation > 0.0 && separation <= MAX_SEPARATION,
            "separation must be in (0, {MAX_SEPARATION}], got {separation}"
        );
        let radius = separation.floor() as i32 + 2;
        let side = (2 * radius + 1) as usize;
        let sep_sq = separation * separation;
        let mut table = vec![false; side * side * 25];
        for dy in -radius..=radius {
            for dx in -radius..=radius {
                for ma in Move::ALL {
                    for mb in Move::ALL {
                        let (ax, ay) = ma.delta();
                        let (bx, by) = mb.delta();
                        let v = ((ax - bx) as i64, (ay - by) as i64);
                        let i = Self::index_of(radius, side, dx, dy, ma, mb);
                        table[i] = conflicts_exact((dx as i64, dy as i64), v, sep_sq);
                    }
                }
            }
        }
        SeparationRule {
            separation,
            radius,
            side,
            table,
        }
    }

    #[inline(always)]
    fn index_of(radius: i32, side: usize, dx: i32, dy: i32, ma: Move, mb: Move) -> usize {
        (((dy + radius) as usize * side + (dx + radius) as usize) * 25)
            + ma.index() * 5
            + mb.index()
    }

    /// The separation distance `d_sep`.
    pub fn separation(&self) -> f64 {
        self.separation
    }

    /// The largest `|dx|` or `|dy|` between two agents' cells at which they may still conflict
    /// within one step.
    pub fn radius(&self) -> i32 {
        self.radius
    }

    /// Whether two agents at relative offset `(dx, dy)` (a's cell minus b's cell, before the
    /// step) conflict when a makes `ma` and b makes `mb`.
    #[inline(always)]
    pub fn conflict_moves(&self, dx: i32, dy: i32, ma: Move, mb: Move) -> bool {
        if dx.abs() > self.radius || dy.abs() > self.radius {
            return false;
        }
        self.table[Self::index_of(self.radius, self.side, dx, dy, ma, mb)]
    }

    /// Whether agent a stepping `a_from → a_to` and agent b stepping `b_from → b_to` in the
    /// same second conflict. Both steps must be primitives (wait or 4-adjacent), as in any
    /// plan on the motion graph.
    #[inline]
    pub fn conflict(
        &self,
        grid: &Grid,
        a_from: Cell,
        a_to: Cell,
        b_from: Cell,
        b_to: Cell,
    ) -> bool {
        let (ax, ay) = grid.xy(a_from);
        let (bx, by) = grid.xy(b_from);
        let dx = ax as i32 - bx as i32;
        let dy = ay as i32 - by as i32;
        if dx.abs() > self.radius || dy.abs() > self.radius {
            return false;
        }
        let ma = grid.primitive_between(a_from, a_to);
        let mb = grid.primitive_between(b_from, b_to);
        self.table[Self::index_of(self.radius, self.side, dx, dy, ma, mb)]
    }

    /// Whether two agents standing still on `a` and `b` are too close (for starts and goals,
    /// and for an agent that rests on its goal).
    #[inline]
    pub fn conflict_static(&self, grid: &Grid, a: Cell, b: Cell) -> bool {
        self.conflict(grid, a, a, b, b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SQRT_HALF: f64 = std::f64::consts::FRAC_1_SQRT_2;

    #[test]
    fn formula_matches_the_spec_examples() {
        // Right-angle following: a leaves (1,0) to the right, b enters (1,0) from below.
        let d = min_distance_sq([1.0, 0.0], [2.0, 0.0], [1.0, 1.0], [1.0, 0.0]).sqrt();
        assert!((d - SQRT_HALF).abs() < 1e-12);
        // Straight following at distance 1.
        let d = min_distance_sq([1.0, 0.0], [2.0, 0.0], [0.0, 0.0], [1.0, 0.0]).sqrt();
        assert!((d - 1.0).abs() < 1e-12);
        // Swap meets in the middle.
        assert_eq!(
            min_distance_sq([0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 0.0]),
            0.0
        );
    }

    #[test]
    fn static_conflict_is_exact_for_huge_separations() {
        // Squares of offsets up to a map's size and of separations up to 2^63 do not overflow.
        for sep in [2f64.powi(31), 2f64.powi(32), 2f64.powi(63), 1e9] {
            assert!(conflicts_exact((3, 0), (0, 0), sep * sep), "{sep}");
            assert!(
                conflicts_exact((65_535, 65_535), (0, 0), sep * sep),
                "{sep}"
            );
        }
        assert!(!conflicts_exact((3, 0), (0, 0), 2.9 * 2.9));
    }

    #[test]
    fn table_agrees_with_float_formula() {
        for sep in [0.5, 0.8, 1.0, 1.5, 2.3] {
            let rule = SeparationRule::new(sep);
            let r = rule.radius() + 1;
            for dy in -r..=r {
                for dx in -r..=r {
                    for ma in Move::ALL {
                        for mb in Move::ALL {
                            let (ax, ay) = ma.delta();
                            let (bx, by) = mb.delta();
                            let d2 = min_distance_sq(
                                [dx as f64, dy as f64],
                                [(dx + ax) as f64, (dy + ay) as f64],
                                [0.0, 0.0],
                                [bx as f64, by as f64],
                            );
                            // Away from the exact boundary the float formula is decisive.
                            if (d2 - sep * sep).abs() > 1e-9 {
                                assert_eq!(
                                    rule.conflict_moves(dx, dy, ma, mb),
                                    d2 <= sep * sep,
                                    "sep {sep} offset ({dx},{dy}) {ma:?} {mb:?}"
                                );
                            }
                        }
                    }
                }
            }
        }
    }

    /// Below separation 1, unit moves `a → u` and `b → t` conflict only through a cell they
    /// share: `t = u`, `b = u` or `t = a` (a wait "enters" its own cell). PIBT's three cell
    /// lookups rest on this, and so does retiming (entering cells empty at the start of a step
    /// is legal).
    #[test]
    fn below_one_moves_conflict_only_through_a_shared_cell() {
        for sep in [0.3, 0.5, 0.7, 0.75, 0.8, 0.95, 0.99, 0.999] {
            let rule = SeparationRule::new(sep);
            let r = rule.radius();
            for dy in -r..=r {
                for dx in -r..=r {
                    if (dx, dy) == (0, 0) {
                        continue;
                    }
                    for ma in Move::ALL {
                        for mb in Move::ALL {
                            // a starts at (dx, dy), b at the origin.
                            let (ax, ay) = ma.delta();
                            let u = (dx + ax, dy + ay);
                            let t = mb.delta();
                            let shared = t == u || u == (0, 0) || t == (dx, dy);
                            assert!(
                                shared || !rule.conflict_moves(dx, dy, ma, mb),
                                "sep {sep}: ({dx},{dy}) {ma:?} {mb:?}"
                            );
                        }
                    }
                }
            }
        }
    }
}
