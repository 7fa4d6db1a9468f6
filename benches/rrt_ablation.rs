//! The ablation of MA-RRT*'s design choices, as ratios to the default, in one run.
//!
//! The one idea: each variant changes one choice (true distance → Manhattan steering,
//! k-nearest → radius near set, linear scan → spatial hash, 1 → 2 threads for 2 restarts)
//! and runs on the same instances interleaved with the default, so machine noise hits all
//! alike. Per variant: success and median first-solution time (runs stopped at the first
//! solution), then mean cost / lower bound and iterations per second in full runs.
//!
//! ```text
//! cargo bench --bench rrt_ablation -- [ALGORITHM] [LIMIT_MS] [PER_CELL]
//! ```

use std::time::Duration;

use marrt::generate::{SetSpec, paper_instance};
use marrt::{Problem, Settings, Status};

struct Variant {
    name: &'static str,
    params: &'static [(&'static str, &'static str)],
    restarts: usize,
    threads: usize,
}

const VARIANTS: &[Variant] = &[
    Variant {
        name: "default",
        params: &[],
        restarts: 1,
        threads: 1,
    },
    Variant {
        name: "heuristic=manhattan",
        params: &[("heuristic", "manhattan")],
        restarts: 1,
        threads: 1,
    },
    Variant {
        name: "neighbours=radius",
        params: &[("neighbours", "radius")],
        restarts: 1,
        threads: 1,
    },
    Variant {
        name: "index=hash",
        params: &[("index", "hash")],
        restarts: 1,
        threads: 1,
    },
    Variant {
        name: "restarts=2 threads=1",
        params: &[],
        restarts: 2,
        threads: 1,
    },
    Variant {
        name: "restarts=2 threads=2",
        params: &[],
        restarts: 2,
        threads: 2,
    },
];

fn main() {
    // `cargo bench` passes `--bench`; `cargo bench -- --test` (CI's smoke run) adds `--test`,
    // which runs a tiny version so that the tool is checked without the full measurement.
    let raw: Vec<String> = std::env::args().skip(1).collect();
    let args: Vec<String> = if raw.iter().any(|a| a == "--test") {
        ["ismarrt", "20", "1"]
            .iter()
            .map(|s| s.to_string())
            .collect()
    } else {
        raw.into_iter().filter(|a| !a.starts_with("--")).collect()
    };
    let algorithm = args.first().map_or("ismarrt", String::as_str);
    let limit = Duration::from_millis(args.get(1).map_or(300, |s| s.parse().unwrap()));
    let per_cell: usize = args.get(2).map_or(2, |s| s.parse().unwrap());
    let spec = SetSpec::paper(per_cell, 1);
    let mut problems = Vec::new();
    for size in [30, 50, 90] {
        for agents in [6, 8, 10] {
            for i in 0..per_cell {
                problems.push(Problem::new(
                    paper_instance(size, agents, i, &spec).unwrap(),
                ));
            }
        }
    }
    // [variant] -> (solved, first times, cost ratios, iterations/s)
    type Acc = (usize, Vec<f64>, Vec<f64>, Vec<f64>);
    let mut acc: Vec<Acc> = VARIANTS
        .iter()
        .map(|_| (0, Vec::new(), Vec::new(), Vec::new()))
        .collect();
    for p in &problems {
        for (v, a) in VARIANTS.iter().zip(acc.iter_mut()) {
            let mut s = Settings {
                time_limit: limit,
                restarts: v.restarts,
                threads: v.threads,
                ..Settings::default()
            };
            for (k, val) in v.params {
                s.params.insert((*k).into(), (*val).into());
            }
            let full = marrt::solve_by_name(p, algorithm, &s).unwrap();
            assert!(full.error.is_none(), "{:?}", full.error);
            s.params.insert("stop_at_first".into(), "true".into());
            let first = marrt::solve_by_name(p, algorithm, &s).unwrap();
            if first.status == Status::Solved {
                a.0 += 1;
                a.1.push(first.first_solution_ms.unwrap());
            }
            if let (Some(c), Some(lb)) = (full.cost, full.lower_bound) {
                a.2.push(c as f64 / lb.max(1) as f64);
            }
            let it = full.stats["iterations"].as_u64().unwrap() as f64;
            a.3.push(it / (full.time_ms / 1e3));
        }
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
    };
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    println!(
        "{algorithm}, {} instances (30/50/90, 6/8/10 agents), limit {} ms",
        problems.len(),
        limit.as_millis()
    );
    let base_first = median(&mut acc[0].1.clone());
    let base_it = mean(&acc[0].3);
    let base_cost = mean(&acc[0].2);
    println!(
        "{:<22} {:>7} {:>12} {:>8} {:>10} {:>8} {:>10} {:>8}",
        "variant", "solved", "first ms", "ratio", "cost/lb", "ratio", "iter/s", "ratio"
    );
    for (v, a) in VARIANTS.iter().zip(acc.iter_mut()) {
        let f = median(&mut a.1);
        let c = mean(&a.2);
        let i = mean(&a.3);
        println!(
            "{:<22} {:>7} {:>12.3} {:>8.2} {:>10.4} {:>8.3} {:>10.0} {:>8.2}",
            v.name,
            format!("{}/{}", a.0, problems.len()),
            f,
            f / base_first,
            c,
            c / base_cost,
            i,
            i / base_it
        );
    }
}
