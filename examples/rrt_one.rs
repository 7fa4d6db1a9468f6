//! Runs one paper instance and prints the result line (a debugging and profiling aid).
//!
//! ```text
//! cargo run --release --example rrt_one -- ALGORITHM SIZE AGENTS INDEX LIMIT_MS [ITERATIONS] [k=v ...]
//! ```

use std::time::Duration;

use marrt::generate::{SetSpec, paper_instance};
use marrt::{Problem, Settings};

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let num = |i: usize, d: u64| a.get(i).map_or(d, |s| s.parse().unwrap());
    let spec = SetSpec::paper(4, 1);
    let inst = paper_instance(
        num(1, 30) as u32,
        num(2, 5) as usize,
        num(3, 0) as usize,
        &spec,
    )
    .unwrap();
    let mut settings = Settings {
        time_limit: Duration::from_millis(num(4, 1000)),
        max_iterations: a.get(5).filter(|s| *s != "-").map(|s| s.parse().unwrap()),
        ..Settings::default()
    };
    for kv in a.iter().skip(6) {
        let (k, v) = kv.split_once('=').expect("k=v");
        match k {
            "restarts" => settings.restarts = v.parse().unwrap(),
            "threads" => settings.threads = v.parse().unwrap(),
            "seed" => settings.seed = v.parse().unwrap(),
            _ => {
                settings.params.insert(k.into(), v.into());
            }
        }
    }
    let problem = Problem::new(inst);
    let mut r = marrt::solve_by_name(&problem, &a[0], &settings).unwrap();
    r.paths = None;
    println!("{}", r.to_json_line());
}
