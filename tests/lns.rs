//! Large neighbourhood search: valid plans, never worse than the warm start, real
//! improvements of a bad warm start (checked against proved optima), determinism under an
//! iteration cap with one and two threads, and parameter errors.

mod common;

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use marrt::{
    Instance, Objective, Problem, Settings, SolveContext, SolveResult, Status, solve_by_name,
};

fn settings(ms: u64, params: &[(&str, &str)]) -> Settings {
    Settings {
        time_limit: Duration::from_millis(ms),
        params: params
            .iter()
            .map(|&(k, v)| (k.to_owned(), v.to_owned()))
            .collect(),
        ..Settings::default()
    }
}

fn stat(r: &SolveResult, key: &str) -> u64 {
    r.stats
        .get(key)
        .and_then(|v| v.as_u64())
        .unwrap_or_else(|| panic!("no stat `{key}` in {:?}", r.stats))
}

/// The cost of pp's first plan, the default warm start, computed on its own.
fn pp_first_cost(problem: &Problem, s: &Settings) -> Option<u64> {
    let ctx = SolveContext::new(problem, s, Arc::new(AtomicBool::new(false)));
    marrt::algorithms::pp::first_plan(problem, &ctx, s).map(|p| ctx.objective_of(&p))
}

fn movingai(map: &str, agents: usize, sep: f64) -> Instance {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data/movingai")
        .join(map);
    marrt::load_scenario(
        &dir.join(format!("{map}.map")),
        &dir.join(format!("{map}-random-1.scen")),
        agents,
        sep,
    )
    .unwrap()
}

#[test]
fn small_instances_give_valid_plans_never_worse_than_pp_nor_below_the_optimum() {
    let mut solved = 0;
    for inst in common::small_instances(40, 11) {
        let problem = Problem::new(inst.clone());
        for objective in Objective::ALL {
            let s = Settings {
                objective,
                max_iterations: Some(20_000),
                ..settings(5_000, &[])
            };
            let r = solve_by_name(&problem, "lns", &s).unwrap();
            let cbs = solve_by_name(&problem, "cbs", &settings(2_000, &[])).unwrap();
            match r.status {
                Status::Solved => {
                    solved += 1;
                    let value = match objective {
                        Objective::Cost => r.cost.unwrap(),
                        Objective::Soc => r.soc.unwrap(),
                    };
                    let warm = pp_first_cost(&problem, &s).expect("lns solved without pp");
                    assert_eq!(stat(&r, "warm_start_cost"), warm, "{}", inst.name());
                    assert!(value <= warm, "{}: lns {value} > pp {warm}", inst.name());
                    if cbs.status == Status::Solved && cbs.optimal && objective == Objective::Cost {
                        assert!(value >= cbs.cost.unwrap(), "{}: below cbs", inst.name());
                    }
                }
                Status::Infeasible => assert_eq!(cbs.status, Status::Infeasible),
                // No warm start (pp is incomplete): nothing to improve.
                Status::Timeout => assert!(pp_first_cost(&problem, &s).is_none()),
                Status::Error => panic!("{}: {:?}", inst.name(), r.error),
            }
        }
    }
    assert!(solved >= 50, "only {solved} solved");
}

#[test]
fn a_bad_warm_start_is_improved_towards_the_proved_optimum() {
    // `seq` moves one agent at a time: valid where it works, and far from optimal.
    let (mut improvable, mut improved, mut optimal) = (0, 0, 0);
    for inst in common::small_instances(60, 23) {
        if inst.num_agents() < 2 {
            continue;
        }
        let problem = Problem::new(inst.clone());
        let seq = solve_by_name(&problem, "seq", &settings(1_000, &[])).unwrap();
        let cbs = solve_by_name(&problem, "cbs", &settings(2_000, &[])).unwrap();
        if seq.status != Status::Solved || !cbs.optimal {
            continue;
        }
        let (bad, opt) = (seq.cost.unwrap(), cbs.cost.unwrap());
        let s = Settings {
            max_iterations: Some(50_000),
            ..settings(10_000, &[("warm_start", "seq")])
        };
        let r = solve_by_name(&problem, "lns", &s).unwrap();
        assert_eq!(r.status, Status::Solved, "{}: {:?}", inst.name(), r.error);
        assert_eq!(stat(&r, "warm_start_cost"), bad, "{}", inst.name());
        let cost = r.cost.unwrap();
        assert!(cost >= opt && cost <= bad, "{}", inst.name());
        if bad > opt {
            improvable += 1;
            improved += usize::from(cost < bad);
            optimal += usize::from(cost == opt);
        }
    }
    assert!(improvable >= 10, "only {improvable} improvable warm starts");
    // Every warm start above the optimum got strictly cheaper; most reached it.
    assert_eq!(improved, improvable);
    assert!(optimal * 4 >= improvable * 3, "{optimal} of {improvable}");
}

#[test]
fn moving_ai_plans_are_valid_and_improve_pp_at_both_separations() {
    for sep in [0.5, 0.8] {
        let problem = Problem::new(movingai("random-32-32-10", 60, sep));
        for threads in [1, 2] {
            let s = Settings {
                threads,
                max_iterations: Some(400_000),
                ..settings(60_000, &[])
            };
            let r = solve_by_name(&problem, "lns", &s).unwrap();
            assert_eq!(r.status, Status::Solved, "sep {sep}: {:?}", r.error);
            let warm = stat(&r, "warm_start_cost");
            assert!(
                r.cost.unwrap() < warm,
                "sep {sep}, {threads} threads: {} not below pp's {warm}",
                r.cost.unwrap()
            );
        }
    }
}

#[test]
fn each_neighbourhood_alone_improves_a_warehouse_plan() {
    let problem = Problem::new(movingai("warehouse-10-20-10-2-1", 80, 0.8));
    for kind in ["random", "agent", "map", "adaptive"] {
        let s = Settings {
            max_iterations: Some(300_000),
            ..settings(60_000, &[("neighbourhood", kind)])
        };
        let r = solve_by_name(&problem, "lns", &s).unwrap();
        assert_eq!(r.status, Status::Solved, "{kind}: {:?}", r.error);
        assert!(r.cost.unwrap() < stat(&r, "warm_start_cost"), "{kind}");
        let used: Vec<u64> = serde_json::from_value(r.stats["lns_neighbourhoods"].clone()).unwrap();
        let only = ["random", "agent", "map"].iter().position(|&k| k == kind);
        if let Some(h) = only {
            assert!(used.iter().enumerate().all(|(i, &u)| (i == h) == (u > 0)));
        } else {
            assert!(used.iter().all(|&u| u > 0), "adaptive drew {used:?}");
        }
    }
}

#[test]
fn same_seed_same_plan_under_an_iteration_cap_and_two_threads_buy_more() {
    // Crowded enough that neither reaches the sum of distances within the cap.
    let problem = Problem::new(movingai("random-32-32-10", 200, 0.5));
    let run = |threads: usize, seed: u64| {
        let s = Settings {
            threads,
            seed,
            max_iterations: Some(150_000),
            ..settings(120_000, &[])
        };
        solve_by_name(&problem, "lns", &s).unwrap()
    };
    let mut costs = Vec::new();
    for threads in [1, 2] {
        let a = run(threads, 7);
        let b = run(threads, 7);
        assert_eq!(a.status, Status::Solved);
        assert_eq!(a.paths, b.paths, "{threads} threads: not deterministic");
        assert_eq!(a.trace.len(), b.trace.len());
        // Near the floor one seed's plans can tie either way: the sum over three cannot.
        let others: u64 = [8, 9].iter().map(|&s| run(threads, s).cost.unwrap()).sum();
        costs.push(a.cost.unwrap() + others);
    }
    // Each thread has the cap to itself, so two threads do twice the work: it must show.
    assert!(
        costs[1] < costs[0],
        "2 threads {} vs 1 thread {}",
        costs[1],
        costs[0]
    );
}

/// Two threads under an iteration cap: the plan and every counter are the same run after
/// run (what each thread takes from the other, changes and plans, is fixed by the rounds,
/// not by timing), each thread finds improvements of its own, each keeps some of the
/// other's, and the dearer takes the cheaper plan: the threads work on one plan, not two. The plan is checked pair by pair against the rule.
#[test]
fn two_threads_are_deterministic_and_both_contribute_improvements() {
    let problem = Problem::new(movingai("random-32-32-10", 200, 0.5));
    let s = Settings {
        threads: 2,
        seed: 3,
        // Counted per thread, in iterations and search expansions (pp's first plan too).
        max_iterations: Some(300_000),
        // Rounds short enough that the threads exchange changes many times, and converge
        // on the cheaper plan every other round.
        ..settings(120_000, &[("sync_work", "5000"), ("resync", "2")])
    };
    let runs: Vec<SolveResult> = (0..3)
        .map(|_| solve_by_name(&problem, "lns", &s).unwrap())
        .collect();
    assert_eq!(runs[0].status, Status::Solved, "{:?}", runs[0].error);
    let keys = [
        "lns_iterations",
        "lns_expansions",
        "lns_merged",
        "lns_accepted",
        "lns_adopted",
        "lns_catch_up_work",
    ];
    for r in &runs[1..] {
        assert_eq!(r.paths, runs[0].paths, "not deterministic");
        assert_eq!(r.cost, runs[0].cost);
        for key in keys {
            assert_eq!(r.stats[key], runs[0].stats[key], "{key}");
        }
    }
    let r = &runs[0];
    assert!(r.cost.unwrap() < stat(r, "warm_start_cost"));
    let accepted: Vec<u64> = serde_json::from_value(r.stats["lns_accepted"].clone()).unwrap();
    assert_eq!(accepted.len(), 2);
    assert!(
        accepted.iter().all(|&a| a > 0),
        "accepted per thread {accepted:?}"
    );
    assert!(
        stat(r, "lns_merged") > 0,
        "no change crossed between the threads"
    );
    assert!(
        stat(r, "lns_adopted") > 0,
        "no thread took the other's cheaper plan"
    );
    // Independently of the library's validator: no two agents too close at any step.
    let grid = problem.grid();
    let paths: Vec<Vec<marrt::Cell>> = r
        .paths
        .as_ref()
        .unwrap()
        .iter()
        .map(|p| {
            p.iter()
                .map(|c| grid.cell_at(c[0], c[1]).unwrap())
                .collect()
        })
        .collect();
    let at = |p: &[marrt::Cell], t: usize| p[t.min(p.len() - 1)];
    let horizon = paths.iter().map(Vec::len).max().unwrap();
    for t in 0..horizon {
        for (i, a) in paths.iter().enumerate() {
            for b in &paths[i + 1..] {
                let (a0, a1, b0, b1) = (at(a, t), at(a, t + 1), at(b, t), at(b, t + 1));
                assert!(!common::too_close(grid, a0, a1, b0, b1, 0.5), "step {t}");
            }
        }
    }
}

#[test]
fn bad_parameters_are_errors_naming_the_parameter() {
    let problem = Problem::new(common::random_instance(3, 8, 8, 3, 0.1, 0.5));
    for (param, value, expect) in [
        ("size", "1", "size"),
        ("size", "many", "size"),
        ("neighbourhood", "nearby", "neighbourhood"),
        ("sync_work", "0", "sync_work"),
        ("resync", "often", "resync"),
        ("warm_start", "lns", "warm_start"),
        ("warm_start", "nosuch", "nosuch"),
    ] {
        let r = solve_by_name(&problem, "lns", &settings(1_000, &[(param, value)])).unwrap();
        assert_eq!(r.status, Status::Error, "{param}={value}");
        let msg = r.error.unwrap();
        assert!(msg.contains(expect), "{param}={value}: {msg}");
    }
}

/// An LNS worker on `plan` (adaptive neighbourhoods, `size` agents an iteration, random
/// stream `seed`), or `None` when `ctx` says stop while it tables the plan.
fn lns_worker<'a>(
    problem: &'a Problem,
    plan: &marrt::Plan,
    ctx: &SolveContext,
    size: usize,
    seed: u64,
) -> Option<marrt::algorithms::lns::worker::Worker<'a>> {
    use marrt::algorithms::lns::neighbourhood::{Kind, Picker};
    use marrt::algorithms::lns::size::{Size, Sizer};
    let mut stop = marrt::solver::StopCheck::new(ctx, None);
    marrt::algorithms::lns::worker::Worker::new(
        problem,
        Objective::Cost,
        plan,
        (
            Picker::new(problem, Kind::Adaptive, (0, 1)),
            Sizer::new(Size::Fixed(size), problem.num_agents()),
        ),
        marrt::rng::rng_for(seed, &[0]),
        usize::MAX,
        &mut stop,
    )
}

/// A worker tables the whole plan before its first iteration; on a plan of millions of cells
/// that takes a good part of a second, so it stops tabling when the run stops: a worker asked
/// to start on a cancelled run gives up instead of building its table, and one on a live run
/// starts from the plan's cost.
#[test]
fn a_worker_gives_up_tabling_a_plan_once_the_run_stops() {
    let problem = Problem::new(movingai("random-32-32-10", 100, 0.5));
    let s = settings(10_000, &[]);
    let ctx = SolveContext::new(&problem, &s, Arc::new(AtomicBool::new(false)));
    let plan = marrt::algorithms::pp::first_plan(&problem, &ctx, &s).expect("pp plans 100 agents");
    let cost = ctx.objective_of(&plan);
    let worker = |ctx: &SolveContext| lns_worker(&problem, &plan, ctx, 8, 1).map(|w| w.total());
    assert_eq!(worker(&ctx), Some(cost));
    ctx.cancel();
    assert_eq!(worker(&ctx), None);
}

/// Parallel threads converge on the cheapest plan by adopting it: a worker that adopts
/// another's plan holds exactly that plan, at its cost, and its table holds it too — the
/// repairs that follow keep the plan valid and its reported total true.
#[test]
fn a_worker_that_adopts_another_plan_holds_that_plan_and_repairs_it_validly() {
    use marrt::solver::StopCheck;

    let problem = Problem::new(movingai("random-32-32-10", 150, 0.5));
    let s = settings(60_000, &[]);
    let ctx = SolveContext::new(&problem, &s, Arc::new(AtomicBool::new(false)));
    let plan = marrt::algorithms::pp::first_plan(&problem, &ctx, &s).expect("pp plans 150 agents");
    let worker =
        |seed| lns_worker(&problem, &plan, &ctx, 4, seed).expect("a live run tables the plan");
    let (mut a, mut b) = (worker(1), worker(2));
    let mut stop = StopCheck::new(&ctx, None);
    for _ in 0..40 {
        b.step(&mut stop);
    }
    assert!(b.total() < a.total(), "b's repairs found nothing to adopt");
    let moved = a.adopt(b.paths());
    assert!(moved > 0 && moved < problem.num_agents(), "moved {moved}");
    assert_eq!(a.paths(), b.paths());
    assert_eq!(a.total(), b.total());
    for _ in 0..40 {
        a.step(&mut stop);
    }
    let after = a.plan();
    marrt::validate(problem.instance(), &after).expect("a valid plan after adopting");
    assert_eq!(ctx.objective_of(&after), a.total());
}
