//! Benchmarks of CBS: a crowded Moving AI instance (separation 0.5, soc), a paper instance
//! (separation 0.8, cost), and the low level alone.
//!
//! Run: `cargo bench --bench cbs`. CI runs every benchmark once with `cargo bench -- --test`.

use std::path::Path;
use std::time::Duration;

use marrt::generate::SetSpec;
use marrt::{Objective, Problem, Settings, Status, solve_by_name};

fn main() {
    divan::main();
}

fn movingai(map: &str, k: usize) -> Problem {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data/movingai")
        .join(map);
    let inst = marrt::load_scenario(
        &dir.join(format!("{map}.map")),
        &dir.join(format!("{map}-even-1.scen")),
        k,
        0.5,
    )
    .unwrap();
    Problem::new(inst)
}

fn settings(objective: Objective, params: &[(&str, &str)]) -> Settings {
    let mut s = Settings {
        time_limit: Duration::from_secs(10),
        objective,
        ..Settings::default()
    };
    for (k, v) in params {
        s.params.insert((*k).into(), (*v).into());
    }
    s
}

fn solve(p: &Problem, s: &Settings) {
    let r = solve_by_name(p, "cbs", s).unwrap();
    assert!(r.status == Status::Solved && r.optimal, "{:?}", r.status);
}

/// 30 agents on random-32-32-10 (the target size), each switch off in turn.
#[divan::bench(args = ["all", "prioritize=false", "bypass=false", "heuristic=none", "cat=false"])]
fn random_32_32_10_k30(b: divan::Bencher, variant: &str) {
    let p = movingai("random-32-32-10", 30);
    let params: Vec<(&str, &str)> = variant.split_once('=').into_iter().collect();
    let s = settings(Objective::Soc, &params);
    b.bench(|| solve(&p, &s));
}

/// The published random-32-32-20 even-1 k=5 instance (optimal soc 102).
#[divan::bench]
fn random_32_32_20_k5(b: divan::Bencher) {
    let p = movingai("random-32-32-20", 5);
    let s = settings(Objective::Soc, &[]);
    b.bench(|| solve(&p, &s));
}

/// A 30×30 paper instance with 10 agents at separation 0.8, paper cost.
#[divan::bench]
fn paper_30x30_n10(b: divan::Bencher) {
    let spec = SetSpec {
        sizes: vec![30],
        agents: vec![10],
        ..SetSpec::paper(1, 1)
    };
    let p = Problem::new(spec.generate().unwrap().remove(0));
    let s = settings(Objective::Cost, &[]);
    b.bench(|| solve(&p, &s));
}
