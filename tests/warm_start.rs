//! isMA-RRT*'s `warm_start=pp`: the first prioritized-planning plan is the tree's first branch,
//! so the run starts with that plan and only improves on it.

use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use marrt::generate::{SetSpec, paper_instance};
use marrt::{Objective, Problem, Settings, SolveContext, Status, solve_by_name};

#[test]
fn a_pp_warm_start_is_the_first_trace_point_and_is_only_improved() {
    let spec = SetSpec::paper(1, 3);
    for (size, agents) in [(10, 8), (30, 6), (50, 10)] {
        let problem = Problem::new(paper_instance(size, agents, 0, &spec).unwrap());
        let mut settings = Settings {
            time_limit: Duration::from_secs(5),
            max_iterations: Some(2000),
            ..Settings::default()
        };
        let ctx = SolveContext::new(&problem, &settings, Arc::new(AtomicBool::new(false)));
        let pp_cost = marrt::algorithms::pp::first_plan(&problem, &ctx, &settings)
            .map(|p| p.objective(Objective::Cost, &problem.instance().goals()));
        settings.params.insert("warm_start".into(), "pp".into());
        let r = solve_by_name(&problem, "ismarrt", &settings).unwrap();
        assert_eq!(r.status, Status::Solved, "{}", r.name);
        let by = r.stats["trace_by"].as_array().unwrap();
        assert_eq!(by[0], "pp", "{}: the first plan comes from pp", r.name);
        assert!(
            by[1..].iter().all(|t| t == ""),
            "{}: later plans come from the tree",
            r.name
        );
        assert_eq!(
            r.first_cost, pp_cost,
            "{}: pp's first plan, at pp's cost",
            r.name
        );
        assert!(r.cost <= r.first_cost);
    }
}

#[test]
fn warm_start_is_a_parameter_of_the_rrt_solvers_only() {
    let problem = Problem::new(paper_instance(10, 2, 0, &SetSpec::paper(1, 1)).unwrap());
    let mut settings = Settings::default();
    settings.params.insert("warm_start".into(), "pp".into());
    let r = solve_by_name(&problem, "pp", &settings).unwrap();
    assert_eq!(r.status, Status::Error);
    assert!(r.error.unwrap().contains("has no parameter `warm_start`"));
    settings
        .params
        .insert("warm_start".into(), "sideways".into());
    let r = solve_by_name(&problem, "ismarrt", &settings).unwrap();
    assert_eq!(r.status, Status::Error);
    assert!(r.error.unwrap().contains("warm_start"));
}
