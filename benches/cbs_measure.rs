//! CBS measured on whole instance sets: how many of the paper's instances it proves optimal,
//! and the largest number of agents of each Moving AI map it solves optimally.
//!
//! ```text
//! cargo bench --bench cbs_measure -- paper [--per-cell 4] [--limit-ms 5000] [--params bypass=false]
//! cargo bench --bench cbs_measure -- movingai [--maps random-32-32-10,room-32-32-4] [--kmax 40] [--limit-ms 1000]
//! ```
//! Without `paper` or `movingai` it runs both. `--params` is a comma-separated list of
//! `name=value` solver parameters. The Moving AI sweep over k stops at the first instance not
//! proved optimal. With `--test` (as `cargo bench -- --test` passes) it runs a smoke version:
//! the paper's 10 × 10 grids with 1 and 2 agents and k up to 3 on one map, 100 ms each.

use std::path::Path;
use std::time::Duration;

use marrt::generate::SetSpec;
use marrt::{Objective, Problem, Settings, Status, solve_by_name};

struct Options {
    which: Option<String>,
    limit_ms: Option<u64>,
    params: Vec<(String, String)>,
    per_cell: usize,
    maps: Vec<String>,
    kmax: usize,
    smoke: bool,
}

fn options() -> Options {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let value = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1))
            .cloned()
    };
    let smoke = args.iter().any(|a| a == "--test");
    let maps = value("--maps").unwrap_or_else(|| {
        if smoke {
            "random-32-32-10".into()
        } else {
            "random-32-32-10,room-32-32-4,warehouse-10-20-10-2-1,random-32-32-20".into()
        }
    });
    let params = value("--params")
        .unwrap_or_default()
        .split(',')
        .filter(|kv| !kv.is_empty())
        .map(|kv| {
            let (k, v) = kv.split_once('=').expect("--params: name=value,...");
            (k.to_owned(), v.to_owned())
        })
        .collect();
    Options {
        which: args
            .iter()
            .find(|a| *a == "paper" || *a == "movingai")
            .cloned(),
        limit_ms: value("--limit-ms")
            .map(|v| v.parse().expect("--limit-ms: milliseconds"))
            .or(smoke.then_some(100)),
        params,
        per_cell: value("--per-cell").map_or(4, |v| v.parse().expect("--per-cell: a count")),
        maps: maps.split(',').map(str::to_owned).collect(),
        kmax: value("--kmax").map_or(if smoke { 3 } else { usize::MAX }, |v| {
            v.parse().expect("--kmax: a count")
        }),
        smoke,
    }
}

fn settings(o: &Options, objective: Objective, default_ms: u64) -> Settings {
    let mut s = Settings {
        time_limit: Duration::from_millis(o.limit_ms.unwrap_or(default_ms)),
        objective,
        ..Settings::default()
    };
    for (k, v) in &o.params {
        s.params.insert(k.clone(), v.clone());
    }
    s
}

fn paper(o: &Options) {
    let mut spec = SetSpec::paper(o.per_cell, 1);
    if o.smoke {
        spec = SetSpec::paper(1, 1);
        spec.sizes = vec![10];
        spec.agents = vec![1, 2];
    }
    let set = spec.generate().expect("the paper's set");
    let s = settings(o, Objective::Cost, 5_000);
    let (mut optimal, mut solved, mut total_ms) = (0, 0, 0.0);
    let mut by_agents = [0usize; 11];
    let mut times = Vec::new();
    for inst in &set {
        let r = solve_by_name(&Problem::new(inst.clone()), "cbs", &s).unwrap();
        assert_ne!(r.status, Status::Error, "{:?}", r.error);
        solved += usize::from(r.status == Status::Solved);
        if r.optimal {
            optimal += 1;
            by_agents[inst.num_agents().min(10)] += 1;
            times.push(r.time_ms);
        } else {
            println!(
                "    not proved: {} {:?} cost {:?} lower bound {:?} root cost {} CT nodes {}",
                inst.name(),
                r.status,
                r.cost,
                r.lower_bound,
                r.stats.get("root_cost").cloned().unwrap_or_default(),
                r.stats.get("ct_generated").cloned().unwrap_or_default()
            );
        }
        total_ms += r.time_ms;
    }
    times.sort_by(f64::total_cmp);
    println!(
        "paper per_cell={} limit={:?} params={:?}: {optimal}/{} proved optimal, {solved} solved, \
         total {:.1} s; median time of the proved {:.2} ms; proved by agents 1..10: {:?}",
        spec.per_cell,
        s.time_limit,
        s.params,
        set.len(),
        total_ms / 1e3,
        times.get(times.len() / 2).copied().unwrap_or(f64::NAN),
        &by_agents[1..]
    );
}

fn movingai(o: &Options) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/movingai");
    let s = settings(o, Objective::Soc, 1_000);
    for map in &o.maps {
        let scen = dir.join(map).join(format!("{map}-even-1.scen"));
        let map_path = dir.join(map).join(format!("{map}.map"));
        let (mut best, mut total_ms, mut nodes) = (0, 0.0, 0u64);
        let mut line = Vec::new();
        for k in 1..=o.kmax {
            let Ok(inst) = marrt::load_scenario(&map_path, &scen, k, 0.5) else {
                break;
            };
            let r = solve_by_name(&Problem::new(inst), "cbs", &s).unwrap();
            assert_ne!(r.status, Status::Error, "{:?}", r.error);
            if !r.optimal {
                line.push(format!("k={k}: not proved ({:?})", r.status));
                break;
            }
            best = k;
            total_ms += r.time_ms;
            nodes += r.stats["ct_generated"].as_u64().unwrap();
            line.push(format!(
                "k={k}: soc {} in {:.1} ms, {} CT nodes",
                r.soc.unwrap(),
                r.time_ms,
                r.stats["ct_generated"]
            ));
        }
        println!(
            "{map} even-1 sep 0.5 soc limit {:?} params {:?}: largest k solved optimally = {best} \
             (k = 1..{best}: {total_ms:.1} ms, {nodes} CT nodes in all)",
            s.time_limit, s.params
        );
        for l in line.iter().rev().take(4).rev() {
            println!("    {l}");
        }
    }
}

fn main() {
    let o = options();
    if o.which.as_deref() != Some("movingai") {
        paper(&o);
    }
    if o.which.as_deref() != Some("paper") {
        movingai(&o);
    }
}
