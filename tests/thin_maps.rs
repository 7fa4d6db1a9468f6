//! One-column and one-row maps through every registered solver.
//!
//! On a width-1 map the next cell id is the cell below, so a move decoded from the difference
//! of ids must test the width before `±1`. Every solver of the registry (including those
//! added later) must answer these correctly: a valid plan, `infeasible` only where the
//! brute-force oracle agrees, `timeout` otherwise — never an error.

mod common;

use std::sync::Arc;
use std::time::Duration;

use common::oracle::{OracleObjective, optimum};
use marrt::{Grid, Instance, Problem, Settings, Status, algorithms::REGISTRY, solve};

/// A straight corridor of `len` free cells, vertical (`column`) or horizontal.
fn corridor(len: u32, column: bool, agents: &[(i64, i64)], sep: f64) -> Instance {
    let (w, h) = if column { (1, len) } else { (len, 1) };
    let grid = Arc::new(Grid::new(w, h, |_, _| true));
    let at = |p: i64| if column { [0, p] } else { [p, 0] };
    let coords: Vec<([i64; 2], [i64; 2])> = agents.iter().map(|&(s, g)| (at(s), at(g))).collect();
    let name = format!("{}{len}-{agents:?}", if column { "col" } else { "row" });
    Instance::from_coords(name, grid, &coords, sep).unwrap()
}

fn instances() -> Vec<Instance> {
    let mut out = Vec::new();
    for column in [true, false] {
        out.push(corridor(3, column, &[(0, 2), (2, 0)], 0.5)); // a swap: no plan
        out.push(corridor(5, column, &[(0, 4)], 0.8));
        out.push(corridor(5, column, &[(4, 0)], 0.8));
        out.push(corridor(6, column, &[(1, 5), (0, 4)], 0.5)); // following, one behind
        out.push(corridor(6, column, &[(0, 2), (5, 3)], 0.8)); // meeting in the middle
        out.push(corridor(4, column, &[(3, 2), (0, 0)], 1.5));
    }
    out.push(corridor(1, true, &[(0, 0)], 0.8));
    out
}

#[test]
fn every_solver_answers_thin_maps_correctly() {
    let settings = Settings {
        time_limit: Duration::from_millis(150),
        threads: 1,
        ..Settings::default()
    };
    for inst in instances() {
        let best = optimum(&inst, OracleObjective::Cost, 100_000);
        let problem = Problem::new(inst.clone());
        for solver in REGISTRY {
            let r = solve(&problem, *solver, &settings);
            let who = format!("{} on {}", solver.name(), inst.name());
            // A solver may refuse a separation it is not meant for (lacam-retime from 1 on).
            let refuses = !solver
                .declaration()
                .capabilities
                .meant_for_separation(inst.separation());
            match r.status {
                Status::Error if refuses => continue,
                Status::Error => panic!("{who}: error {:?}", r.error),
                Status::Infeasible => assert_eq!(best, None, "{who}: claims infeasible"),
                Status::Solved => {
                    let opt = best.unwrap_or_else(|| panic!("{who}: solved an infeasible one"));
                    let cost = r.cost.unwrap();
                    assert!(cost >= opt, "{who}: cost {cost} below the optimum {opt}");
                    if r.optimal {
                        assert_eq!(cost, opt, "{who}: claims optimal");
                    }
                }
                Status::Timeout => {}
            }
            // One agent alone in a corridor is found by every solver at once.
            if inst.num_agents() == 1 {
                assert_eq!(r.status, Status::Solved, "{who}");
            }
        }
    }
}
