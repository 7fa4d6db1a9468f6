//! MA-RRT* benchmarks: planner iterations per second on fixed paper instances, the ablation
//! of its design choices side by side, and the neighbour index against a linear scan.
//!
//! `cargo bench --bench rrt` (CI runs each once with `-- --test`). Every planner bench is a
//! solve of a fixed number of iterations on an instance whose optimum is not reached in that
//! many (so the count is exact), single-threaded unless the bench says otherwise; divan
//! reports iterations per second as the item throughput.

use std::time::Duration;

use divan::Bencher;
use divan::counter::ItemsCount;
use marrt::algorithms::marrt::index::Index;
use marrt::generate::{SetSpec, paper_instance};
use marrt::rng::{below, rng_for};
use marrt::{Grid, Problem, Settings, Status};

fn main() {
    divan::main();
}

/// The fixed instances of the issue: (size, agents, index).
const INSTANCES: [(u32, usize, usize); 3] = [(10, 8, 0), (30, 5, 4), (90, 10, 0)];
const ITERATIONS: u64 = 1000;

fn problem((size, agents, index): (u32, usize, usize)) -> Problem {
    let spec = SetSpec::paper(4, 1);
    Problem::new(paper_instance(size, agents, index, &spec).unwrap())
}

fn run(
    b: Bencher,
    algorithm: &str,
    inst: (u32, usize, usize),
    params: &[(&str, &str)],
    restarts: usize,
    threads: usize,
) {
    let problem = problem(inst);
    let mut settings = Settings {
        time_limit: Duration::from_secs(60),
        max_iterations: Some(ITERATIONS),
        restarts,
        threads,
        ..Settings::default()
    };
    for (k, v) in params {
        settings.params.insert((*k).into(), (*v).into());
    }
    b.counter(ItemsCount::new(ITERATIONS * restarts as u64))
        .bench(|| {
            let r = marrt::solve_by_name(&problem, algorithm, &settings).unwrap();
            assert!(r.status != Status::Error, "{:?}", r.error);
            r.cost
        });
}

/// Iterations per second of the two planners with their defaults.
#[divan::bench(args = INSTANCES, sample_count = 5)]
fn iterations_ismarrt(b: Bencher, inst: (u32, usize, usize)) {
    run(b, "ismarrt", inst, &[], 1, 1);
}

/// Iterations per second of MA-RRT* (uniform sampling).
#[divan::bench(args = [(10, 8, 0), (90, 10, 0)], sample_count = 5)]
fn iterations_marrt(b: Bencher, inst: (u32, usize, usize)) {
    run(b, "marrt", inst, &[], 1, 1);
}

/// The ablation on a 90×90 instance that no variant solves optimally within the iterations
/// (so every variant runs them all), one variant per arg: divide a variant's throughput by
/// `default`'s for the ratio. Quality ratios: `examples/rrt_ablation.rs`.
#[divan::bench(
    args = ["default", "manhattan", "radius", "hash", "restarts2_threads1", "restarts2_threads2"],
    sample_count = 5
)]
fn ablation_90x90(b: Bencher, variant: &str) {
    let inst = (90, 10, 1);
    match variant {
        "default" => run(b, "ismarrt", inst, &[], 1, 1),
        "manhattan" => run(b, "ismarrt", inst, &[("heuristic", "manhattan")], 1, 1),
        "radius" => run(b, "ismarrt", inst, &[("neighbours", "radius")], 1, 1),
        "hash" => run(b, "ismarrt", inst, &[("index", "hash")], 1, 1),
        "restarts2_threads1" => run(b, "ismarrt", inst, &[], 2, 1),
        "restarts2_threads2" => run(b, "ismarrt", inst, &[], 2, 2),
        _ => unreachable!(),
    }
}

/// A tree-like cloud of joint states: each a few random agent steps from an earlier one, as
/// RRT* grows them (a uniform cloud in 20 dimensions would flatter no index).
fn cloud(grid: &Grid, n: usize, size: usize) -> Vec<u32> {
    let mut rng = rng_for(5, &[size as u64]);
    let free = grid.free_cells();
    let mut states: Vec<u32> = (0..n)
        .map(|_| free[below(&mut rng, free.len() as u64) as usize].0)
        .collect();
    for v in 1..size {
        let p = below(&mut rng, v as u64) as usize;
        for i in 0..n {
            let mut c = states[p * n + i];
            for _ in 0..below(&mut rng, 6) {
                let steps = grid.steps(marrt::Cell(c));
                let t = steps[below(&mut rng, 5) as usize];
                if t != marrt::Cell::NONE {
                    c = t.0;
                }
            }
            states.push(c);
        }
    }
    states
}

/// k-nearest (k = 2e ln n) queries on a grown cloud of `size` states of `AGENTS` agents on
/// the 90×90 map: the spatial hash against the linear scan, to find where one beats the other.
#[divan::bench(args = [300, 3_000, 30_000], consts = [2, 5, 10], sample_count = 5)]
fn knn_hash<const AGENTS: usize>(b: Bencher, size: usize) {
    knn(b, size, AGENTS, true);
}

/// The linear scan of [`knn_hash`].
#[divan::bench(args = [300, 3_000, 30_000], consts = [2, 5, 10], sample_count = 5)]
fn knn_linear<const AGENTS: usize>(b: Bencher, size: usize) {
    knn(b, size, AGENTS, false);
}

fn knn(b: Bencher, size: usize, n: usize, hashed: bool) {
    let p = problem((90, 10, 0));
    let grid = p.grid();
    let states = cloud(grid, n, size + 256);
    let mut index = Index::new(grid, n, hashed);
    for v in 0..size {
        index.insert(grid, &states[v * n..(v + 1) * n]);
    }
    let k = (2.0 * std::f64::consts::E * (size as f64).ln()).ceil() as usize;
    let mut out = Vec::new();
    let mut q = 0;
    b.counter(ItemsCount::new(1usize)).bench_local(|| {
        q = (q + 1) % 256;
        let v = size + q;
        index.knn(grid, &states[v * n..(v + 1) * n], k, &mut out);
        out.len()
    });
}
