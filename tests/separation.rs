//! The separation rule (defined in `marrt::model`) as a specification.
//!
//! The oracle here is brute force in exact integer arithmetic: the relative position of two
//! agents over a step is sampled at s = k/840 for every k in 0..=840. Since |v|² on the unit
//! grid is one of 0, 1, 2, 4, 5, 8 — all dividing 840 — the true minimiser
//! s* = −(r·v)/|v|² is among the samples, so the sampled minimum *is* the minimum, and the
//! comparison with d² = (p/q)² is done without rounding.

use marrt::{Move, SeparationRule, model::separation_violation};

/// Exact: is min over s of |r + s v|² <= (p/q)²?
fn oracle_conflict(r: (i64, i64), v: (i64, i64), p: i64, q: i64) -> bool {
    const N: i64 = 840;
    (0..=N).any(|k| {
        let x = N * r.0 + k * v.0;
        let y = N * r.1 + k * v.1;
        // |r + (k/N) v|² <= p²/q²  ⇔  q²(x² + y²) <= p² N²
        q * q * (x * x + y * y) <= p * p * N * N
    })
}

const SEPARATIONS: [(f64, i64, i64); 3] = [(0.5, 1, 2), (0.8, 4, 5), (1.0, 1, 1)];

#[test]
fn table_matches_brute_force_at_every_offset_and_move_pair() {
    for (sep, p, q) in SEPARATIONS {
        let rule = SeparationRule::new(sep);
        let mut conflicts = 0;
        // Offsets beyond 4 can never conflict for d ≤ 1; include them to check the cut-off.
        for dy in -5..=5 {
            for dx in -5..=5 {
                for ma in Move::ALL {
                    for mb in Move::ALL {
                        let (ax, ay) = ma.delta();
                        let (bx, by) = mb.delta();
                        let v = ((ax - bx) as i64, (ay - by) as i64);
                        let want = oracle_conflict((dx as i64, dy as i64), v, p, q);
                        assert_eq!(
                            rule.conflict_moves(dx, dy, ma, mb),
                            want,
                            "separation {sep}, offset ({dx}, {dy}), moves {ma:?} / {mb:?}"
                        );
                        conflicts += want as usize;
                    }
                }
            }
        }
        assert!(conflicts > 0);
    }
}

/// One step of two agents: a from `a0` to `a1`, b from `b0` to `b1`.
fn step(a0: [i64; 2], a1: [i64; 2], b0: [i64; 2], b1: [i64; 2]) -> Vec<Vec<[i64; 2]>> {
    vec![vec![a0, a1], vec![b0, b1]]
}

#[test]
fn the_five_named_cases_follow_spec_at_each_separation() {
    // (name, paths, conflict at 0.5, at 0.8, at 1.0)
    let cases = [
        (
            "vertex: both enter one cell",
            step([0, 1], [1, 1], [2, 1], [1, 1]),
            true,
            true,
            true,
        ),
        (
            "swap",
            step([0, 1], [1, 1], [1, 1], [0, 1]),
            true,
            true,
            true,
        ),
        (
            "right angle: a enters the cell b leaves sideways",
            step([1, 2], [1, 1], [1, 1], [2, 1]),
            false,
            true,
            true,
        ),
        (
            "straight following at distance 1",
            step([0, 1], [1, 1], [1, 1], [2, 1]),
            false,
            false,
            true,
        ),
        (
            "parallel passing on adjacent rows",
            step([0, 0], [1, 0], [1, 1], [0, 1]),
            false,
            false,
            true,
        ),
        (
            "waiting side by side",
            step([0, 0], [0, 0], [1, 0], [1, 0]),
            false,
            false,
            true,
        ),
        (
            "diagonal neighbours waiting",
            step([0, 0], [0, 0], [1, 1], [1, 1]),
            false,
            false,
            false,
        ),
    ];
    for (name, paths, c05, c08, c10) in cases {
        for (sep, want) in [(0.5, c05), (0.8, c08), (1.0, c10)] {
            let got = separation_violation(&paths, sep).is_some();
            assert_eq!(got, want, "{name} at separation {sep}");
        }
    }
}

#[test]
fn right_angle_closest_approach_is_one_over_root_two() {
    let paths = step([1, 2], [1, 1], [1, 1], [2, 1]);
    let Some(marrt::PlanError::Conflict { distance, t, .. }) = separation_violation(&paths, 0.8)
    else {
        panic!("expected a conflict");
    };
    assert_eq!(t, 0);
    assert!((distance - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12);
}

#[test]
fn agents_rest_on_their_goal_after_their_path_ends() {
    // b arrives at (2, 0) at t = 1 and stays; a passes through (2, 0) at t = 2.
    let paths = vec![vec![[0, 0], [1, 0], [2, 0], [3, 0]], vec![[2, 1], [2, 0]]];
    assert!(separation_violation(&paths, 0.5).is_some());
}
