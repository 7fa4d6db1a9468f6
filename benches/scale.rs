//! Benchmarks at scale: distance tables for a thousand agents, one PIBT step, LaCAM's first
//! plan on Moving AI maps and on a random 256×256 map with a thousand agents.
//!
//! Run: `cargo bench --bench scale`. `cargo bench -- --test` runs each once (the smoke mode).

#[path = "../tests/common/bundled.rs"]
mod bundled;

use std::hint::black_box;
use std::sync::Arc;
use std::time::Duration;

use bundled::movingai_problem;
use marrt::algorithms::lacam::PibtStepper;
use marrt::rng::{below, rng_for};
use marrt::{Agent, DistanceTable, Grid, Instance, Problem, Settings, solve_by_name};

fn main() {
    divan::main();
}

/// A 256×256 map with about 10 % of its cells blocked (a fixed hash, no file) and 1000
/// agents with distinct starts and goals spread over it.
fn map_256_n1000() -> Instance {
    let h = |x: u32, y: u32| (x.wrapping_mul(0x9E37_79B9) ^ y.wrapping_mul(0x85EB_CA6B)) % 10;
    let grid = Arc::new(Grid::new(256, 256, |x, y| h(x, y) != 0));
    let free = grid.free_cells();
    let agents = (0..1000)
        .map(|k| Agent {
            start: free[k * 37 % free.len()],
            goal: free[(k * 53 + 11_111) % free.len()],
        })
        .collect();
    Instance::new("map-256-n1000", grid, agents, 0.5).unwrap()
}

/// `Problem::new` for 1000 agents on 256×256: the separation table and one labelling of the
/// map's components (the distance tables come on first read).
#[divan::bench]
fn problem_new_256_n1000(b: divan::Bencher) {
    let inst = map_256_n1000();
    b.bench(|| Problem::new(black_box(inst.clone())));
}

/// One BFS distance table on the 256×256 map.
#[divan::bench]
fn table_256(b: divan::Bencher) {
    let inst = map_256_n1000();
    let goal = inst.agents()[0].goal;
    b.bench(|| DistanceTable::new(black_box(inst.grid()), goal));
}

/// The lower bound of 1000 agents on the warehouse map (161×63): each table grown as far as
/// its agent's start, as a solve does inside its time limit.
#[divan::bench(sample_count = 10)]
fn tables_warehouse_n1000(b: divan::Bencher) {
    let p = movingai_problem("warehouse-10-20-10-2-1", 1000, 0.5);
    b.with_inputs(|| Problem::new(p.instance().clone()))
        .bench_values(|p| p.lower_bound());
}

/// One PIBT step of every agent from the starts.
#[divan::bench(args = [
    ("random-32-32-10", 400, 0.5),
    ("random-32-32-10", 200, 0.8),
    ("warehouse-10-20-10-2-1", 1000, 0.5),
    ("den312d", 1000, 0.5),
])]
fn pibt_step(b: divan::Bencher, (map, n, sep): (&str, usize, f64)) {
    let p = movingai_problem(map, n, sep);
    let mut stepper = PibtStepper::new(&p, 1);
    let from: Vec<_> = (0..n).map(|i| p.start(i)).collect();
    let mut out = Vec::with_capacity(n);
    b.bench_local(|| stepper.step(black_box(&from), &mut out));
}

/// A whole solve that stops at LaCAM's first plan, tables included (a fresh problem each
/// time), at the classic rule and at 0.8, with guide paths (the default) and without: what
/// building them costs.
#[divan::bench(
    args = [
        ("random-32-32-10", 400, 0.5, true),
        ("random-32-32-10", 400, 0.5, false),
        ("random-32-32-10", 100, 0.8, true),
        ("warehouse-10-20-10-2-1", 500, 0.5, true),
        ("warehouse-10-20-10-2-1", 500, 0.5, false),
    ],
    sample_count = 10
)]
fn lacam_first_plan(b: divan::Bencher, (map, n, sep, guide): (&str, usize, f64, bool)) {
    let p = movingai_problem(map, n, sep);
    let mut s = Settings {
        time_limit: Duration::from_secs(30),
        ..Settings::default()
    };
    s.params.insert("anytime".into(), "false".into());
    s.params.insert("guide".into(), guide.to_string());
    b.with_inputs(|| Problem::new(p.instance().clone()))
        .bench_values(|p| {
            let r = solve_by_name(&p, "lacam", &s).unwrap();
            assert!(r.cost.is_some(), "{map} {n}: {:?}", r.status);
            r.cost
        });
}

/// A 256×256 map with 20 % of its cells blocked at random (seed 1) and 1000 agents with
/// distinct random starts and distinct random goals, all in one connected component.
fn random_256_20_n1000() -> Instance {
    let mut rng = rng_for(1, &[256, 20]);
    let blocked: Vec<bool> = (0..256 * 256).map(|_| below(&mut rng, 100) < 20).collect();
    let grid = Arc::new(Grid::new(256, 256, |x, y| !blocked[(y * 256 + x) as usize]));
    // The component of the middle-most free cell: nearly all free cells at 20 %.
    let free = grid.free_cells();
    let centre = DistanceTable::new(&grid, free[free.len() / 2]);
    let mut cells: Vec<_> = free
        .iter()
        .copied()
        .filter(|&c| centre.reaches(c))
        .collect();
    let mut pick = |k: usize| {
        // A partial Fisher–Yates shuffle: the first `k` cells become a random sample.
        for i in 0..k {
            let j = i + below(&mut rng, (cells.len() - i) as u64) as usize;
            cells.swap(i, j);
        }
        cells[..k].to_vec()
    };
    let starts = pick(1000);
    let goals = pick(1000);
    let agents = starts
        .into_iter()
        .zip(goals)
        .map(|(start, goal)| Agent { start, goal })
        .collect();
    Instance::new("random-256-256-20-n1000", grid, agents, 0.5).unwrap()
}

/// The tables of a solve's start on the random 256×256 map, 1000 agents: `lazy` is what a
/// solve pays before its search (each table grown as far as its agent's start, for the lower
/// bound), `whole` is one complete BFS per agent.
#[divan::bench(args = ["lazy", "whole"], sample_count = 5)]
fn tables_random_256_n1000(b: divan::Bencher, mode: &str) {
    let inst = random_256_20_n1000();
    b.with_inputs(|| inst.clone()).bench_values(|inst| {
        let p = Problem::new(inst);
        let lb = p.lower_bound();
        if mode == "whole" {
            p.distances().iter().for_each(|t| t.complete());
        }
        (lb, p)
    });
}

/// From `Problem::new` to LaCAM's first plan on the random 256×256 map, 1000 agents, with
/// the tables grown lazily by the search (`lazy`) or built whole first (`whole`): the
/// difference is what lazy growth saves end to end.
#[divan::bench(args = ["lazy", "whole"], sample_count = 3)]
fn lacam_first_plan_random_256_n1000(b: divan::Bencher, mode: &str) {
    let inst = random_256_20_n1000();
    let mut s = Settings {
        time_limit: Duration::from_secs(60),
        ..Settings::default()
    };
    s.params.insert("anytime".into(), "false".into());
    b.with_inputs(|| inst.clone()).bench_values(|inst| {
        let p = Problem::new(inst);
        if mode == "whole" {
            p.distances().iter().for_each(|t| t.complete());
        }
        let r = solve_by_name(&p, "lacam", &s).unwrap();
        assert!(r.cost.is_some(), "{:?}", r.status);
        r.cost
    });
}

/// 64 Ki reads of one complete table on the random 256×256 map at random cells, through
/// `DistanceTable::get` (`table`) against a plain `u32` array of the same values (`slice`):
/// what the narrow, lazily grown storage costs a hot reader per lookup.
#[divan::bench(args = ["table", "slice"])]
fn table_reads_256(b: divan::Bencher, how: &str) {
    let inst = random_256_20_n1000();
    let grid = inst.grid();
    let t = DistanceTable::new(grid, inst.agents()[0].goal);
    let plain: Vec<u32> = (0..grid.len() as u32)
        .map(|c| t.get(marrt::Cell(c)))
        .collect();
    let mut rng = rng_for(2, &[]);
    let free = grid.free_cells();
    let cells: Vec<_> = (0..1 << 16)
        .map(|_| free[below(&mut rng, free.len() as u64) as usize])
        .collect();
    b.bench(|| match how {
        "table" => cells.iter().map(|&c| u64::from(t.get(c))).sum::<u64>(),
        _ => cells
            .iter()
            .map(|&c| u64::from(plain[c.index()]))
            .sum::<u64>(),
    });
}
