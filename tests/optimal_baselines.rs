//! JA, OD, ODID and OA against each other and against the brute-force oracle.

mod common;

use std::time::Duration;

use common::oracle::{OracleObjective, optimum};
use marrt::{Instance, Problem, Settings, SolveResult, Status, solve_by_name};

const OPTIMAL: [&str; 4] = ["ja", "od", "odid", "oa"];

fn settings(ms: u64) -> Settings {
    Settings {
        time_limit: Duration::from_millis(ms),
        max_nodes: Some(2_000_000),
        ..Settings::default()
    }
}

fn run(inst: &Instance, algo: &str, ms: u64) -> SolveResult {
    let p = Problem::new(inst.clone());
    let r = solve_by_name(&p, algo, &settings(ms)).unwrap();
    assert_ne!(
        r.status,
        Status::Error,
        "{algo} on {}: {:?}",
        inst.name(),
        r.error
    );
    r
}

/// The optimum every solver that finished agrees on; counts what the oracle confirmed.
#[test]
fn all_four_prove_the_same_optimum_on_small_instances() {
    let instances = common::small_instances(240, 7);
    let (mut solved, mut infeasible, mut oracle_checked, mut undecided) = (0, 0, 0, Vec::new());
    for inst in &instances {
        let results: Vec<SolveResult> = OPTIMAL.iter().map(|a| run(inst, a, 1000)).collect();
        let costs: Vec<Option<u64>> = results
            .iter()
            .map(|r| (r.status == Status::Solved && r.optimal).then(|| r.cost.unwrap()))
            .collect();
        let proved: Vec<u64> = costs.iter().flatten().copied().collect();
        if let Some(&c) = proved.first() {
            assert!(proved.iter().all(|&x| x == c), "{}: {costs:?}", inst.name());
            // A solver that did not prove its answer may still have a plan: never below.
            for r in &results {
                if let Some(x) = r.cost {
                    assert!(x >= c, "{} {}: {x} < optimum {c}", r.algorithm, inst.name());
                }
                assert_ne!(r.status, Status::Infeasible, "{}", inst.name());
            }
            solved += 1;
        }
        let infeasible_by: Vec<String> = results
            .iter()
            .filter(|r| r.status == Status::Infeasible)
            .map(|r| r.algorithm.clone())
            .collect();
        if !infeasible_by.is_empty() {
            assert!(proved.is_empty(), "{}", inst.name());
            infeasible += 1;
        }
        if proved.len() < OPTIMAL.len() && infeasible_by.len() < OPTIMAL.len() {
            undecided.push((inst.name().to_owned(), costs.clone(), infeasible_by.clone()));
        }
        // The oracle on the small ones.
        let small = inst.grid().free_cells().len().pow(inst.num_agents() as u32) <= 200_000;
        if small {
            let o = optimum(inst, OracleObjective::Cost, 2_000_000);
            match o {
                Some(c) => assert!(
                    proved.iter().all(|&x| x == c),
                    "{}: oracle {c}, {costs:?}",
                    inst.name()
                ),
                None => assert!(
                    proved.is_empty(),
                    "{}: oracle infeasible, {costs:?}",
                    inst.name()
                ),
            }
            oracle_checked += 1;
        }
    }
    eprintln!(
        "{} instances: {solved} proved optimal, {infeasible} proved infeasible, {oracle_checked} checked by the oracle, undecided: {undecided:?}",
        instances.len()
    );
    assert!(solved >= 200);
    assert!(oracle_checked >= 60);
}
