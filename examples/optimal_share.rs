//! The share of the paper's instance set each optimal baseline solves within a time limit.
//!
//! `cargo run --release --example optimal_share -- [LIMIT_MS] [PER_CELL] [SEED] [ALGOS]
//! [MAX_NODES]` (defaults: 1000 ms, 2 instances per cell = 100 instances, seed 1,
//! `ja,od,odid,oa`, the solvers' default node cap). Runs
//! one solve at a time, so the figures are single-threaded; prints one line per algorithm.

use std::time::Duration;

use marrt::generate::SetSpec;
use marrt::{Problem, Settings, Status, solve_by_name};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let limit_ms: u64 = args.first().map_or(1000, |a| a.parse().expect("LIMIT_MS"));
    let per_cell: usize = args.get(1).map_or(2, |a| a.parse().expect("PER_CELL"));
    let seed: u64 = args.get(2).map_or(1, |a| a.parse().expect("SEED"));
    let algos: Vec<String> = args
        .get(3)
        .map_or("ja,od,odid,oa", String::as_str)
        .split(',')
        .map(str::to_owned)
        .collect();
    let max_nodes: Option<u64> = args.get(4).map(|a| a.parse().expect("MAX_NODES"));
    let instances = SetSpec::paper(per_cell, seed)
        .generate()
        .expect("the paper set");
    let settings = Settings {
        time_limit: Duration::from_millis(limit_ms),
        max_nodes,
        ..Settings::default()
    };
    println!(
        "{} instances (paper set, {per_cell} per cell, seed {seed}), limit {limit_ms} ms",
        instances.len()
    );
    for algo in &algos {
        let (mut solved, mut optimal, mut first_ms) = (0, 0, Vec::new());
        let mut unsolved = Vec::new();
        let mut by_node_cap = 0;
        let mut worst_overshoot_ms: f64 = 0.0;
        let mut by_size = std::collections::BTreeMap::<u32, (usize, usize)>::new();
        for inst in &instances {
            let problem = Problem::new(inst.clone());
            let r = solve_by_name(&problem, algo, &settings).expect("a known algorithm");
            assert_ne!(
                r.status,
                Status::Error,
                "{algo} {}: {:?}",
                inst.name(),
                r.error
            );
            let e = by_size.entry(inst.grid().width()).or_default();
            e.1 += 1;
            if r.status == Status::Solved {
                solved += 1;
                e.0 += 1;
                optimal += r.optimal as usize;
                first_ms.push(r.first_solution_ms.unwrap_or(0.0));
            } else {
                unsolved.push(inst.name().to_owned());
            }
            worst_overshoot_ms = worst_overshoot_ms.max(r.time_ms - limit_ms as f64);
            by_node_cap +=
                (r.stats.get("stopped_by").and_then(|v| v.as_str()) == Some("max_nodes")) as usize;
        }
        first_ms.sort_by(f64::total_cmp);
        let median = first_ms
            .get(first_ms.len() / 2)
            .copied()
            .unwrap_or(f64::NAN);
        let sizes: Vec<String> = by_size
            .iter()
            .map(|(s, (a, b))| format!("{s}:{a}/{b}"))
            .collect();
        println!(
            "{algo:>5}: solved {solved}/{} ({:.0} %), proved optimal {optimal}, median first solution {median:.2} ms, {by_node_cap} stopped by the node cap, worst overshoot {worst_overshoot_ms:.1} ms, by size {}",
            instances.len(),
            100.0 * solved as f64 / instances.len() as f64,
            sizes.join(" ")
        );
        if unsolved.len() <= 12 {
            println!("       unsolved: {}", unsolved.join(" "));
        }
    }
}
