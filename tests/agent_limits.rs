//! The joint-state searches hold at most 255 agents in one group: a larger team is an
//! unsupported input, reported as an error naming the limit, never a caught assert. (A group
//! that large inside ID or OA would need a team that large, which is refused the same way.)

use std::sync::Arc;
use std::time::Duration;

use marrt::{Grid, Instance, Problem, Settings, Status, solve_by_name};

/// `n` agents in a 32-wide block, each starting on its goal (so a search that accepts the
/// team finds its plan at the first state it takes).
fn resting_team(n: usize) -> Instance {
    let g = Arc::new(Grid::new(32, 16, |_, _| true));
    let agents: Vec<([i64; 2], [i64; 2])> = (0..n)
        .map(|i| {
            let c = [(i % 32) as i64, (i / 32) as i64];
            (c, c)
        })
        .collect();
    Instance::from_coords("team", g, &agents, 0.5).unwrap()
}

fn settings() -> Settings {
    Settings {
        time_limit: Duration::from_secs(5),
        ..Settings::default()
    }
}

#[test]
fn joint_searches_take_255_agents_and_refuse_256() {
    for algo in ["ja", "od", "odid", "oa"] {
        let r = solve_by_name(&Problem::new(resting_team(255)), algo, &settings()).unwrap();
        assert_eq!(r.status, Status::Solved, "{algo}: {:?}", r.error);
        assert_eq!(r.cost, Some(0), "{algo}");
        assert!(r.optimal, "{algo}");
        let r = solve_by_name(&Problem::new(resting_team(256)), algo, &settings()).unwrap();
        assert_eq!(r.status, Status::Error, "{algo}");
        let e = r.error.unwrap_or_default();
        assert!(e.contains("255") && !e.contains("internal"), "{algo}: {e}");
    }
}
