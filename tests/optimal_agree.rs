//! The optimal solvers agree: CBS proves the same optimal cost as JA on the small instances
//! JA and OA are tested on, and never claims a plan where JA proves there is none.

mod common;

use std::time::Duration;

use marrt::{Problem, Settings, Status, solve_by_name};

#[test]
fn cbs_proves_the_optimum_that_ja_proves() {
    let (mut agreed, mut infeasible) = (0, 0);
    for inst in common::small_instances(240, 7) {
        let p = Problem::new(inst);
        let s = |ms| Settings {
            time_limit: Duration::from_millis(ms),
            max_nodes: Some(2_000_000),
            ..Settings::default()
        };
        // The node cap bounds the work; the wall-clock limit is only a backstop, so a loaded
        // machine makes these solves slower, never their answers different.
        let ja = solve_by_name(&p, "ja", &s(60_000)).unwrap();
        match ja.status {
            Status::Solved => {
                assert!(ja.optimal, "{}", ja.name);
                let cbs = solve_by_name(&p, "cbs", &s(60_000)).unwrap();
                assert_eq!(cbs.status, Status::Solved, "{}: {:?}", cbs.name, cbs.error);
                assert!(cbs.optimal, "{}: cbs did not prove optimality", cbs.name);
                assert_eq!(cbs.cost, ja.cost, "{}: cbs and ja disagree", cbs.name);
                agreed += 1;
            }
            Status::Infeasible => {
                // CBS cannot prove infeasibility in general; it must not find a plan.
                let cbs = solve_by_name(&p, "cbs", &s(30)).unwrap();
                assert_ne!(
                    cbs.status,
                    Status::Solved,
                    "{}: cbs found a plan ja proved impossible",
                    cbs.name
                );
                infeasible += 1;
            }
            s => panic!("{}: ja ended {s:?}", ja.name),
        }
    }
    assert!(
        agreed >= 200,
        "only {agreed} instances compared ({infeasible} infeasible)"
    );
}
