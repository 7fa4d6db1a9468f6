//! `seq`: a trivial baseline that moves the agents one after another.
//!
//! If every agent waits at its start until all agents before it (in some
//! order) have reached their goals, and then follows one shortest path, at most one agent is
//! ever moving. The plan is then valid whenever no moving agent passes too close to a waiting
//! or parked one — true for starts and goals far enough from each others' paths, false in
//! general. Each plan is checked with [`crate::model::validate()`] before it is offered. The first
//! order tried is the instance's; with `-P orderings=N` up to `N − 1` further seeded random
//! orders are tried, keeping the cheapest valid plan. When none is valid, `seq` offers
//! nothing and the run ends as a timeout (it proves nothing either way).
//!
//! It is no competitor for MA-RRT\*: it exists so that front ends, benchmarks and tests have a
//! real, fast, deterministic solver, and as a floor every real solver must beat.

use crate::model::{Cell, Objective, Plan, Problem, validate};
use crate::rng::{below, rng_for};
use crate::solver::stats::SeqStats;
use crate::solver::{
    Algorithm, Capabilities, Declaration, Param, ParamKind, Settings, SolveContext, SolveError,
};

/// The sequential baseline (see the module docs).
pub struct Sequential;

const ORDERINGS: Param = Param {
    name: "orderings",
    default: "1",
    kind: ParamKind::at_least(1),
    help: "agent orders to try: the instance's, then seeded random ones",
};

impl Algorithm for Sequential {
    /// What `seq` is.
    const DECLARATION: Declaration = Declaration {
        name: "seq",
        description: "trivial baseline: agents move one after another along shortest paths (may \
                      find nothing)",
        capabilities: Capabilities {
            fast_first_plan: true,
            superseded_by: Some("pp"),
            ..Capabilities::DEFAULT
        },
        params: &[ORDERINGS],
        objectives: &[Objective::Cost, Objective::Soc],
    };

    fn solve(problem: &Problem, settings: &Settings, ctx: &SolveContext) -> Result<(), SolveError> {
        let orderings: u64 = ORDERINGS.read(settings)?;
        let limit = orderings.min(settings.max_iterations.unwrap_or(u64::MAX));
        let n = problem.num_agents();
        let grid = problem.grid();
        let mut shortest = Vec::with_capacity(n);
        for i in 0..n {
            match problem.distance(i).shortest_path(grid, problem.start(i)) {
                Some(p) => shortest.push(p),
                None => {
                    ctx.prove_infeasible();
                    return Ok(());
                }
            }
        }
        let mut order: Vec<usize> = (0..n).collect();
        let mut rejected = None;
        let mut tried = 0u64;
        while tried < limit && !ctx.should_stop() {
            if tried > 0 {
                // Fisher–Yates from a generator of (seed, attempt): attempt k's order is the
                // same on every machine, whatever else ran before.
                let mut rng = rng_for(settings.seed, &[tried]);
                order = (0..n).collect();
                for i in (1..n).rev() {
                    order.swap(i, below(&mut rng, i as u64 + 1) as usize);
                }
            }
            tried += 1;
            let plan = sequential_plan(problem, &shortest, &order);
            match validate(problem.instance(), &plan) {
                Ok(_) => {
                    ctx.offer(plan);
                }
                Err(e) => rejected = rejected.or(Some(e.to_string())),
            }
        }
        ctx.record(&SeqStats {
            orderings_tried: tried,
            seq_rejected: rejected.filter(|_| ctx.best_cost().is_none()),
        });
        Ok(())
    }
}

/// The plan in which the agents move in `order`, each waiting until the one before arrives.
fn sequential_plan(problem: &Problem, shortest: &[Vec<Cell>], order: &[usize]) -> Plan {
    let mut paths = vec![Vec::new(); order.len()];
    let mut depart = 0usize;
    for &i in order {
        let mut path = vec![problem.start(i); depart];
        path.extend_from_slice(&shortest[i]);
        depart = path.len() - 1;
        paths[i] = path;
    }
    Plan::new(paths)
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

    #[test]
    fn more_orderings_never_cost_more_and_stop_at_the_limit() {
        let grid = Arc::new(Grid::new(12, 12, |_, _| true));
        // Far apart, so every order is valid; the instance's order moves the shortest path
        // (7 steps) last, which costs 11 + 22 + 29 = 62, and putting it first saves 4 + 4.
        let coords = [([0, 0], [0, 11]), ([11, 0], [11, 11]), ([5, 2], [5, 9])];
        let inst = Instance::from_coords("x", grid, &coords, 0.5).unwrap();
        let p = Problem::new(inst);
        let mut s = Settings::default();
        let one = solve(&p, &Sequential, &s);
        s.params.insert("orderings".into(), "50".into());
        s.max_iterations = Some(20);
        let many = solve(&p, &Sequential, &s);
        assert_eq!(many.stats["orderings_tried"], 20);
        assert_eq!(one.stats["orderings_tried"], 1);
        assert_eq!((one.status, many.status), (Status::Solved, Status::Solved));
        assert_eq!(one.cost, Some(62));
        assert!(many.cost < one.cost, "{:?} >= {:?}", many.cost, one.cost);
    }
}
