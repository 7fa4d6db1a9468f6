//! Hand-run measurements of CBS (ignored by `cargo test`): the paper set and Moving AI maps.
//!
//! ```text
//! cargo test --release --test cbs_measure -- --ignored --nocapture paper
//! CBS_LIMIT_MS=1000 CBS_PARAMS=bypass=false cargo test --release --test cbs_measure -- --ignored --nocapture movingai
//! ```
//! `CBS_LIMIT_MS` sets the time limit per instance (paper: 5000, Moving AI: 1000),
//! `CBS_PARAMS` a comma-separated list of `name=value` solver parameters, `CBS_PER_CELL` the
//! paper set's instances per cell (4), `CBS_MAPS` the Moving AI maps and `CBS_KMAX` the
//! largest number of agents tried on each (the sweep over k also stops at the first failure).

use std::path::Path;
use std::time::Duration;

use marrt::generate::SetSpec;
use marrt::{Objective, Problem, Settings, Status, solve_by_name};

fn settings(objective: Objective, default_ms: u64) -> Settings {
    let ms = std::env::var("CBS_LIMIT_MS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default_ms);
    let mut s = Settings {
        time_limit: Duration::from_millis(ms),
        objective,
        ..Settings::default()
    };
    if let Ok(p) = std::env::var("CBS_PARAMS") {
        for kv in p.split(',').filter(|kv| !kv.is_empty()) {
            let (k, v) = kv.split_once('=').expect("CBS_PARAMS: name=value,...");
            s.params.insert(k.into(), v.into());
        }
    }
    s
}

#[test]
#[ignore]
fn paper() {
    let per_cell = std::env::var("CBS_PER_CELL")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(4);
    let set = SetSpec::paper(per_cell, 1).generate().unwrap();
    let s = settings(Objective::Cost, 5_000);
    let (mut optimal, mut solved, mut total_ms) = (0, 0, 0.0);
    let mut by_agents = [0usize; 11];
    let mut times = Vec::new();
    for inst in &set {
        let r = solve_by_name(&Problem::new(inst.clone()), "cbs", &s).unwrap();
        assert_ne!(r.status, Status::Error, "{:?}", r.error);
        solved += usize::from(r.status == Status::Solved);
        if r.optimal {
            optimal += 1;
            by_agents[inst.num_agents()] += 1;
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
        "paper per_cell={per_cell} limit={:?} params={:?}: {optimal}/{} proved optimal, {solved} solved, \
         total {:.1} s; median time of the proved {:.2} ms; proved by agents 1..10: {:?}",
        s.time_limit,
        s.params,
        set.len(),
        total_ms / 1e3,
        times.get(times.len() / 2).copied().unwrap_or(f64::NAN),
        &by_agents[1..]
    );
}

#[test]
#[ignore]
fn movingai() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/movingai");
    let s = settings(Objective::Soc, 1_000);
    let maps = std::env::var("CBS_MAPS").unwrap_or_else(|_| {
        "random-32-32-10,room-32-32-4,warehouse-10-20-10-2-1,random-32-32-20".into()
    });
    for map in maps.split(',') {
        let scen = dir.join(map).join(format!("{map}-even-1.scen"));
        let map_path = dir.join(map).join(format!("{map}.map"));
        let kmax: usize = std::env::var("CBS_KMAX")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(usize::MAX);
        let (mut best, mut total_ms, mut nodes) = (0, 0.0, 0u64);
        let mut line = Vec::new();
        for k in 1..=kmax {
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
