//! The `auto` portfolio: valid plans, never worse than pp alone, one thread and several,
//! members found by name and skipped when missing.

mod common;

use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::Duration;

use marrt::generate::SetSpec;
use marrt::{Grid, Instance, Problem, Settings, SolveResult, Status, solve_by_name};

fn settings(ms: u64, threads: usize) -> Settings {
    Settings {
        time_limit: Duration::from_millis(ms),
        threads,
        ..Settings::default()
    }
}

fn check_trace(r: &SolveResult) {
    assert!(r.trace.windows(2).all(|w| w[1].1 < w[0].1), "{:?}", r.trace);
    assert_eq!(r.trace.last().map(|t| t.1), r.cost);
    let by = r.stats["trace_by"].as_array().expect("trace_by");
    assert_eq!(by.len(), r.trace.len());
    let members = r.stats["members"].as_array().unwrap();
    assert!(
        by.iter().all(|m| members.contains(m)),
        "{by:?} not in {members:?}"
    );
    assert_eq!(r.stats.get("best_by"), by.last());
}

#[test]
fn never_worse_than_pp_alone_with_any_thread_count() {
    for inst in common::small_instances(24, 9) {
        let problem = Problem::new(inst.clone());
        for threads in [1, 2] {
            let s = settings(300, threads);
            let pp = solve_by_name(&problem, "pp", &s).unwrap();
            let auto = solve_by_name(&problem, "auto", &s).unwrap();
            assert_ne!(
                auto.status,
                Status::Error,
                "{}: {:?}",
                inst.name(),
                auto.error
            );
            if pp.status == Status::Solved {
                assert_eq!(auto.status, Status::Solved, "{}", inst.name());
                assert!(auto.cost <= pp.cost, "{} threads {threads}", inst.name());
            }
            if pp.status == Status::Infeasible {
                assert_eq!(auto.status, Status::Infeasible);
            }
            if auto.status == Status::Solved {
                check_trace(&auto);
                assert!(auto.cost >= auto.lower_bound);
                assert!(auto.time_ms < 400.0, "{}: {} ms", inst.name(), auto.time_ms);
            }
        }
    }
}

#[test]
fn paper_instances_get_pp_first_plan_at_once() {
    let set = SetSpec::paper(1, 5).generate().unwrap();
    let mut by: BTreeMap<String, usize> = BTreeMap::new();
    for inst in set
        .iter()
        .filter(|i| i.num_agents() >= 5 && i.grid().width() <= 50)
    {
        let problem = Problem::new(inst.clone());
        let s = settings(200, 1);
        let pp = solve_by_name(&problem, "pp", &s).unwrap();
        let auto = solve_by_name(&problem, "auto", &s).unwrap();
        assert_eq!(auto.status, Status::Solved, "{}", inst.name());
        check_trace(&auto);
        // The first point of the trace is pp's fixed-order plan.
        assert_eq!(auto.stats["trace_by"][0], "pp");
        assert_eq!(auto.first_cost, pp.first_cost, "{}", inst.name());
        assert!(auto.first_solution_ms.unwrap() < 100.0);
        *by.entry(auto.stats["best_by"].as_str().unwrap().to_owned())
            .or_default() += 1;
    }
    assert!(by.values().sum::<usize>() >= 10, "{by:?}");
}

#[test]
fn corridor_swap_is_left_to_the_members_that_can_solve_it() {
    let g = Arc::new(Grid::new(3, 2, |x, y| y == 0 || x == 1));
    let inst =
        Instance::from_coords("swap", g, &[([0, 0], [2, 0]), ([2, 0], [0, 0])], 0.8).unwrap();
    let r = solve_by_name(&Problem::new(inst), "auto", &settings(300, 1)).unwrap();
    match r.status {
        // Only pp is registered: it fails, and the others are named as skipped.
        Status::Timeout => assert!(r.stats.contains_key("skipped")),
        Status::Solved => assert!(r.cost.unwrap() >= 10, "the oracle's optimum is 10"),
        other => panic!("{other:?}: {:?}", r.error),
    }
}

#[test]
fn members_parameter_is_read_and_checked() {
    let inst = common::small_instances(1, 2).pop().unwrap();
    let problem = Problem::new(inst);
    let mut s = settings(200, 0);
    s.params.insert("members".into(), "pp,nonesuch".into());
    let r = solve_by_name(&problem, "auto", &s).unwrap();
    assert_eq!(r.stats["members"], serde_json::json!(["pp"]));
    assert_eq!(r.stats["skipped"]["nonesuch"], "not registered");
    s.params.insert("members".into(), "nonesuch".into());
    let r = solve_by_name(&problem, "auto", &s).unwrap();
    assert_eq!(r.status, Status::Error);
    s.params.insert("slice_ms".into(), "soon".into());
    let r = solve_by_name(&problem, "auto", &s).unwrap();
    assert!(r.error.unwrap().contains("slice_ms"));
}

/// CBS alone cannot prove this paper instance (a right-angle "staircase" at separation 0.8)
/// within 5 s, OA proves it in milliseconds: the portfolio runs both optimal searches, so it
/// proves what either can.
#[test]
fn the_portfolio_proves_what_either_optimal_search_can() {
    use marrt::generate::{SetSpec, paper_instance};
    let problem = marrt::Problem::new(paper_instance(50, 8, 3, &SetSpec::paper(4, 1)).unwrap());
    let s = |ms| marrt::Settings {
        time_limit: std::time::Duration::from_millis(ms),
        threads: 1,
        ..marrt::Settings::default()
    };
    let cbs = marrt::solve_by_name(&problem, "cbs", &s(300)).unwrap();
    assert!(
        !cbs.optimal,
        "cbs proved it: the instance no longer shows the point"
    );
    let auto = marrt::solve_by_name(&problem, "auto", &s(3000)).unwrap();
    assert!(
        auto.optimal,
        "auto did not prove it: {:?}",
        auto.stats.get("proved_by")
    );
    assert_eq!(auto.stats["proved_by"], "oa");
    assert!(auto.cost <= cbs.cost);
}
