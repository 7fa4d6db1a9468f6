//! The ablation of MA-RRT*'s design choices, side by side on the same instances in one run.
//!
//! Each variant changes one choice of the default (or, for `preset=original`, all of them) and
//! runs on every instance right after the default, so machine noise hits all alike. Per
//! variant: instances solved within the limit, median first-solution time (runs stopped at
//! their first solution), mean suboptimality of the best plan against the proved optimum
//! (`auto` proves every instance of these sizes within a second), and iterations per second.
//!
//! ```text
//! cargo bench --bench rrt_ablation -- [ALGORITHM] [LIMIT_MS] [PER_CELL] [SIZES] [AGENTS]
//! cargo bench --bench rrt_ablation -- ismarrt 300 1 10,30 6,7,8,9,10
//! ```
//!
//! The second line is the ablation of `docs/reports/2026-12-16-marrt-ismarrt/` ("Ablation"):
//! the 10 crowded instances of sizes 10 and 30 with 6–10 agents, 300 ms each.

use std::time::Duration;

use marrt::generate::{SetSpec, paper_instance};
use marrt::{Problem, Settings, Status};

struct Variant {
    name: &'static str,
    params: &'static [(&'static str, &'static str)],
    restarts: usize,
    threads: usize,
}

const fn one(name: &'static str, params: &'static [(&'static str, &'static str)]) -> Variant {
    Variant {
        name,
        params,
        restarts: 1,
        threads: 1,
    }
}

const VARIANTS: &[Variant] = &[
    one("default", &[]),
    one("neighbours=knn", &[("neighbours", "knn")]),
    one("neighbours=radius", &[("neighbours", "radius")]),
    one("informed=false", &[("informed", "false")]),
    one("goal_rewire=true", &[("goal_rewire", "true")]),
    one("goal_connect=false", &[("goal_connect", "false")]),
    one("goal_connect=true", &[("goal_connect", "true")]),
    one("steer_wait=never", &[("steer_wait", "never")]),
    one("steer_wait=goal", &[("steer_wait", "goal")]),
    one("steer_wait=always", &[("steer_wait", "always")]),
    one("shortcut=false", &[("shortcut", "false")]),
    one("max_steps=10", &[("max_steps", "10")]),
    one("max_steps=1000", &[("max_steps", "1000")]),
    one("heuristic=manhattan", &[("heuristic", "manhattan")]),
    one("index=hash", &[("index", "hash")]),
    one("preset=original", &[("preset", "original")]),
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
        ["ismarrt", "10", "1", "10", "4"]
            .iter()
            .map(|s| s.to_string())
            .collect()
    } else {
        raw.into_iter().filter(|a| !a.starts_with("--")).collect()
    };
    let list = |i: usize, default: &str| -> Vec<usize> {
        args.get(i)
            .map_or(default, String::as_str)
            .split(',')
            .map(|s| s.parse().unwrap())
            .collect()
    };
    let algorithm = args.first().map_or("ismarrt", String::as_str);
    let limit = Duration::from_millis(args.get(1).map_or(300, |s| s.parse().unwrap()));
    let per_cell: usize = args.get(2).map_or(2, |s| s.parse().unwrap());
    let sizes = list(3, "10,30");
    let agents = list(4, "6,7,8,9,10");
    let spec = SetSpec::paper(per_cell, 1);
    let mut problems = Vec::new();
    for &size in &sizes {
        for &k in &agents {
            for i in 0..per_cell {
                let inst = paper_instance(size as u32, k, i, &spec).unwrap();
                let problem = Problem::new(inst);
                let proof = Settings {
                    time_limit: Duration::from_secs(5),
                    ..Settings::default()
                };
                let r = marrt::solve_by_name(&problem, "auto", &proof).unwrap();
                let opt = r.cost.filter(|_| r.optimal);
                problems.push((problem, opt));
            }
        }
    }
    // [variant] -> (solved, first times, suboptimality, iterations/s)
    type Acc = (usize, Vec<f64>, Vec<f64>, Vec<f64>);
    let mut acc: Vec<Acc> = VARIANTS
        .iter()
        .map(|_| (0, Vec::new(), Vec::new(), Vec::new()))
        .collect();
    for (p, opt) in &problems {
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
                a.1.push(first.first_solution_ms.unwrap());
            }
            if let (Some(c), Some(o)) = (full.cost, opt) {
                a.0 += 1;
                a.2.push(c as f64 / (*o).max(1) as f64 - 1.0);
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
        "{algorithm}, {} instances (sizes {sizes:?}, agents {agents:?}), limit {} ms",
        problems.len(),
        limit.as_millis()
    );
    let base_first = median(&mut acc[0].1.clone());
    let base_it = mean(&acc[0].3);
    println!(
        "| variant | solved | median first ms | ratio | mean subopt. | iter/s | ratio |\n|---|---:|---:|---:|---:|---:|---:|"
    );
    for (v, a) in VARIANTS.iter().zip(acc.iter_mut()) {
        let f = median(&mut a.1);
        let i = mean(&a.3);
        println!(
            "| `{}` | {}/{} | {:.3} | {:.2} | {:.2} % | {:.0} | {:.2} |",
            v.name,
            a.0,
            problems.len(),
            f,
            f / base_first,
            100.0 * mean(&a.2),
            i,
            i / base_it
        );
    }
}
