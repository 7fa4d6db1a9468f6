//! LaCAM*: complete (a plan wherever the brute-force oracle finds one, `infeasible` after
//! exhausting the configurations wherever it proves none), optimal when its search is
//! exhausted with a plan, deterministic, and fast at scale under the separation rule.

mod common;

use std::sync::Arc;
use std::time::Duration;

use common::bundled::movingai_problem;
use common::oracle::{OracleObjective, optimum};
use marrt::rng::{below, chance, rng_for};
use marrt::{Agent, Grid, Instance, Objective, Problem, Settings, Status, solve_by_name};

fn settings(ms: u64) -> Settings {
    Settings {
        time_limit: Duration::from_millis(ms),
        ..Settings::default()
    }
}

/// Tiny instances at four separations, dense enough that some are infeasible although every
/// goal is reachable alone.
fn tiny_instances() -> Vec<Instance> {
    let mut out = Vec::new();
    for k in 0..200u64 {
        let mut rng = rng_for(77, &[k]);
        let (w, h) = [(3, 3), (4, 3), (4, 4), (5, 3), (5, 4)][k as usize % 5];
        let n = 2 + (k / 5 % 2) as usize;
        let sep = [0.5, 0.8, 1.0, 1.5][(k / 10 % 4) as usize];
        let grid = Arc::new(Grid::new(w, h, |_, _| !chance(&mut rng, 0.2)));
        let free = grid.free_cells().to_vec();
        let mut pick = || free[below(&mut rng, free.len() as u64) as usize];
        let agents: Vec<Agent> = (0..n)
            .map(|_| Agent {
                start: pick(),
                goal: pick(),
            })
            .collect();
        // Draws whose starts or goals are too close are not instances; skip them.
        if let Ok(inst) = Instance::new(format!("tiny-{k}"), grid, agents, sep)
            && !Problem::new(inst.clone()).is_trivially_infeasible()
        {
            out.push(inst);
        }
    }
    out
}

#[test]
fn complete_and_optimal_when_exhausted_against_the_oracle() {
    let (mut solved, mut proved_optimal, mut infeasible) = (0, 0, 0);
    for inst in tiny_instances() {
        let best = optimum(&inst, OracleObjective::Cost, 2_000_000);
        let p = Problem::new(inst);
        let r = solve_by_name(&p, "lacam", &settings(20_000)).unwrap();
        match best {
            Some(opt) => {
                assert_eq!(r.status, Status::Solved, "{}: {:?}", r.name, r.error);
                let cost = r.cost.unwrap();
                assert!(
                    cost >= opt,
                    "{}: cost {cost} below the optimum {opt}",
                    r.name
                );
                // Ample time on a tiny space: the search ends exhausted, so it proves.
                assert!(r.optimal, "{}: did not exhaust in {} ms", r.name, r.time_ms);
                assert_eq!(
                    cost, opt,
                    "{}: claimed optimal at {cost}, optimum {opt}",
                    r.name
                );
                solved += 1;
                proved_optimal += usize::from(r.lower_bound != Some(opt));
            }
            None => {
                assert_eq!(r.status, Status::Infeasible, "{}: {:?}", r.name, r.error);
                infeasible += 1;
            }
        }
    }
    assert!(solved >= 60, "only {solved} solvable instances");
    assert!(infeasible >= 5, "only {infeasible} infeasible instances");
    assert!(
        proved_optimal >= 20,
        "only {proved_optimal} optima above the lower bound proved"
    );
}

#[test]
fn a_swap_in_a_corridor_is_infeasible_and_a_pocket_makes_it_solvable() {
    let corridor = Arc::new(Grid::new(4, 1, |_, _| true));
    let swap = [([0, 0], [3, 0]), ([3, 0], [0, 0])];
    let inst = Instance::from_coords("corridor", corridor, &swap, 0.5).unwrap();
    let r = solve_by_name(&Problem::new(inst), "lacam", &settings(5_000)).unwrap();
    assert_eq!(r.status, Status::Infeasible);

    // . . . .
    // @ . @ @
    let pocket = Arc::new(Grid::new(4, 2, |x, y| y == 0 || x == 1));
    for sep in [0.5, 0.8] {
        let inst = Instance::from_coords("pocket", pocket.clone(), &swap, sep).unwrap();
        let best = optimum(&inst, OracleObjective::Cost, 100_000).unwrap();
        let r = solve_by_name(&Problem::new(inst), "lacam", &settings(5_000)).unwrap();
        assert_eq!(r.status, Status::Solved, "sep {sep}");
        assert!(r.optimal, "sep {sep}");
        assert_eq!(r.cost, Some(best), "sep {sep}");
    }
}

/// At 0.8 a pushed agent can only leave straight ahead of its pusher, so two agents heading
/// for each other's cells pass only when one waits while the other steps aside. On an open
/// 10 × 10 grid with 32 adjacent pairs to swap, PIBT doing that itself reaches the first plan
/// in a median of under 120 configurations over eight seeds (about 75; pushing the pair along
/// straight instead, about 200). Guide paths are off: they route the pairs apart, which is
/// not what this measures.
#[test]
fn head_on_pairs_pass_at_separation_0_8_without_a_long_search() {
    let grid = Arc::new(Grid::new(10, 10, |_, _| true));
    let mut pairs = Vec::new();
    for y in 1..9 {
        for x in (1..8).step_by(2) {
            pairs.push(([x, y], [x + 1, y]));
            pairs.push(([x + 1, y], [x, y]));
        }
    }
    let inst = Instance::from_coords("swaps", grid, &pairs, 0.8).unwrap();
    let p = Problem::new(inst);
    let mut configurations: Vec<u64> = (1..=8)
        .map(|seed| {
            let mut s = settings(20_000);
            s.seed = seed;
            s.params.insert("anytime".into(), "false".into());
            s.params.insert("guide".into(), "false".into());
            let r = solve_by_name(&p, "lacam", &s).unwrap();
            assert_eq!(r.status, Status::Solved, "seed {seed}: {:?}", r.error);
            r.stats["configurations"].as_u64().unwrap()
        })
        .collect();
    configurations.sort_unstable();
    let median = (configurations[3] + configurations[4]) / 2;
    assert!(median < 120, "configurations {configurations:?}");
}

#[test]
fn soc_plans_are_priced_by_soc_and_never_beat_its_optimum() {
    let mut compared = 0;
    for inst in tiny_instances().into_iter().take(60) {
        let Some(opt) = optimum(&inst, OracleObjective::Soc, 2_000_000) else {
            continue;
        };
        let s = Settings {
            objective: Objective::Soc,
            ..settings(2_000)
        };
        let r = solve_by_name(&Problem::new(inst), "lacam", &s).unwrap();
        assert_eq!(r.status, Status::Solved, "{}", r.name);
        assert!(r.soc.unwrap() >= opt, "{}", r.name);
        assert_eq!(r.trace.last().map(|t| t.1), r.soc, "{}", r.name);
        compared += 1;
    }
    assert!(compared >= 20);
}

#[test]
fn hundreds_of_agents_at_both_rules_and_the_same_plan_for_the_same_seed() {
    for (map, agents, sep) in [
        ("random-32-32-10", 300, 0.5),
        ("warehouse-10-20-10-2-1", 300, 0.5),
        ("random-32-32-10", 50, 0.8),
        ("random-32-32-20", 10, 1.0),
        ("random-32-32-20", 10, 1.5),
    ] {
        let p = movingai_problem(map, agents, sep);
        let s = Settings {
            max_iterations: Some(3_000),
            ..settings(30_000)
        };
        let a = solve_by_name(&p, "lacam", &s).unwrap();
        assert_eq!(
            a.status,
            Status::Solved,
            "{map} {agents} {sep}: {:?}",
            a.error
        );
        assert!(a.cost.unwrap() >= a.lower_bound.unwrap());
        let b = solve_by_name(&p, "lacam", &s).unwrap();
        assert_eq!(
            (a.cost, &a.paths),
            (b.cost, &b.paths),
            "{map}: not deterministic"
        );
    }
}

#[test]
fn the_time_limit_holds_at_a_thousand_agents_including_the_tables() {
    let p = movingai_problem("warehouse-10-20-10-2-1", 1000, 0.8);
    let r = solve_by_name(&p, "lacam", &settings(300)).unwrap();
    // Generous: the machine may be busy. The tables are built inside the limit: a plan
    // needs every agent's table, and a set-up the limit cuts short ends the run (a timeout
    // without a plan) instead of running on past the limit.
    assert!(r.time_ms < 300.0 + 150.0, "took {} ms", r.time_ms);
    if r.cost.is_some() {
        assert!(p.has_distance(999), "a plan without every agent's table");
    } else {
        assert_eq!(r.status, Status::Timeout, "{:?}", r.error);
    }
}

/// The validator checks only nearby pairs beyond 64 agents (what keeps a 1000-agent result
/// line inside the time limit); it must report exactly what checking every pair reports.
#[test]
fn the_validators_bucketed_pair_check_agrees_with_all_pairs() {
    use marrt::model::separation::conflicts_exact;
    use marrt::model::separation_violation;
    let mut differing_outcomes = [0; 2];
    for seed in 0..40u64 {
        let mut rng = rng_for(seed, &[5]);
        let side = 30 + (seed % 4) as i64 * 10;
        let sep = [0.5, 0.8, 1.0, 2.2][(seed % 4) as usize];
        // Even seeds: agents on a lattice 6 apart, short walks (often valid); odd seeds:
        // anywhere in a small square (conflicts).
        let spread = seed % 2 == 0;
        let paths: Vec<Vec<[i64; 2]>> = (0..80)
            .map(|k| {
                let mut p = if spread {
                    [6 * (k % 10), 6 * (k / 10)]
                } else {
                    [
                        below(&mut rng, side as u64) as i64,
                        below(&mut rng, side as u64) as i64,
                    ]
                };
                let mut path = vec![p];
                for _ in 0..below(&mut rng, if spread { 3 } else { 12 }) {
                    let (dx, dy) =
                        [(0, 0), (1, 0), (-1, 0), (0, 1), (0, -1)][below(&mut rng, 5) as usize];
                    p = [p[0] + dx, p[1] + dy];
                    path.push(p);
                }
                path
            })
            .collect();
        let horizon = paths.iter().map(|p| p.len() - 1).max().unwrap();
        let at = |p: &Vec<[i64; 2]>, t: usize| p[t.min(p.len() - 1)];
        let mut expected = None;
        'outer: for t in 0..horizon.max(1) {
            for j in 0..paths.len() {
                for i in 0..j {
                    let (a0, a1) = (at(&paths[i], t), at(&paths[i], t + 1));
                    let (b0, b1) = (at(&paths[j], t), at(&paths[j], t + 1));
                    let r = (a0[0] - b0[0], a0[1] - b0[1]);
                    let v = (
                        (a1[0] - a0[0]) - (b1[0] - b0[0]),
                        (a1[1] - a0[1]) - (b1[1] - b0[1]),
                    );
                    if conflicts_exact(r, v, sep * sep) {
                        expected = Some((i, j, t));
                        break 'outer;
                    }
                }
            }
        }
        let got = separation_violation(&paths, sep).map(|e| match e {
            marrt::PlanError::Conflict {
                first, second, t, ..
            } => (first, second, t),
            other => panic!("{other}"),
        });
        assert_eq!(got, expected, "seed {seed}");
        differing_outcomes[usize::from(got.is_some())] += 1;
    }
    assert!(
        differing_outcomes.iter().all(|&k| k > 0),
        "{differing_outcomes:?}"
    );
}

/// A draw is a whole PIBT step, so the draws of one expansion read the clock: with
/// `draws` at its largest a solve still ends at its limit (without the read, one
/// expansion's four billion draws ran for minutes).
#[test]
fn the_draws_of_one_expansion_stop_at_the_limit() {
    let problem = movingai_problem("random-32-32-10", 50, 0.5);
    let mut s = settings(100);
    s.params.insert("draws".into(), u32::MAX.to_string());
    let started = std::time::Instant::now();
    let r = solve_by_name(&problem, "lacam", &s).unwrap();
    assert!(r.error.is_none(), "{:?}", r.error);
    assert!(
        started.elapsed() < Duration::from_secs(5),
        "took {:?}",
        started.elapsed()
    );
}
