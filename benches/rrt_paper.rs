//! Success rate and first-solution times of `marrt` / `ismarrt` on the paper's instance set.
//!
//! The paper's success measure is "first solution within the limit", so each
//! instance is run with `stop_at_first=true` until its first solution or the limit, through
//! `marrt::solve` (which validates the plan). One instance at a time, one thread each.
//!
//! ```text
//! cargo bench --bench rrt_paper -- ismarrt 5000 [per_cell] [size,size..] [k=v ...]
//! ```

use std::time::{Duration, Instant};

use marrt::generate::SetSpec;
use marrt::{Problem, Settings, Solver, Status};

fn main() {
    // `cargo bench` passes `--bench`; `cargo bench -- --test` (CI's smoke run) adds `--test`,
    // which runs a tiny version so that the tool is checked without the full measurement.
    let raw: Vec<String> = std::env::args().skip(1).collect();
    let args: Vec<String> = if raw.iter().any(|a| a == "--test") {
        ["ismarrt", "20", "1", "10"]
            .iter()
            .map(|s| s.to_string())
            .collect()
    } else {
        raw.into_iter().filter(|a| !a.starts_with("--")).collect()
    };
    let algorithm = args.first().map_or("ismarrt", String::as_str).to_owned();
    let limit_ms: u64 = args.get(1).map_or(1000, |s| s.parse().unwrap());
    let per_cell: usize = args.get(2).map_or(4, |s| s.parse().unwrap());
    let mut spec = SetSpec::paper(per_cell, 1);
    if let Some(sizes) = args.get(3).filter(|s| *s != "all") {
        spec.sizes = sizes.split(',').map(|s| s.parse().unwrap()).collect();
    }
    let mut settings = Settings {
        time_limit: Duration::from_millis(limit_ms),
        ..Settings::default()
    };
    for kv in args.iter().skip(4) {
        let (k, v) = kv.split_once('=').expect("k=v");
        match k {
            "restarts" => settings.restarts = v.parse().unwrap(),
            "threads" => settings.threads = v.parse().unwrap(),
            _ => {
                settings.params.insert(k.into(), v.into());
            }
        }
    }
    let solver: &dyn Solver = marrt::algorithms::find(&algorithm).unwrap();
    let instances = spec.generate().unwrap();
    let mut by_size: std::collections::BTreeMap<u32, Vec<Option<f64>>> = Default::default();
    let mut unsolved = Vec::new();
    let wall = Instant::now();
    settings
        .params
        .insert("stop_at_first".into(), "true".into());
    for inst in &instances {
        let problem = Problem::new(inst.clone());
        let r = marrt::solve(&problem, solver, &settings);
        assert!(r.error.is_none(), "{}: {:?}", inst.name(), r.error);
        let found = r.first_solution_ms.filter(|_| r.status == Status::Solved);
        if found.is_none() {
            unsolved.push(inst.name().to_owned());
        }
        by_size.entry(inst.grid().width()).or_default().push(found);
    }
    let mut total = 0;
    let mut solved = 0;
    for (size, v) in &by_size {
        let mut times: Vec<f64> = v.iter().flatten().copied().collect();
        times.sort_by(f64::total_cmp);
        let med = times.get(times.len() / 2).copied().unwrap_or(f64::NAN);
        let p90 = times.get(times.len() * 9 / 10).copied().unwrap_or(f64::NAN);
        println!(
            "{size}x{size}: solved {}/{} median first {med:.3} ms p90 {p90:.3} ms max {:.3} ms",
            times.len(),
            v.len(),
            times.last().copied().unwrap_or(f64::NAN)
        );
        total += v.len();
        solved += times.len();
    }
    println!(
        "{algorithm} limit {limit_ms} ms: solved {solved}/{total} = {:.1} % (wall {:.1} s)",
        100.0 * solved as f64 / total as f64,
        wall.elapsed().as_secs_f64()
    );
    if !unsolved.is_empty() {
        println!("unsolved: {}", unsolved.join(" "));
    }
}
