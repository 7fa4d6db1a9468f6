//! How far past its time limit each solver returns: the overshoot of every registered solver
//! over the paper's instance set and the Moving AI maps.
//!
//! `cargo bench --bench deadline -- [--limit-ms 200] [--per-cell 1] [--agents 10,20]
//! [--solvers a,b]` solves
//! each instance with each solver, one at a time on one thread, and prints per solver the
//! number of runs that used their whole limit and the overshoot (wall time of `solve` minus
//! the limit) of those: median, p99 and max. Runs that ended early (a proof, an infeasible
//! answer) are not counted. With `--test` (as `cargo bench -- --test` passes) it runs a
//! smoke version: two instances (the smallest and the last Moving AI one), 10 ms.

use std::path::Path;
use std::time::{Duration, Instant};

use marrt::engine::Source;
use marrt::generate::SetSpec;
use marrt::{Problem, Settings, algorithms::REGISTRY, load_scenario, solve};

struct Options {
    limit: Duration,
    per_cell: usize,
    agents: Vec<usize>,
    solvers: Option<Vec<String>>,
    smoke: bool,
}

fn options() -> Options {
    let args: Vec<String> = std::env::args().collect();
    let value = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1))
            .cloned()
    };
    let smoke = args.iter().any(|a| a == "--test");
    Options {
        limit: Duration::from_millis(
            value("--limit-ms").map_or(if smoke { 10 } else { 200 }, |v| v.parse().unwrap()),
        ),
        per_cell: value("--per-cell").map_or(1, |v| v.parse().unwrap()),
        agents: value("--agents").map_or(vec![10, 20], |v| {
            v.split(',').map(|k| k.parse().unwrap()).collect()
        }),
        solvers: value("--solvers").map(|v| v.split(',').map(str::to_owned).collect()),
        smoke,
    }
}

/// The paper's set (sizes 10–90, 1–10 agents) and each Moving AI map with `agents` agents
/// of its first scenario, separation 0.8.
fn problems(o: &Options) -> Vec<Problem> {
    let mut out: Vec<Problem> = Source::generated_set(SetSpec::paper(o.per_cell, 1))
        .iter()
        .map(|s| Problem::clone(&s.problem().expect("a generated instance")))
        .collect();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/movingai");
    let mut maps: Vec<_> = std::fs::read_dir(&root)
        .expect("data/movingai")
        .map(|e| e.unwrap().path())
        .collect();
    maps.sort();
    for dir in maps {
        let name = dir.file_name().unwrap().to_string_lossy().into_owned();
        let map = dir.join(format!("{name}.map"));
        let scen = dir.join(format!("{name}-even-1.scen"));
        for &k in &o.agents {
            if let Ok(inst) = load_scenario(&map, &scen, k, 0.8) {
                out.push(Problem::new(inst));
            }
        }
    }
    if o.smoke {
        // The smallest and the most crowded: one ends early, one runs to its limit.
        let last = out.pop().expect("instances");
        out.truncate(1);
        out.push(last);
    }
    out
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

fn main() {
    let o = options();
    let problems = problems(&o);
    println!(
        "deadline overshoot: {} instances, limit {} ms, one solve at a time on one thread",
        problems.len(),
        o.limit.as_millis()
    );
    println!(
        "{:<10} {:>6} {:>10} {:>10} {:>10}  worst instance",
        "solver", "runs", "median ms", "p99 ms", "max ms"
    );
    let settings = Settings {
        time_limit: o.limit,
        threads: 1,
        ..Settings::default()
    };
    let mut worst_overall = 0.0f64;
    let chosen = |name: &str| {
        o.solvers
            .as_ref()
            .is_none_or(|s| s.iter().any(|x| x == name))
    };
    for solver in REGISTRY.iter().filter(|s| chosen(s.name())) {
        let mut overs: Vec<(f64, String)> = Vec::new();
        for p in &problems {
            let t = Instant::now();
            let r = solve(p, *solver, &settings);
            let wall = t.elapsed();
            // A run that ended before its limit was not stopped by it.
            if wall >= o.limit {
                overs.push(((wall - o.limit).as_secs_f64() * 1e3, r.name.clone()));
            }
        }
        overs.sort_by(|a, b| a.0.total_cmp(&b.0));
        let ms: Vec<f64> = overs.iter().map(|x| x.0).collect();
        if ms.is_empty() {
            println!(
                "{:<10} {:>6} {:>10} {:>10} {:>10}",
                solver.name(),
                0,
                "-",
                "-",
                "-"
            );
            continue;
        }
        worst_overall = worst_overall.max(ms[ms.len() - 1]);
        println!(
            "{:<10} {:>6} {:>10.2} {:>10.2} {:>10.2}  {}",
            solver.name(),
            ms.len(),
            quantile(&ms, 0.5),
            quantile(&ms, 0.99),
            ms[ms.len() - 1],
            overs[overs.len() - 1].1
        );
    }
    println!("largest overshoot of any solver: {worst_overall:.2} ms (target: at most 20 ms)");
}
