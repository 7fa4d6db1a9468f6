//! Figures for pp and auto (or any registered solvers) on the paper's instance set.
//!
//! The one idea: every algorithm solves the same generated instances with the same settings,
//! and each is summarised by the numbers the report quotes — share solved, share proved
//! optimal, mean suboptimality of the first and the best plan against the lower bound and
//! against the proved optima (an optimum proved by any algorithm of the run), and the median
//! time to the first solution.
//!
//! ```text
//! cargo run --release --example portfolio_report -- \
//!     --per-cell 4 --seed 1 --time-ms 1000 --algorithms pp,auto --jobs 1 --threads 1
//! ```
//!
//! `--jobs` instances are solved at once (each by one algorithm at a time); `--threads` is
//! each solve's `Settings::threads` (auto's members). `--out FILE` writes every result line.

use std::collections::BTreeMap;
use std::io::Write;
use std::time::Duration;

use marrt::generate::SetSpec;
use marrt::{Problem, Settings, SolveResult, Status, solve_by_name};
use rayon::prelude::*;

struct Args {
    per_cell: usize,
    seed: u64,
    time_ms: u64,
    algorithms: Vec<String>,
    jobs: usize,
    threads: usize,
    out: Option<String>,
}

fn parse() -> Args {
    let mut a = Args {
        per_cell: 4,
        seed: 1,
        time_ms: 1000,
        algorithms: vec!["pp".into(), "auto".into()],
        jobs: 1,
        threads: 1,
        out: None,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || it.next().unwrap_or_else(|| panic!("{flag} needs a value"));
        match flag.as_str() {
            "--per-cell" => a.per_cell = value().parse().expect("--per-cell N"),
            "--seed" => a.seed = value().parse().expect("--seed N"),
            "--time-ms" => a.time_ms = value().parse().expect("--time-ms N"),
            "--algorithms" => a.algorithms = value().split(',').map(str::to_owned).collect(),
            "--jobs" => a.jobs = value().parse().expect("--jobs N"),
            "--threads" => a.threads = value().parse().expect("--threads N"),
            "--out" => a.out = Some(value()),
            other => panic!("unknown flag {other}"),
        }
    }
    a
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    Some(v[v.len() / 2])
}

fn mean(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

fn pct(cost: u64, reference: u64) -> f64 {
    (cost as f64 / reference as f64 - 1.0) * 100.0
}

fn show(x: Option<f64>, unit: &str) -> String {
    x.map_or("—".into(), |x| format!("{x:.3}{unit}"))
}

fn main() {
    let args = parse();
    let instances = SetSpec::paper(args.per_cell, args.seed)
        .generate()
        .expect("the paper's set generates");
    let problems: Vec<Problem> = instances.into_iter().map(Problem::new).collect();
    let settings = Settings {
        time_limit: Duration::from_millis(args.time_ms),
        seed: args.seed,
        threads: args.threads,
        ..Settings::default()
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs)
        .build()
        .expect("a thread pool");
    // results[a][k]: algorithm a on instance k.
    let results: Vec<Vec<SolveResult>> = args
        .algorithms
        .iter()
        .map(|alg| {
            pool.install(|| {
                problems
                    .par_iter()
                    .map(|p| solve_by_name(p, alg, &settings).expect("a registered algorithm"))
                    .collect()
            })
        })
        .collect();
    if let Some(path) = &args.out {
        let mut f = std::io::BufWriter::new(std::fs::File::create(path).expect("--out file"));
        for r in results.iter().flatten() {
            writeln!(f, "{}", r.to_json_line()).expect("write");
        }
    }
    // The proved optimum of each instance, by any algorithm of the run.
    let optimum: Vec<Option<u64>> = (0..problems.len())
        .map(|k| {
            results
                .iter()
                .find(|rs| rs[k].optimal)
                .and_then(|rs| rs[k].cost)
        })
        .collect();
    let feasible = problems
        .iter()
        .filter(|p| p.lower_bound().is_some())
        .count();
    let proved = optimum.iter().filter(|o| o.is_some()).count();
    println!(
        "paper set per-cell {} seed {}: {} instances, {} feasible by BFS, {} with a proved \
         optimum; limit {} ms, jobs {}, threads {}",
        args.per_cell,
        args.seed,
        problems.len(),
        feasible,
        proved,
        args.time_ms,
        args.jobs,
        args.threads
    );
    println!(
        "| algorithm | solved | proved optimal | first vs LB | best vs LB | first vs opt | best vs \
         opt | median first ms | max first ms |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for (alg, rs) in args.algorithms.iter().zip(&results) {
        let solved: Vec<(usize, &SolveResult)> = rs
            .iter()
            .enumerate()
            .filter(|(_, r)| r.status == Status::Solved)
            .collect();
        let errors = rs.iter().filter(|r| r.status == Status::Error).count();
        let lb = |r: &SolveResult| r.lower_bound.filter(|&l| l > 0);
        let first_lb: Vec<f64> = solved
            .iter()
            .filter_map(|(_, r)| Some(pct(r.first_cost?, lb(r)?)))
            .collect();
        let best_lb: Vec<f64> = solved
            .iter()
            .filter_map(|(_, r)| Some(pct(r.cost?, lb(r)?)))
            .collect();
        let first_opt: Vec<f64> = solved
            .iter()
            .filter_map(|(k, r)| Some(pct(r.first_cost?, optimum[*k].filter(|&o| o > 0)?)))
            .collect();
        let best_opt: Vec<f64> = solved
            .iter()
            .filter_map(|(k, r)| Some(pct(r.cost?, optimum[*k].filter(|&o| o > 0)?)))
            .collect();
        let firsts: Vec<f64> = solved
            .iter()
            .filter_map(|(_, r)| r.first_solution_ms)
            .collect();
        let max_first = firsts
            .iter()
            .copied()
            .fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.max(x))));
        println!(
            "| {alg} | {}/{} ({:.1} %) | {} | {} | {} | {} | {} | {} | {} |",
            solved.len(),
            feasible,
            100.0 * solved.len() as f64 / feasible.max(1) as f64,
            rs.iter().filter(|r| r.optimal).count(),
            show(mean(&first_lb), " %"),
            show(mean(&best_lb), " %"),
            show(mean(&first_opt), " %"),
            show(mean(&best_opt), " %"),
            show(median(firsts.clone()), ""),
            show(max_first, ""),
        );
        if errors > 0 {
            println!("  {alg}: {errors} errors");
        }
        let mut by_member: BTreeMap<String, usize> = BTreeMap::new();
        for (_, r) in &solved {
            if let Some(m) = r.stats.get("best_by").and_then(|v| v.as_str()) {
                *by_member.entry(m.to_owned()).or_default() += 1;
            }
            if let Some(m) = r.stats.get("proved_by").and_then(|v| v.as_str()) {
                *by_member.entry(format!("proved by {m}")).or_default() += 1;
            }
        }
        if !by_member.is_empty() {
            println!("  {alg}: {by_member:?}");
        }
    }
}
