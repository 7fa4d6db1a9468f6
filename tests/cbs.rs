//! CBS against the brute-force oracle, the lower bound and the published Moving AI optima.

mod common;

use std::path::Path;
use std::time::Duration;

use common::oracle::{OracleObjective, optimum};
use marrt::{Instance, Objective, Problem, Settings, SolveResult, Status, solve_by_name};

fn settings(objective: Objective, ms: u64) -> Settings {
    Settings {
        time_limit: Duration::from_millis(ms),
        objective,
        max_nodes: Some(20_000),
        ..Settings::default()
    }
}

/// The optimal solvers cross-checked against the oracle and each other: adding JA or OA to
/// every agreement test is adding its name here.
const OPTIMAL_SOLVERS: &[&str] = &["cbs"];

/// `algorithm`'s result on `inst`; every result has passed the validator inside `solve`.
fn run(algorithm: &str, inst: &Instance, s: &Settings) -> SolveResult {
    let r = solve_by_name(&Problem::new(inst.clone()), algorithm, s).unwrap();
    assert_ne!(
        r.status,
        Status::Error,
        "{algorithm} {}: {:?}",
        inst.name(),
        r.error
    );
    r
}

/// CBS's result on `inst`.
fn cbs(inst: &Instance, s: &Settings) -> SolveResult {
    run("cbs", inst, s)
}

/// The optimum CBS proves under `objective`, or `None` when it proves none.
fn proved(r: &SolveResult, objective: Objective) -> Option<u64> {
    (r.status == Status::Solved && r.optimal).then(|| match objective {
        Objective::Cost => r.cost.unwrap(),
        Objective::Soc => r.soc.unwrap(),
    })
}

/// Whether the oracle's joint state space (free cells to the power of agents) is small
/// enough to search in a few milliseconds.
fn oracle_sized(inst: &Instance) -> bool {
    (inst.grid().free_cells().len() as f64).powi(inst.num_agents() as i32) <= 50_000.0
}

/// The oracle's optimum (`None`: no plan exists).
fn oracle(inst: &Instance, objective: Objective) -> Option<u64> {
    let o = match objective {
        Objective::Cost => OracleObjective::Cost,
        Objective::Soc => OracleObjective::Soc,
    };
    optimum(inst, o, 2_000_000)
}

/// Every solver of [`OPTIMAL_SOLVERS`] agrees with the oracle's `want` on `inst`: it proves
/// that optimum, or, when no plan exists, claims none. Returns whether a plan exists.
fn check_agrees(inst: &Instance, objective: Objective, want: Option<u64>) -> bool {
    let mut s = settings(objective, 2_000);
    // Without a plan CBS's tree is usually infinite: a small cap ends the run quickly.
    s.max_nodes = Some(5_000);
    for algorithm in OPTIMAL_SOLVERS {
        let r = run(algorithm, inst, &s);
        match want {
            Some(opt) => assert_eq!(
                proved(&r, objective),
                Some(opt),
                "{algorithm} {} {objective:?}",
                inst.name()
            ),
            None => assert_ne!(r.status, Status::Solved, "{algorithm} {}", inst.name()),
        }
    }
    want.is_some()
}

#[test]
fn proves_the_oracle_optimum_on_small_instances() {
    let mut checked = [0usize; 2];
    let mut multi = 0;
    let mut infeasible = 0;
    for inst in common::small_instances(300, 7)
        .into_iter()
        .filter(oracle_sized)
    {
        for (k, objective) in [Objective::Cost, Objective::Soc].into_iter().enumerate() {
            if check_agrees(&inst, objective, oracle(&inst, objective)) {
                checked[k] += 1;
                multi += usize::from(inst.num_agents() > 1);
            } else {
                infeasible += 1;
            }
        }
    }
    assert!(
        checked[0] >= 100 && checked[1] >= 100 && multi >= 100 && infeasible > 0,
        "{checked:?} {multi} {infeasible}"
    );
}

#[test]
fn solutions_on_many_instances_are_valid_and_bounded() {
    let mut solved = 0;
    for inst in common::small_instances(240, 3) {
        let r = cbs(&inst, &settings(Objective::Cost, 300));
        if r.status == Status::Solved {
            solved += 1;
            assert!(r.cost.unwrap() >= r.lower_bound.unwrap(), "{}", inst.name());
            assert!(
                r.optimal,
                "{}: small instances are proved fast",
                inst.name()
            );
        }
    }
    assert!(solved >= 200, "{solved}");
}

#[test]
fn reproduces_published_sums_of_costs_on_random_32_32_20() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/movingai/random-32-32-20");
    let map = dir.join("random-32-32-20.map");
    for (scen, want) in [
        ("random-32-32-20-even-1.scen", [4, 11, 29, 66, 102]),
        ("random-32-32-20-random-1.scen", [36, 52, 81, 101, 132]),
    ] {
        for (k, &soc) in want.iter().enumerate() {
            let inst = marrt::load_scenario(&map, &dir.join(scen), k + 1, 0.5).unwrap();
            let r = cbs(&inst, &settings(Objective::Soc, 5_000));
            assert_eq!(proved(&r, Objective::Soc), Some(soc), "{scen} k={}", k + 1);
        }
    }
}

#[test]
fn every_switch_keeps_the_optimum() {
    let insts: Vec<Instance> = common::small_instances(40, 21)
        .into_iter()
        .filter(|i| i.num_agents() >= 3)
        .collect();
    let (mut compared, mut runs) = (0, 0);
    for objective in [Objective::Cost, Objective::Soc] {
        for inst in &insts {
            let base = proved(&cbs(inst, &settings(objective, 2_000)), objective);
            for (p, v) in [
                ("prioritize", "false"),
                ("bypass", "false"),
                ("heuristic", "none"),
                ("cat", "false"),
            ] {
                let mut s = settings(objective, 2_000);
                s.params.insert(p.into(), v.into());
                let r = cbs(inst, &s);
                runs += 1;
                if base.is_some() && r.status == Status::Solved && r.optimal {
                    assert_eq!(proved(&r, objective), base, "{} {p}={v}", inst.name());
                    compared += 1;
                }
            }
        }
    }
    // Small instances are proved with and without each switch: nearly every run compares.
    eprintln!("{compared} of {runs} runs compared");
    assert!(compared * 10 >= runs * 9, "{compared} of {runs}");
}

#[test]
fn rejects_unknown_heuristic() {
    let inst = common::small_instances(1, 1).remove(0);
    let mut s = settings(Objective::Cost, 100);
    s.params.insert("heuristic".into(), "wdg".into());
    let r = solve_by_name(&Problem::new(inst), "cbs", &s).unwrap();
    assert_eq!(r.status, Status::Error);
}

#[test]
fn proves_the_oracle_optimum_on_crowded_tiny_grids() {
    // 3 agents on 4×4 and 5×4 grids, 4 on 4×3: nearly every plan needs agents to give way.
    let (mut agreed, mut hard) = (0, 0);
    for seed in 0..45u64 {
        let (w, h, n) = [(4, 4, 3), (5, 4, 3), (4, 3, 4)][seed as usize % 3];
        let sep = if seed % 2 == 0 { 0.5 } else { 0.8 };
        let inst = common::random_instance(9_000 + seed, w, h, n, 0.1, sep);
        for objective in [Objective::Cost, Objective::Soc] {
            let want = oracle(&inst, objective);
            if check_agrees(&inst, objective, want) {
                agreed += 1;
                let lb = Problem::new(inst.clone()).lower_bound().unwrap();
                hard += usize::from(want.unwrap() > lb);
            }
        }
    }
    assert!(agreed >= 80 && hard >= 40, "{agreed} {hard}");
}

#[test]
fn a_swap_through_a_pocket() {
    // The oracle's hand-worked instance: . . . / @ . @ — agents swap the ends of the top row.
    let g = std::sync::Arc::new(marrt::Grid::new(3, 2, |x, y| y == 0 || x == 1));
    for (sep, cost, soc) in [(0.5, 7, 7), (0.8, 10, 10)] {
        let inst = Instance::from_coords(
            "pocket",
            g.clone(),
            &[([0, 0], [2, 0]), ([2, 0], [0, 0])],
            sep,
        )
        .unwrap();
        let r = cbs(&inst, &settings(Objective::Cost, 1_000));
        assert_eq!(proved(&r, Objective::Cost), Some(cost), "sep {sep}");
        let r = cbs(&inst, &settings(Objective::Soc, 1_000));
        assert_eq!(proved(&r, Objective::Soc), Some(soc), "sep {sep}");
    }
}

#[test]
fn stops_at_the_deadline_and_the_node_cap() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/movingai/room-32-32-4");
    let inst = marrt::load_scenario(
        &dir.join("room-32-32-4.map"),
        &dir.join("room-32-32-4-even-1.scen"),
        40,
        0.5,
    )
    .unwrap();
    // Far beyond what CBS proves in 100 ms (it proves k = 13 there, not 14).
    let mut s = settings(Objective::Soc, 100);
    s.max_nodes = None;
    let r = cbs(&inst, &s);
    assert!(!r.optimal && r.time_ms < 100.0 + 50.0, "{} ms", r.time_ms);
    let mut s = settings(Objective::Soc, 10_000);
    s.max_nodes = Some(40);
    let r = cbs(&inst, &s);
    assert!(!r.optimal && r.time_ms < 5_000.0);
    assert!(
        r.stats["ct_generated"].as_u64().unwrap() <= 42,
        "{:?}",
        r.stats
    );
    let mut s = settings(Objective::Soc, 10_000);
    s.max_iterations = Some(10);
    let r = cbs(&inst, &s);
    assert!(!r.optimal && r.stats["ct_expanded"].as_u64().unwrap() <= 10);
}

#[test]
fn proves_the_oracle_optimum_at_larger_separations() {
    // At 1.0 agents may not stand side by side or follow each other; at 1.5 not even
    // diagonally. The split and the conflict-avoidance table take their general paths here.
    let mut agreed = 0;
    for seed in 0..24u64 {
        let (w, h, n, sep) = [(5, 5, 2, 1.0), (6, 4, 3, 1.0), (6, 6, 2, 1.5)][seed as usize % 3];
        let inst = common::random_instance(7_100 + seed, w, h, n, 0.1, sep);
        for objective in [Objective::Cost, Objective::Soc] {
            agreed += usize::from(check_agrees(&inst, objective, oracle(&inst, objective)));
        }
    }
    assert!(agreed >= 30, "{agreed}");
}
