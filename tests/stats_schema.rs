//! The result line's `stats` against its schema (`src/solver/stats.rs`): every registered
//! solver, run on small instances under settings that reach its optional keys (caps, warm
//! starts, variants, infeasible and cut-short runs), writes only keys its stats structs
//! declare — the common ones, its `WRITERS` entry's, its parameters — and every struct its
//! entry lists writes some key, so the list is neither short nor stale.

mod common;

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;
use std::time::Duration;

use marrt::solver::stats::{COMMON, WRITERS, keys_for};
use marrt::{Grid, Instance, Problem, Settings, algorithms::REGISTRY, solve};

fn settings(ms: u64, params: &[(&str, &str)]) -> Settings {
    let mut s = Settings {
        time_limit: Duration::from_millis(ms),
        threads: 1,
        ..Settings::default()
    };
    for (k, v) in params {
        s.params.insert((*k).into(), (*v).into());
    }
    s
}

/// The problems: small random ones at both separations, a corridor swap, and one whose
/// second agent cannot reach its goal.
fn problems() -> Vec<Problem> {
    let mut out: Vec<Problem> = common::small_instances(4, 7)
        .into_iter()
        .map(Problem::new)
        .collect();
    out.push(Problem::new(common::random_instance(
        3, 12, 12, 6, 0.1, 0.8,
    )));
    let corridor = Arc::new(Grid::new(3, 2, |x, y| y == 0 || x == 1));
    out.push(Problem::new(
        Instance::from_coords("swap", corridor, &[([0, 0], [2, 0]), ([2, 0], [0, 0])], 0.8)
            .unwrap(),
    ));
    let walled = Arc::new(Grid::new(3, 2, |x, _| x != 1));
    out.push(Problem::new(
        Instance::from_coords("walled", walled, &[([0, 0], [0, 1]), ([2, 0], [0, 0])], 0.5)
            .unwrap(),
    ));
    out
}

/// Settings per solver beyond the plain ones, each reaching some optional key.
fn variants(name: &str) -> Vec<Settings> {
    let mut v = vec![settings(200, &[]), settings(1, &[])];
    let mut capped = settings(2_000, &[]);
    capped.max_iterations = Some(500);
    v.push(capped);
    let mut tiny = settings(2_000, &[]);
    tiny.max_nodes = Some(3);
    v.push(tiny);
    let extra: &[&[(&str, &str)]] = match name {
        "marrt" | "ismarrt" => &[
            &[("warm_start", "pp"), ("shortcut", "true")],
            &[("neighbours", "knn"), ("stop_at_first", "true")],
        ],
        "lacam" | "lacam-retime" => &[&[("memory_mb", "0")], &[("guide", "false")]],
        "lns" => &[&[("warm_start", "pp")], &[("warm_start", "lacam")]],
        "auto" => &[&[("members", "pp,cbs,lns")], &[("members", "ja")]],
        _ => &[],
    };
    for params in extra {
        v.push(settings(300, params));
    }
    if name == "auto" {
        // Sliced turns, first plans and proofs.
        let mut sliced = settings(300, &[("slice_ms", "5")]);
        sliced.threads = 1;
        v.push(sliced);
        v.push(Settings {
            threads: 3,
            ..settings(300, &[])
        });
    }
    v
}

#[test]
fn every_solver_writes_only_the_stats_its_structs_declare() {
    let problems = problems();
    let common: BTreeSet<&str> = COMMON.iter().flat_map(|t| t.keys()).collect();
    for solver in REGISTRY {
        let name = solver.name();
        let documented: BTreeSet<&str> = keys_for(name)
            .unwrap_or_else(|| panic!("`{name}` has no WRITERS entry in src/solver/stats.rs"))
            .into_iter()
            .collect();
        let params: BTreeSet<&str> = solver.declaration().params.iter().map(|p| p.name).collect();
        let mut seen: BTreeMap<String, usize> = BTreeMap::new();
        for settings in variants(name) {
            if marrt::solver::check_settings(*solver, &settings).is_err() {
                continue;
            }
            for problem in &problems {
                let r = solve(problem, *solver, &settings);
                for key in r.stats.keys() {
                    assert!(
                        documented.contains(key.as_str()) || params.contains(key.as_str()),
                        "{name} wrote `{key}`, which no stats struct of its declares \
                         (src/solver/stats.rs); its line: {:?}",
                        r.stats
                    );
                    *seen.entry(key.clone()).or_default() += 1;
                }
            }
        }
        let (_, structs) = WRITERS.iter().find(|(n, _)| *n == name).unwrap();
        for t in *structs {
            assert!(
                t.keys()
                    .iter()
                    .any(|k| seen.contains_key(*k) && !common.contains(k)),
                "{name} lists {} but none of its keys appeared: {seen:?}",
                t.name
            );
        }
    }
}

#[test]
fn every_writers_entry_is_a_registered_solver() {
    for (name, _) in WRITERS {
        assert!(
            REGISTRY.iter().any(|s| s.name() == *name),
            "WRITERS names `{name}`, which is not registered"
        );
    }
}
