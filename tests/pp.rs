//! Prioritized planning: valid plans, never below the oracle's optimum, the documented
//! corridor failure, determinism and the node and iteration caps.

mod common;

use std::sync::Arc;
use std::time::Duration;

use common::oracle::{OracleObjective, optimum};
use marrt::generate::SetSpec;
use marrt::{Grid, Instance, Objective, Problem, Settings, Status, solve_by_name};

/// Instances small enough for the brute-force oracle to answer in well under a second.
fn oracle_sized(count: usize, seed: u64) -> Vec<Instance> {
    common::small_instances(count, seed)
        .into_iter()
        .filter(|i| {
            i.num_agents() <= 2 || (i.num_agents() == 3 && i.grid().free_cells().len() <= 50)
        })
        .collect()
}

fn settings(ms: u64) -> Settings {
    Settings {
        time_limit: Duration::from_millis(ms),
        ..Settings::default()
    }
}

#[test]
fn plans_are_valid_and_never_beat_the_oracle() {
    let mut solved = 0;
    let mut at_optimum = 0;
    let instances = oracle_sized(60, 3);
    assert!(instances.len() >= 30);
    for inst in &instances {
        let problem = Problem::new(inst.clone());
        let r = solve_by_name(&problem, "pp", &settings(2000)).unwrap();
        let opt = optimum(inst, OracleObjective::Cost, 300_000);
        match r.status {
            Status::Solved => {
                solved += 1;
                let opt = opt.expect("pp solved an instance the oracle calls infeasible");
                let cost = r.cost.unwrap();
                assert!(
                    cost >= opt,
                    "{}: pp {cost} below optimum {opt}",
                    inst.name()
                );
                at_optimum += usize::from(cost == opt);
                assert_eq!(r.optimal, cost == r.lower_bound.unwrap(), "{}", inst.name());
                // Teams of at most 8 (here 4) have all orders tried: the run ends well before its limit.
                assert!(r.time_ms < 1500.0, "{}: {} ms", inst.name(), r.time_ms);
            }
            Status::Infeasible => assert_eq!(opt, None, "{}", inst.name()),
            Status::Timeout => {} // pp is incomplete; the corridor test pins a known case
            Status::Error => panic!("{}: {:?}", inst.name(), r.error),
        }
    }
    assert!(
        solved * 10 >= instances.len() * 7,
        "pp solved only {solved} of {} small instances",
        instances.len()
    );
    assert!(
        at_optimum * 2 >= solved,
        "pp optimal on {at_optimum} of {solved}"
    );
}

#[test]
fn sum_of_costs_objective_is_respected() {
    // One agent alone: pp's single search is exact, so it must hit the oracle's soc
    // optimum; with two, pp's plan is at the optimum on most instances.
    let (mut solved, mut exact, mut total) = (0, 0, 0);
    for inst in oracle_sized(30, 5)
        .into_iter()
        .filter(|i| i.num_agents() <= 2)
    {
        total += 1;
        let problem = Problem::new(inst.clone());
        let s = Settings {
            objective: Objective::Soc,
            ..settings(2000)
        };
        let r = solve_by_name(&problem, "pp", &s).unwrap();
        if r.status == Status::Solved {
            solved += 1;
            let opt = optimum(&inst, OracleObjective::Soc, 300_000).unwrap();
            if inst.num_agents() == 1 {
                assert_eq!(r.soc.unwrap(), opt, "{}", inst.name());
            }
            exact += usize::from(r.soc.unwrap() == opt);
        }
    }
    eprintln!("{solved} of {total} solved, {exact} at the soc optimum");
    assert!(
        solved * 10 >= total * 8 && exact * 10 >= solved * 7,
        "{solved} {exact} {total}"
    );
}

#[test]
fn corridor_swap_defeats_every_order() {
    //   . . .
    //   @ . @
    let g = Arc::new(Grid::new(3, 2, |x, y| y == 0 || x == 1));
    let inst =
        Instance::from_coords("swap", g, &[([0, 0], [2, 0]), ([2, 0], [0, 0])], 0.8).unwrap();
    assert_eq!(optimum(&inst, OracleObjective::Cost, 100_000), Some(10));
    let r = solve_by_name(&Problem::new(inst), "pp", &settings(2000)).unwrap();
    assert_eq!(r.status, Status::Timeout);
    // Both orders were tried and failed, and pp gave up at once instead of waiting.
    assert_eq!(r.stats["orders_failed"], 2);
    assert_eq!(r.stats["all_orders_tried"], true);
    assert!(r.time_ms < 500.0);
}

#[test]
fn waits_for_an_earlier_agent_to_pass_its_goal() {
    // Agent 0 crosses the whole row; agent 1's goal is on that row one step from its start.
    // Agent 1 must not rest on its goal before agent 0 has gone by.
    let g = Arc::new(Grid::new(5, 2, |_, _| true));
    let inst =
        Instance::from_coords("pass", g, &[([0, 0], [4, 0]), ([2, 1], [2, 0])], 0.8).unwrap();
    let opt = optimum(&inst, OracleObjective::Cost, 100_000).unwrap();
    let r = solve_by_name(&Problem::new(inst), "pp", &settings(1000)).unwrap();
    // `solve` validated the plan: agent 1 did not rest in agent 0's way.
    assert_eq!(r.status, Status::Solved);
    assert!(r.cost.unwrap() >= opt && r.cost.unwrap() > r.lower_bound.unwrap());
}

#[test]
fn paper_instances_are_solved_deterministically() {
    let spec = SetSpec::paper(1, 7);
    let instances: Vec<Instance> = spec
        .generate()
        .unwrap()
        .into_iter()
        .filter(|i| i.grid().width() <= 30)
        .collect();
    let s = Settings {
        max_iterations: Some(200_000),
        ..settings(5000)
    };
    for inst in instances {
        let problem = Problem::new(inst.clone());
        let a = solve_by_name(&problem, "pp", &s).unwrap();
        let b = solve_by_name(&problem, "pp", &s).unwrap();
        assert_eq!(a.status, Status::Solved, "{}", inst.name());
        assert_eq!((a.cost, &a.paths), (b.cost, &b.paths), "{}", inst.name());
        assert!(a.cost >= a.lower_bound);
    }
}

#[test]
fn node_cap_ends_the_run() {
    let inst = SetSpec::paper(1, 3).generate().unwrap().pop().unwrap(); // 90×90, 10 agents
    let s = Settings {
        max_nodes: Some(50),
        ..settings(5000)
    };
    let r = solve_by_name(&Problem::new(inst), "pp", &s).unwrap();
    assert_eq!(r.status, Status::Timeout);
    assert!(r.time_ms < 1000.0);
}

#[test]
fn wide_separations_keep_neighbouring_cells_apart() {
    // At separations of 1 and more, agents on adjacent cells conflict too: the reservation
    // must check every offset within the rule's radius. `solve` validates every plan.
    let mut solved = 0;
    for (k, sep) in [1.0, 1.5, 2.2].into_iter().cycle().take(18).enumerate() {
        let inst = common::random_instance(100 + k as u64, 9, 8, 1 + k % 3, 0.1, sep);
        let r = solve_by_name(&Problem::new(inst.clone()), "pp", &settings(1000)).unwrap();
        assert_ne!(r.status, Status::Error, "{}: {:?}", inst.name(), r.error);
        if r.status == Status::Solved {
            solved += 1;
            if inst.num_agents() <= 2 {
                let opt = optimum(&inst, OracleObjective::Cost, 300_000).unwrap();
                assert!(r.cost.unwrap() >= opt, "{} sep {sep}", inst.name());
            }
        }
    }
    assert!(solved >= 9, "only {solved} of 18 solved");
}
