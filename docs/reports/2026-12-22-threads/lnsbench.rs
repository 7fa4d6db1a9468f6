//! LNS alone from a cached warm start (LaCAM's first plan, or lacam-retime's above 0.75,
//! cached in /tmp/lt/): `lnsbench MAP SCEN AGENTS SEP THREADS TIME_S MAXIT [seed=S] [K=V..]`
//! (MAXIT 0: no cap; the cap counts LNS iterations and SIPP expansions per thread). Prints the
//! final cost, the lower bound, wall and process CPU seconds of the LNS phase and the `lns_*`
//! stats. Build: copy to examples/ and `cargo build --release --example lnsbench`.
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

use marrt::solver::SubRun;
use marrt::{Cell, Plan, Problem, Settings, solve_by_name};

fn cpu() -> f64 {
    // SAFETY: getrusage writes into the zeroed struct it is given and reads nothing else.
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut u) };
    u.ru_utime.tv_sec as f64 + u.ru_utime.tv_usec as f64 * 1e-6
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let (map, scen) = (&a[1], &a[2]);
    let agents: usize = a[3].parse().unwrap();
    let sep: f64 = a[4].parse().unwrap();
    let threads: usize = a[5].parse().unwrap();
    let secs: f64 = a[6].parse().unwrap();
    let maxit: u64 = a[7].parse().unwrap();
    let inst = marrt::load_scenario(map.as_ref(), scen.as_ref(), agents, sep).unwrap();
    let problem = Problem::new(inst);
    let stem = std::path::Path::new(scen).file_stem().unwrap().to_string_lossy().to_string();
    let cache = format!("/tmp/lt/warm-{stem}-{agents}-{sep}.json");
    let paths: Vec<Vec<u32>> = match std::fs::read_to_string(&cache) {
        Ok(t) => serde_json::from_str(&t).unwrap(),
        Err(_) => {
            let mut s = Settings { time_limit: Duration::from_secs(120), threads: 1, ..Settings::default() };
            s.params.insert("anytime".into(), "false".into());
            let r = solve_by_name(&problem, if sep > 0.75 { "lacam-retime" } else { "lacam" }, &s).unwrap();
            let p: Vec<Vec<u32>> = r.paths.unwrap().iter().map(|p| p.iter().map(|c| problem.grid().cell_at(c[0], c[1]).unwrap().0).collect()).collect();
            std::fs::write(&cache, serde_json::to_string(&p).unwrap()).unwrap();
            p
        }
    };
    let plan = Plan { paths: paths.into_iter().map(|p| p.into_iter().map(Cell).collect()).collect() };
    let mut s = Settings {
        time_limit: Duration::from_secs_f64(secs),
        threads,
        max_iterations: (maxit > 0).then_some(maxit),
        ..Settings::default()
    };
    for kv in &a[8..] {
        let (k, v) = kv.split_once('=').unwrap();
        if k == "seed" {
            s.seed = v.parse().unwrap();
        } else {
            s.params.insert(k.into(), v.into());
        }
    }
    let lb = problem.lower_bound().unwrap();
    let (c0, t0) = (cpu(), Instant::now());
    let out = SubRun::outermost(&problem, s, Arc::new(AtomicBool::new(false)))
        .starting_from(plan)
        .solve(marrt::algorithms::find("lns").unwrap());
    let (wall, cpu_s) = (t0.elapsed().as_secs_f64(), cpu() - c0);
    let best = out.best.map(|p| p.objective(marrt::Objective::Cost, &problem.instance().goals())).unwrap();
    let keep: serde_json::Map<String, serde_json::Value> = out.stats.into_iter().filter(|(k, _)| k.starts_with("lns")).collect();
    println!("threads {threads} best {best} lb {lb} excess {} wall {wall:.2} cpu {cpu_s:.2} {}", best - lb, serde_json::Value::Object(keep));
}
