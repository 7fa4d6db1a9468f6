//! The oracle itself, checked on instances whose optimum is known by hand.

mod common;

use std::sync::Arc;

use common::oracle::{OracleObjective, optimum};
use marrt::{Grid, Instance, Problem};

fn corridor_swap(sep: f64) -> Instance {
    // Two agents swap ends of a corridor with one side pocket:
    //   . . .
    //   @ . @
    let g = Arc::new(Grid::new(3, 2, |x, y| y == 0 || x == 1));
    Instance::from_coords("swap", g, &[([0, 0], [2, 0]), ([2, 0], [0, 0])], sep).unwrap()
}

#[test]
fn single_agents_cost_their_distance() {
    for inst in common::small_instances(30, 11)
        .into_iter()
        .filter(|i| i.num_agents() == 1)
    {
        let p = Problem::new(inst.clone());
        assert_eq!(
            optimum(&inst, OracleObjective::Cost, 100_000),
            p.lower_bound(),
            "{}",
            inst.name()
        );
    }
}

#[test]
fn a_swap_through_a_pocket_costs_what_it_must() {
    // Worked by hand. At 0.5, agent 1 ducks into the pocket while agent 0 waits one step, then
    // each agent's right-angle turn past the other is allowed (closest approach 0.707):
    // agent 0 pays 1 + 2, agent 1 pays 2 + 2, total 7.
    assert_eq!(
        optimum(&corridor_swap(0.5), OracleObjective::Cost, 100_000),
        Some(7)
    );
    // At 0.8 those right-angle passes are forbidden: agent 0 waits twice (2 + 2) and agent 1
    // waits twice in the pocket (2 + 2 + 2), total 10.
    assert_eq!(
        optimum(&corridor_swap(0.8), OracleObjective::Cost, 100_000),
        Some(10)
    );
    // Sum of arrival times for the 0.8 plan: agent 0 arrives at 4, agent 1 at 6.
    assert_eq!(
        optimum(&corridor_swap(0.8), OracleObjective::Soc, 100_000),
        Some(10)
    );
}

#[test]
fn impossible_swap_is_infeasible() {
    let g = Arc::new(Grid::new(2, 1, |_, _| true));
    let inst =
        Instance::from_coords("line", g, &[([0, 0], [1, 0]), ([1, 0], [0, 0])], 0.5).unwrap();
    assert_eq!(optimum(&inst, OracleObjective::Cost, 1000), None);
    assert_eq!(optimum(&inst, OracleObjective::Soc, 1000), None);
}
