//! The limits of the optimal baselines: deadline, node cap, expansion budget.

use std::path::Path;
use std::time::Duration;

use marrt::{Problem, Settings, Status, load_scenario, solve_by_name};

fn hard_problem() -> Problem {
    // Eight agents at separation 0.8 on a room map: far beyond JA within milliseconds.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/movingai/random-32-32-20");
    let inst = load_scenario(
        &dir.join("random-32-32-20.map"),
        &dir.join("random-32-32-20-random-1.scen"),
        8,
        0.8,
    )
    .unwrap();
    Problem::new(inst)
}

#[test]
fn the_deadline_ends_the_search_as_a_timeout() {
    let problem = hard_problem();
    for (algo, ms) in [("ja", 60), ("od", 60)] {
        let settings = Settings {
            time_limit: Duration::from_millis(ms),
            ..Settings::default()
        };
        let r = solve_by_name(&problem, algo, &settings).unwrap();
        assert_eq!(r.status, Status::Timeout, "{algo}");
        // The solvers aim at < 10 ms; the slack is for a loaded CI machine.
        assert!(r.time_ms < ms as f64 + 40.0, "{algo}: {} ms", r.time_ms);
        assert!(r.stats["expansions"].as_u64().unwrap() > 0);
    }
}

#[test]
fn the_node_cap_ends_the_search_and_is_reported() {
    let problem = hard_problem();
    for algo in ["ja", "od"] {
        let settings = Settings {
            max_nodes: Some(5_000),
            ..Settings::default()
        };
        let r = solve_by_name(&problem, algo, &settings).unwrap();
        assert_eq!(r.status, Status::Timeout, "{algo}");
        assert_eq!(r.stats["stopped_by"], "max_nodes", "{algo}");
        // A JA expansion stops inside itself at the cap.
        assert!(
            r.stats["max_stored_states"].as_u64().unwrap() <= 5_000 + 5,
            "{algo}"
        );
    }
}

#[test]
fn the_expansion_budget_is_respected() {
    let problem = hard_problem();
    for algo in ["ja", "od", "odid", "oa"] {
        let settings = Settings {
            max_iterations: Some(3),
            ..Settings::default()
        };
        let r = solve_by_name(&problem, algo, &settings).unwrap();
        assert_eq!(r.status, Status::Timeout, "{algo}");
        assert!(r.stats["expansions"].as_u64().unwrap() <= 4, "{algo}");
    }
}

#[test]
fn oa_reports_a_first_plan_fast_then_the_optimum() {
    let problem = hard_problem();
    let settings = Settings {
        time_limit: Duration::from_secs(5),
        ..Settings::default()
    };
    let oa = solve_by_name(&problem, "oa", &settings).unwrap();
    let odid = solve_by_name(&problem, "odid", &settings).unwrap();
    assert_eq!(oa.status, Status::Solved);
    assert!(oa.optimal && odid.optimal);
    assert_eq!(oa.cost, odid.cost);
    assert!(oa.first_cost.unwrap() >= oa.cost.unwrap());
    assert!(oa.first_solution_ms.unwrap() <= oa.best_solution_ms.unwrap());
}
