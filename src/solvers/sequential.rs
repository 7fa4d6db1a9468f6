//! `seq`: a trivial baseline that moves the agents one after another.
//!
//! The one idea: if every agent waits at its start until all agents before it (in instance
//! order) have reached their goals, and then follows one shortest path, at most one agent is
//! ever moving. The plan is then valid whenever no moving agent passes too close to a waiting
//! or parked one — true for starts and goals far enough from each others' paths, false in
//! general. The plan is checked with [`crate::validate`] before it is offered; when it fails,
//! `seq` offers nothing and the run ends as a timeout (it proves nothing either way).
//!
//! It is no competitor for MA-RRT\*: it exists so that front ends, benchmarks and tests have a
//! real, instant, deterministic solver, and as a floor every real solver must beat.

use crate::model::{Cell, Plan, Problem, validate};
use crate::solver::{Objective, Run, Settings, SolveError, Solver};

/// The sequential baseline (see the module docs).
pub struct Sequential;

impl Solver for Sequential {
    fn name(&self) -> &'static str {
        "seq"
    }

    fn description(&self) -> &'static str {
        "trivial baseline: agents move one after another along shortest paths (may find nothing)"
    }

    fn objectives(&self) -> &'static [Objective] {
        &[Objective::Cost, Objective::Soc]
    }

    fn solve(&self, problem: &Problem, _settings: &Settings, run: &Run) -> Result<(), SolveError> {
        let grid = problem.grid();
        let mut paths: Vec<Vec<Cell>> = Vec::with_capacity(problem.num_agents());
        let mut depart = 0usize;
        for i in 0..problem.num_agents() {
            if run.should_stop() {
                return Ok(());
            }
            let Some(shortest) = problem.distance(i).shortest_path(grid, problem.start(i)) else {
                run.prove_infeasible();
                return Ok(());
            };
            let mut path = vec![problem.start(i); depart];
            path.extend_from_slice(&shortest);
            depart = path.len() - 1;
            paths.push(path);
        }
        let plan = Plan::new(paths);
        match validate(problem.instance(), &plan) {
            Ok(_) => {
                run.offer(plan);
            }
            Err(e) => run.set_stat("seq_rejected", e.to_string()),
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::{Grid, Instance, Status, solve};

    #[test]
    fn solves_apart_and_declines_a_swap() {
        let grid = Arc::new(Grid::new(9, 9, |_, _| true));
        let apart = Instance::from_coords(
            "apart",
            grid.clone(),
            &[([0, 0], [0, 8]), ([8, 0], [8, 8])],
            0.8,
        )
        .unwrap();
        let r = solve(&Problem::new(apart), &Sequential, &Settings::default());
        assert_eq!(r.status, Status::Solved);
        // The second agent waits 8 s at its start, then walks 8 steps.
        assert_eq!((r.cost, r.makespan), (Some(24), Some(16)));
        let swap = Instance::from_coords("swap", grid, &[([0, 0], [8, 0]), ([8, 0], [0, 0])], 0.8)
            .unwrap();
        let r = solve(&Problem::new(swap), &Sequential, &Settings::default());
        assert_eq!(r.status, Status::Timeout);
        assert!(r.stats.contains_key("seq_rejected"));
    }
}
