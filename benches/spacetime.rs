//! Benchmarks of the space-time planner: one agent's query across a 64×64 map with 10%
//! obstacles, behind 0 to 400 reserved agents (shortest paths between random cells, each
//! agent resting on its goal afterwards), in A* and in SIPP mode; and the cost of adding and
//! removing one path in a table of 400.
//!
//! Run: `cargo bench --bench spacetime`. CI runs every benchmark once with `cargo bench -- --test`.

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use marrt::model::DistanceTable;
use marrt::search::spacetime::{Free, Mode, PathOutcome, PathPlanner, PathQuery, PathTable};
use marrt::solver::StopCheck;
use marrt::{Cell, Grid, Instance, Objective, Problem, Settings, SolveContext};

fn main() {
    divan::main();
}

const SIDE: u32 = 64;

/// Settings whose deadline no benchmark reaches.
fn no_limit() -> Settings {
    Settings {
        time_limit: std::time::Duration::from_secs(24 * 3600),
        ..Settings::default()
    }
}

/// A deterministic pseudo-random number from `i`.
fn hash(i: u64) -> u64 {
    let mut z = i.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z ^ (z >> 31)
}

/// The map, the query's agent from one corner to the other, and `n` reserved paths.
fn setup(n: usize) -> (Problem, Vec<Vec<Cell>>) {
    let grid = Arc::new(Grid::new(SIDE, SIDE, |x, y| {
        let corner = (x < 2 && y < 2) || (x >= SIDE - 2 && y >= SIDE - 2);
        corner || !hash(u64::from(y * SIDE + x)).is_multiple_of(10)
    }));
    let inst = Instance::from_coords(
        "bench",
        grid.clone(),
        &[([0, 0], [i64::from(SIDE) - 1, i64::from(SIDE) - 1])],
        0.8,
    )
    .unwrap();
    let problem = Problem::new(inst);
    let free = grid.free_cells();
    let mut paths = Vec::new();
    let mut k = 1000;
    while paths.len() < n {
        k += 2;
        let s = free[(hash(k) % free.len() as u64) as usize];
        let g = free[(hash(k + 1) % free.len() as u64) as usize];
        if let Some(p) = DistanceTable::new(&grid, g).shortest_path(&grid, s) {
            paths.push(p);
        }
    }
    (problem, paths)
}

fn table<'a>(problem: &'a Problem, paths: &[Vec<Cell>]) -> PathTable<'a> {
    let mut t = PathTable::new(problem.grid(), problem.rule());
    for (k, p) in paths.iter().enumerate() {
        t.insert(k + 1, p);
    }
    t
}

fn query(b: divan::Bencher, n: usize, mode: Mode) {
    let (problem, paths) = setup(n);
    let table = table(&problem, &paths);
    let q = PathQuery {
        grid: problem.grid(),
        rule: problem.rule(),
        dist: problem.distance(0),
        start: problem.start(0),
        goal: problem.goal(0),
        objective: Objective::Cost,
        finish_min: 0,
        bound: u32::MAX,
        max_nodes: usize::MAX,
    };
    let ctx = SolveContext::new(
        &problem,
        &Settings::default(),
        Arc::new(AtomicBool::new(false)),
    );
    let mut planner = PathPlanner::new();
    b.bench_local(|| {
        let mut stop = StopCheck::new(&ctx, None);
        let out = planner.search(mode, &q, &table, &Free, &mut stop);
        assert!(matches!(
            out,
            PathOutcome::Found { .. } | PathOutcome::NoPath
        ));
        out
    });
}

/// A* over (cell, time) behind `n` reserved agents.
#[divan::bench(args = [0, 10, 100, 400])]
fn astar_query(b: divan::Bencher, n: usize) {
    query(b, n, Mode::AStar);
}

/// SIPP over safe intervals behind `n` reserved agents.
#[divan::bench(args = [0, 10, 100, 400])]
fn sipp_query(b: divan::Bencher, n: usize) {
    query(b, n, Mode::Sipp);
}

/// Replacing one agent's path in a table of 400: a removal and an insertion.
#[divan::bench]
fn replace_one_path_of_400(b: divan::Bencher) {
    let (problem, paths) = setup(401);
    let mut table = table(&problem, &paths[..400]);
    let mut flip = false;
    b.bench_local(|| {
        flip = !flip;
        let p = if flip { &paths[400] } else { &paths[0] };
        table.insert(1, p);
    });
}

/// A wall down the middle of an open 64×64 map with one door, held by a reserved agent for
/// 200 steps: the query's agent must wait that long. A* stores every `(cell, time)` it can
/// reach meanwhile; SIPP one interval per cell.
fn door(b: divan::Bencher, mode: Mode) {
    let mid = SIDE / 2;
    let grid = Arc::new(Grid::new(SIDE, SIDE, |x, y| x != mid || y == mid));
    let c = |x: u32, y: u32| grid.cell_at(i64::from(x), i64::from(y)).unwrap();
    let inst = Instance::from_coords(
        "door",
        grid.clone(),
        &[([0, i64::from(mid)], [i64::from(SIDE) - 1, i64::from(mid)])],
        0.8,
    )
    .unwrap();
    let problem = Problem::new(inst);
    let mut held = vec![c(mid, mid); 201];
    held.extend(
        DistanceTable::new(&grid, c(mid + 8, 0))
            .shortest_path(&grid, c(mid + 1, mid))
            .unwrap(),
    );
    let mut table = PathTable::new(problem.grid(), problem.rule());
    table.insert(1, &held);
    let q = PathQuery {
        grid: problem.grid(),
        rule: problem.rule(),
        dist: problem.distance(0),
        start: problem.start(0),
        goal: problem.goal(0),
        objective: Objective::Cost,
        finish_min: 0,
        bound: u32::MAX,
        max_nodes: usize::MAX,
    };
    let ctx = SolveContext::new(&problem, &no_limit(), Arc::new(AtomicBool::new(false)));
    let mut planner = PathPlanner::new();
    b.bench_local(|| {
        let mut stop = StopCheck::new(&ctx, None);
        let out = planner.search(mode, &q, &table, &Free, &mut stop);
        assert!(matches!(out, PathOutcome::Found { .. }), "{out:?}");
        out
    });
}

/// A* behind a door held for 200 steps.
#[divan::bench]
fn astar_door_held_200_steps(b: divan::Bencher) {
    door(b, Mode::AStar);
}

/// SIPP behind a door held for 200 steps.
#[divan::bench]
fn sipp_door_held_200_steps(b: divan::Bencher) {
    door(b, Mode::Sipp);
}
