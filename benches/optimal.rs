//! JA, OD, ODID and OA on fixed Moving AI instances; throughput counted in expansions.
//!
//! `cargo bench --bench optimal` — each case reports its time per solve and, as items/s,
//! the A\* expansions per second of that solve (deterministic, counted once beforehand).

use std::path::Path;
use std::time::Duration;

use divan::Bencher;
use divan::counter::ItemsCount;
use marrt::{Problem, Settings, Status, load_scenario, solve_by_name};

fn main() {
    divan::main();
}

/// `map/scenario/agents/separation` cases from `data/movingai`.
const CASES: &[&str] = &[
    "random-32-32-20/random-1/3/0.8",
    "random-32-32-20/random-1/4/0.5",
    "room-32-32-4/even-1/6/0.8",
];

fn problem(case: &str) -> Problem {
    let parts: Vec<&str> = case.split('/').collect();
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data/movingai")
        .join(parts[0]);
    let map = dir.join(format!("{}.map", parts[0]));
    let scen = dir.join(format!("{}-{}.scen", parts[0], parts[1]));
    let inst = load_scenario(
        &map,
        &scen,
        parts[2].parse().unwrap(),
        parts[3].parse().unwrap(),
    )
    .expect("a bench instance");
    Problem::new(inst)
}

fn bench_solver(bencher: Bencher, algorithm: &str, case: &str) {
    let problem = problem(case);
    let settings = Settings {
        time_limit: Duration::from_secs(10),
        ..Settings::default()
    };
    let r = solve_by_name(&problem, algorithm, &settings).unwrap();
    assert_eq!(r.status, Status::Solved, "{algorithm} on {case}");
    assert!(r.optimal);
    let expansions = r.stats["expansions"].as_u64().unwrap();
    bencher
        .counter(ItemsCount::new(expansions))
        .bench(|| solve_by_name(&problem, algorithm, &settings).unwrap().cost);
}

#[divan::bench(args = CASES, sample_count = 10, sample_size = 1)]
fn ja(bencher: Bencher, case: &str) {
    bench_solver(bencher, "ja", case);
}

#[divan::bench(args = CASES, sample_count = 10, sample_size = 1)]
fn od(bencher: Bencher, case: &str) {
    bench_solver(bencher, "od", case);
}

#[divan::bench(args = CASES, sample_count = 10, sample_size = 1)]
fn odid(bencher: Bencher, case: &str) {
    bench_solver(bencher, "odid", case);
}

#[divan::bench(args = CASES, sample_count = 10, sample_size = 1)]
fn oa(bencher: Bencher, case: &str) {
    bench_solver(bencher, "oa", case);
}
