//! The `auto` portfolio: valid plans, never worse than pp alone, one thread and several,
//! members chosen from the registry's capabilities, and proofs whenever a member can prove.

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
    let (mut compared, mut solved) = (0, 0);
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
                compared += 1;
                assert_eq!(auto.status, Status::Solved, "{}", inst.name());
                assert!(auto.cost <= pp.cost, "{} threads {threads}", inst.name());
            }
            if pp.status == Status::Infeasible {
                assert_eq!(auto.status, Status::Infeasible);
            }
            if auto.status == Status::Solved {
                solved += 1;
                check_trace(&auto);
                assert!(auto.cost >= auto.lower_bound);
                // Generous: the machine may be loaded; the point is "near the limit, not far".
                assert!(
                    auto.time_ms < 2000.0,
                    "{}: {} ms",
                    inst.name(),
                    auto.time_ms
                );
            }
        }
    }
    // The comparison is made on most of the 48 solves, not on a lucky few.
    assert!(
        compared >= 24 && solved >= compared,
        "{compared} compared, {solved} solved"
    );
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

/// pp cannot solve the corridor swap (one agent must wait in the side cell while the other
/// passes); the optimal members can, and prove the oracle's optimum.
#[test]
fn corridor_swap_is_solved_and_proved_by_the_optimal_members() {
    let g = Arc::new(Grid::new(3, 2, |x, y| y == 0 || x == 1));
    let inst =
        Instance::from_coords("swap", g, &[([0, 0], [2, 0]), ([2, 0], [0, 0])], 0.8).unwrap();
    let problem = Problem::new(inst);
    let pp = solve_by_name(&problem, "pp", &settings(300, 1)).unwrap();
    assert_eq!(pp.status, Status::Timeout);
    let r = solve_by_name(&problem, "auto", &settings(3000, 1)).unwrap();
    assert_eq!(r.status, Status::Solved, "{:?}", r.error);
    assert_eq!(r.cost, Some(10), "the oracle's optimum is 10");
    assert!(r.optimal);
    let members = r.stats["members"].as_array().unwrap();
    assert!(members.contains(&r.stats["proved_by"]), "{:?}", r.stats);
}

#[test]
fn members_parameter_is_read_and_checked() {
    let inst = common::small_instances(1, 2).pop().unwrap();
    let problem = Problem::new(inst);
    let mut s = settings(200, 0);
    s.params.insert("members".into(), "pp,optimal".into());
    let r = solve_by_name(&problem, "auto", &s).unwrap();
    assert_eq!(r.stats["members"], serde_json::json!(["pp", "oa", "cbs"]));
    // `soc`: OA does not minimise it, so `optimal` is CBS alone.
    s.objective = marrt::Objective::Soc;
    let r = solve_by_name(&problem, "auto", &s).unwrap();
    assert_eq!(r.stats["members"], serde_json::json!(["pp", "cbs"]));
    s.params.insert("members".into(), "pp,nonesuch".into());
    let r = solve_by_name(&problem, "auto", &s).unwrap();
    assert_eq!(r.status, Status::Error);
    assert!(r.error.unwrap().contains("no algorithm `nonesuch`"));
    s.params.insert("members".into(), "pp".into());
    s.params.insert("slice_ms".into(), "soon".into());
    let r = solve_by_name(&problem, "auto", &s).unwrap();
    assert!(r.error.unwrap().contains("slice_ms"));
}

/// Whatever either optimal search proves alone, the portfolio proves too, at the same cost:
/// it runs both (CBS and OA fail on different instances: CBS on right-angle "staircases" at
/// separation 0.8, OA on large interacting groups). The portfolio gets ten times the time,
/// because on one thread its members take turns.
#[test]
fn the_portfolio_proves_what_either_optimal_search_can() {
    use marrt::generate::paper_instance;
    let spec = SetSpec::paper(4, 1);
    let mut proved = 0;
    for (size, agents, index) in [(50, 8, 3), (30, 6, 0), (50, 10, 1), (70, 9, 2)] {
        let problem = Problem::new(paper_instance(size, agents, index, &spec).unwrap());
        let name = problem.instance().name().to_owned();
        let alone: Vec<SolveResult> = ["cbs", "oa"]
            .iter()
            .map(|a| solve_by_name(&problem, a, &settings(300, 1)).unwrap())
            .collect();
        let auto = solve_by_name(&problem, "auto", &settings(3000, 1)).unwrap();
        let members = auto.stats["members"].as_array().unwrap();
        assert!(members.contains(&"cbs".into()) && members.contains(&"oa".into()));
        if let Some(r) = alone.iter().find(|r| r.optimal) {
            proved += 1;
            assert!(
                auto.optimal,
                "{name}: {} proved it, auto did not",
                r.algorithm
            );
            assert_eq!(auto.cost, r.cost, "{name}");
        }
    }
    assert!(proved >= 3, "only {proved} of 4 instances proved alone");
}

/// `marrt algorithms` prints what the portfolio chooses by.
#[test]
fn algorithms_prints_the_capabilities() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_marrt"))
        .args(["algorithms", "ja"])
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(out.status.success());
    assert!(
        text.contains("capabilities: proves optimality; meant for 1–4 agents (at most 255); superseded by `od`"),
        "{text}"
    );
}

/// With an iteration cap the members run one after another, each to the cap, so the plan
/// is a function of the instance, the settings and the seed: the same on every run and
/// whatever the number of threads.
#[test]
fn an_iteration_cap_makes_the_plan_independent_of_timing_and_threads() {
    let problem = common::bundled::movingai_problem("random-32-32-10", 60, 0.5);
    let run = |threads: usize| {
        let s = Settings {
            max_iterations: Some(20_000),
            ..settings(120_000, threads)
        };
        solve_by_name(&problem, "auto", &s).unwrap()
    };
    let first = run(1);
    assert_eq!(first.status, Status::Solved, "{:?}", first.error);
    assert_eq!(first.stats["mode"], "sequential");
    check_trace(&first);
    // The improvers ran: the final plan is not the first one.
    assert!(first.cost < first.first_cost, "{:?}", first.trace);
    for threads in [1, 2] {
        let again = run(threads);
        assert_eq!(again.paths, first.paths, "{threads} threads: another plan");
    }
}

/// On two threads a parallel member (LNS) takes both when no other member waits for a
/// thread, or when its claim on the threads is the least of all (fair sharing would give it
/// each free thread in turn): alone it does; beside lacam and pp it does too, from its first
/// turn, before which it has used no time at all while their first plans have; on one
/// thread there is nothing to take.
#[test]
fn lns_takes_every_thread_when_no_member_waits_or_its_claim_is_the_least() {
    // 100 agents: lns is a member, and with more members than threads they take turns.
    let problem = common::bundled::movingai_problem("random-32-32-10", 100, 0.5);
    let parallel = |r: &SolveResult| r.stats.get("parallel_turns").and_then(|v| v.as_u64());
    let mut alone = settings(1_000, 2);
    alone.params.insert("members".into(), "lns".into());
    let r = solve_by_name(&problem, "auto", &alone).unwrap();
    assert_eq!(r.status, Status::Solved);
    assert!(parallel(&r).is_some_and(|n| n >= 1), "{:?}", r.stats);
    for threads in [1, 2] {
        let r = solve_by_name(&problem, "auto", &settings(1_500, threads)).unwrap();
        assert_eq!(r.status, Status::Solved);
        check_trace(&r);
        let members = r.stats["members"].as_array().unwrap();
        assert!(
            members.len() >= 3 && members.iter().any(|m| m == "lns"),
            "{members:?}"
        );
        assert_eq!(r.stats["mode"], "sliced");
        match threads {
            1 => assert_eq!(parallel(&r), None, "{:?}", r.stats),
            _ => assert!(parallel(&r).is_some_and(|n| n >= 1), "{:?}", r.stats),
        }
    }
}

/// On a large instance `auto`'s first plan is the cheap LaCAM\* configuration's (no guide
/// paths, one draw, no anytime) — `at_scale=always` makes this instance "large" — and the
/// defaults' plans follow; below the declared size the first plan is the guided one's.
#[test]
fn at_scale_the_first_plan_is_cheap_lacam_s() {
    let problem = common::bundled::movingai_problem("warehouse-10-20-10-2-1", 200, 0.5);
    let capped = |params: &[(&str, &str)]| {
        let mut s = Settings {
            max_iterations: Some(2_000),
            ..settings(120_000, 1)
        };
        for &(k, v) in params {
            s.params.insert(k.into(), v.into());
        }
        s
    };
    let cheap = [("guide", "false"), ("draws", "1"), ("anytime", "false")];
    let fast = solve_by_name(&problem, "lacam", &capped(&cheap)).unwrap();
    let guided = solve_by_name(&problem, "lacam", &capped(&[("anytime", "false")])).unwrap();
    assert_eq!(
        (fast.status, guided.status),
        (Status::Solved, Status::Solved)
    );
    assert_ne!(fast.cost, guided.cost, "the test must tell the two apart");
    let auto = solve_by_name(&problem, "auto", &capped(&[("at_scale", "always")])).unwrap();
    assert_eq!(auto.status, Status::Solved, "{:?}", auto.error);
    check_trace(&auto);
    assert_eq!(auto.first_cost, fast.cost, "{:?}", auto.stats);
    assert_eq!(auto.stats["first_plan_at_scale"], "lacam");
    assert_eq!(auto.stats["trace_by"][0], "lacam");
    assert!(auto.cost < fast.cost, "the defaults and LNS improved on it");
    let declared = solve_by_name(&problem, "auto", &capped(&[])).unwrap();
    assert_eq!(
        declared.first_cost, guided.cost,
        "200 agents: below the declared size"
    );
    assert!(!declared.stats.contains_key("first_plan_at_scale"));
}
