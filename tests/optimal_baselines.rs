//! JA, OD, ODID and OA against each other and against the brute-force oracle.

mod common;

use std::time::Duration;

use common::oracle::{OracleObjective, optimum};
use marrt::{Instance, Problem, Settings, SolveResult, Status, solve_by_name};

const OPTIMAL: [&str; 4] = ["ja", "od", "odid", "oa"];

/// The wall-clock limit of every solve here: only a backstop. The node cap bounds the work,
/// so a loaded machine makes a solve slower, never its answer different (at a 2 s limit a
/// busy box turned proofs into timeouts).
const BACKSTOP_MS: u64 = 60_000;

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

/// What the four solvers said about one instance.
#[derive(Debug, PartialEq, Eq)]
enum Verdict {
    /// Every solver proved this optimum.
    Optimal(u64),
    /// Every solver proved there is no plan.
    Infeasible,
}

/// Runs all four on `inst` and checks that they agree, with each other and (when `oracle`)
/// with the brute-force oracle. Panics on any disagreement or undecided answer.
fn verdict(inst: &Instance, oracle: bool, ms: u64) -> Verdict {
    verdict_and_results(inst, oracle, ms).0
}

fn verdict_and_results(inst: &Instance, oracle: bool, ms: u64) -> (Verdict, Vec<SolveResult>) {
    let results: Vec<SolveResult> = OPTIMAL.iter().map(|a| run(inst, a, ms)).collect();
    let v = match results[0].status {
        Status::Solved => Verdict::Optimal(results[0].cost.unwrap()),
        Status::Infeasible => Verdict::Infeasible,
        s => panic!("ja on {}: {s:?}", inst.name()),
    };
    for r in &results {
        let got = match r.status {
            Status::Solved => {
                assert!(
                    r.optimal,
                    "{} on {} did not prove optimality",
                    r.algorithm,
                    inst.name()
                );
                // Every improvement is traced, the last one is the answer.
                assert_eq!(r.trace.last().map(|t| t.1), r.cost);
                assert_eq!(r.first_cost, r.trace.first().map(|t| t.1));
                Verdict::Optimal(r.cost.unwrap())
            }
            Status::Infeasible => Verdict::Infeasible,
            s => panic!("{} on {}: {s:?}", r.algorithm, inst.name()),
        };
        assert_eq!(
            got,
            v,
            "{} on {} disagrees with ja",
            r.algorithm,
            inst.name()
        );
    }
    if oracle {
        let o = optimum(inst, OracleObjective::Cost, 2_000_000);
        let expected = o.map_or(Verdict::Infeasible, Verdict::Optimal);
        assert_eq!(v, expected, "{}: the oracle disagrees", inst.name());
    }
    (v, results)
}

/// Whether the oracle's joint space (free cells to the power of the agents) is small.
fn oracle_sized(inst: &Instance) -> bool {
    (inst.grid().free_cells().len() as u64).pow(inst.num_agents() as u32) <= 40_000
}

#[test]
fn all_four_prove_the_same_optimum_on_small_instances() {
    let instances = common::small_instances(240, 7);
    let (mut optimal, mut infeasible, mut checked, mut improved) = (0, 0, 0, 0);
    for inst in &instances {
        let oracle = oracle_sized(inst);
        checked += oracle as usize;
        let (v, results) = verdict_and_results(inst, oracle, BACKSTOP_MS);
        match v {
            Verdict::Optimal(_) => optimal += 1,
            Verdict::Infeasible => infeasible += 1,
        }
        // OA's trace: strictly falling costs, the first one its first solution.
        let oa = &results[3];
        assert!(
            oa.trace
                .windows(2)
                .all(|w| w[1].1 < w[0].1 && w[1].0 >= w[0].0)
        );
        improved += (oa.trace.len() > 1) as usize;
    }
    eprintln!(
        "{optimal} optimal, {infeasible} infeasible, {checked} checked by the oracle, \
         OA improved on its first solution {improved} times"
    );
    assert!(optimal >= 200);
    assert!(
        checked >= 60,
        "only {checked} instances small enough for the oracle"
    );
}

/// A `w × h` map with about 30 % obstacles and `n` agents, or `None` when the draw leaves
/// too little room or puts two starts or goals too close.
fn cramped(seed: u64, w: u32, h: u32, n: usize, sep: f64) -> Option<Instance> {
    use marrt::rng::{below, chance, rng_for};
    let mut rng = rng_for(seed, &[0xc4a3]);
    let blocked: Vec<bool> = (0..w * h).map(|_| chance(&mut rng, 0.3)).collect();
    let grid = std::sync::Arc::new(marrt::Grid::new(w, h, |x, y| {
        !blocked[(y * w + x) as usize]
    }));
    let free = grid.free_cells().to_vec();
    if free.len() < n + 2 {
        return None;
    }
    let mut agents = Vec::new();
    while agents.len() < n {
        let s = free[below(&mut rng, free.len() as u64) as usize];
        let g = free[below(&mut rng, free.len() as u64) as usize];
        if agents
            .iter()
            .all(|a: &marrt::Agent| a.start != s && a.goal != g)
        {
            agents.push(marrt::Agent { start: s, goal: g });
        }
    }
    Instance::new(format!("cramped-{seed}"), grid, agents, sep).ok()
}

#[test]
fn cramped_instances_are_proved_infeasible_by_exhaustion() {
    // Tiny, crowded maps: many are infeasible although every goal is reachable alone, which
    // JA and OD can only prove by exhausting the joint space, and ODID and OA by merging the
    // agents that block each other and exhausting their group's space.
    let (mut hard_infeasible, mut optimal) = (0, 0);
    for seed in 0..120u64 {
        let w = 3 + (seed % 3) as u32;
        let n = 2 + (seed % 2) as usize;
        let sep = if seed % 4 < 2 { 0.5 } else { 0.8 };
        let Some(inst) = cramped(seed, w, 3, n, sep) else {
            continue;
        };
        let trivial = Problem::new(inst.clone()).is_trivially_infeasible();
        match verdict(&inst, true, BACKSTOP_MS) {
            Verdict::Infeasible if !trivial => hard_infeasible += 1,
            Verdict::Optimal(_) => optimal += 1,
            Verdict::Infeasible => {}
        }
    }
    eprintln!("{hard_infeasible} infeasible by exhaustion, {optimal} optimal");
    assert!(
        hard_infeasible >= 5,
        "only {hard_infeasible} non-trivially infeasible"
    );
    assert!(optimal >= 20);
}
