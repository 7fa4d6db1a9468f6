//! Random valid instances through every registered solver with a short limit: grids from 1×1
//! to 40×40 (often a single row or column), separations 0.3–2.5, 1–12 agents. Every
//! `solved` plan is valid (the solve validates it, so an invalid one would be an `error`),
//! no line is an `error`, and every `infeasible` is confirmed by the brute-force oracle
//! where the instance is small enough for it.

mod common;

use std::sync::Arc;
use std::time::Duration;

use common::oracle::{OracleObjective, optimum};
use marrt::{Agent, Grid, Instance, Problem, Settings, Status, algorithms::REGISTRY, solve};
use proptest::prelude::*;

/// Shape, obstacles, separation, agents and a seed for placing them.
fn spec() -> impl Strategy<Value = (u32, u32, f64, f64, usize, u64)> {
    let side = prop_oneof![Just(1u32), 1..=40u32, 2..=8u32];
    (
        side.clone(),
        side,
        0.0..0.25f64,
        0.3..2.5f64,
        1..=12usize,
        any::<u64>(),
    )
}

/// Builds the instance: obstacles drawn from the seed, then starts and goals placed greedily
/// on free cells more than the separation apart (fewer agents when the map has no room).
fn build((w, h, obstacles, sep, n, seed): (u32, u32, f64, f64, usize, u64)) -> Option<Instance> {
    let mut rng = marrt::rng::rng_for(seed, &[w as u64, h as u64]);
    let grid = Arc::new(Grid::new(w, h, |_, _| {
        !marrt::rng::chance(&mut rng, obstacles)
    }));
    let free = grid.free_cells().to_vec();
    if free.is_empty() {
        return None;
    }
    let far = |a: marrt::Cell, b: marrt::Cell| {
        let ((ax, ay), (bx, by)) = (grid.xy(a), grid.xy(b));
        let (dx, dy) = (ax as f64 - bx as f64, ay as f64 - by as f64);
        (dx * dx + dy * dy).sqrt() > sep
    };
    let mut pick = |taken: &[marrt::Cell]| {
        (0..20).find_map(|_| {
            let c = free[marrt::rng::below(&mut rng, free.len() as u64) as usize];
            taken.iter().all(|&t| far(c, t)).then_some(c)
        })
    };
    let (mut starts, mut goals) = (Vec::new(), Vec::new());
    for _ in 0..n {
        let (Some(s), Some(g)) = (pick(&starts), pick(&goals)) else {
            break;
        };
        starts.push(s);
        goals.push(g);
    }
    let agents: Vec<Agent> = starts
        .into_iter()
        .zip(goals)
        .map(|(start, goal)| Agent { start, goal })
        .collect();
    let name = format!("fuzz-{w}x{h}-n{}-sep{sep:.2}-s{seed}", agents.len());
    Some(Instance::new(name, grid, agents, sep).expect("placed more than the separation apart"))
}

/// Whether the oracle can search the instance: the joint states are few.
fn oracle_sized(inst: &Instance) -> bool {
    let cells = inst.grid().free_cells().len() as f64;
    cells.powi(inst.num_agents() as i32) <= 20_000.0
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 100, ..ProptestConfig::default() })]

    #[test]
    fn every_solver_answers_random_instances(s in spec()) {
        let Some(inst) = build(s) else { return Ok(()) };
        let settings = Settings {
            time_limit: Duration::from_millis(20),
            threads: 1,
            ..Settings::default()
        };
        let problem = Problem::new(inst.clone());
        let mut oracle = None;
        for solver in REGISTRY {
            let r = solve(&problem, *solver, &settings);
            let who = format!("{} on {}", solver.name(), inst.name());
            // A solver may refuse a separation it is not meant for (lacam-retime from 1 on).
            if r.status == Status::Error && !solver.declaration().capabilities.meant_for_separation(inst.separation()) {
                continue;
            }
            prop_assert!(r.status != Status::Error, "{}: {:?}", who, r.error);
            if r.status == Status::Infeasible && oracle_sized(&inst) {
                let best = *oracle.get_or_insert_with(|| optimum(&inst, OracleObjective::Cost, 1 << 22));
                prop_assert_eq!(best, None, "{}: claims infeasible", who);
            }
            if r.status == Status::Solved && r.optimal && oracle_sized(&inst) {
                let best = *oracle.get_or_insert_with(|| optimum(&inst, OracleObjective::Cost, 1 << 22));
                prop_assert_eq!(best, r.cost, "{}: claims optimal", who);
            }
        }
    }
}
