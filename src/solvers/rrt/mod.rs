//! MA-RRT\* and isMA-RRT\* (Čáp et al., AAMAS 2013): RRT\* in the joint state space.
//!
//! The one idea, after OMPL's planner architecture: the algorithm is the composition of
//! small, separately testable parts — a [`sampler`] (uniform or informed), a flat-array
//! [`tree`], a neighbour [`index`] that answers exactly like a linear scan, the greedy
//! [`steer`]ing that both extends and connects, and the [`planner`] loop that strings them
//! into sample → nearest → extend → choose-parent → rewire. This module adds what is around
//! one run: parsing the [`config`], warm starts, and parallel restarts that share the one
//! [`Run`] (its best cost is an atomic every restart prunes against).
//!
//! ## Restarts and threads
//! `settings.restarts` independent runs, restart `r` seeded with `rng_for(seed, &[r])`, are
//! spread over `min(restarts, threads)` workers; a worker with several restarts gives each an
//! equal share of the time left. `threads = 1` runs them in order on the calling thread (so
//! a solve is a pure function of instance, settings and seed when `max_iterations` ends it);
//! `threads = T > 1` builds a local rayon pool of exactly `T` threads, so the count asked for
//! is the count used whatever pool the caller runs in; `threads = 0` uses the caller's rayon
//! pool (all cores by default), which is what a batch front end that already runs instances
//! in parallel wants — no oversubscription. (Building a local pool costs a few tenths of a
//! millisecond, visible in first-solution times of easy instances.)
//!
//! `settings.max_iterations` and `settings.max_nodes` bound each restart (each tree), not
//! their sum. Within a restart, a tree that has found nothing after `reseed_after`
//! iterations is replaced by a fresh one (budget doubling each time; see [`planner`]).

pub mod config;
pub mod index;
pub mod planner;
pub mod sampler;
pub mod steer;
pub mod tree;

use std::time::Instant;

use rayon::prelude::*;

use crate::model::{Plan, Problem, validate};
use crate::solver::{Param, Run, Settings, SolveError, Solver};

use config::{Config, Sampling, WarmStart};
use planner::{Counters, Planner};
use sampler::Sampler;

/// MA-RRT\*: uniform sampling.
pub struct Marrt;

/// isMA-RRT\*: informed sampling around the agents' own optimal paths.
pub struct IsMarrt;

impl Solver for Marrt {
    fn name(&self) -> &'static str {
        "marrt"
    }

    fn description(&self) -> &'static str {
        "MA-RRT*: anytime RRT* in the joint state space with uniform sampling"
    }

    fn capabilities(&self) -> crate::solver::Capabilities {
        crate::solver::Capabilities {
            anytime: true,
            incumbent: crate::solver::Incumbent::WarmStarts(&[("warm_start", "incumbent")]),
            meant_for: (1, 10),
            superseded_by: Some("ismarrt"),
            ..crate::solver::Capabilities::DEFAULT
        }
    }

    fn params(&self) -> &'static [Param] {
        config::PARAMS
    }

    fn solve(&self, problem: &Problem, settings: &Settings, run: &Run) -> Result<(), SolveError> {
        solve_from(problem, settings, run, Sampling::Uniform, None)
    }
}

impl Solver for IsMarrt {
    fn name(&self) -> &'static str {
        "ismarrt"
    }

    fn description(&self) -> &'static str {
        "isMA-RRT*: MA-RRT* sampling around each agent's optimal single-agent path"
    }

    fn capabilities(&self) -> crate::solver::Capabilities {
        crate::solver::Capabilities {
            anytime: true,
            incumbent: crate::solver::Incumbent::WarmStarts(&[("warm_start", "incumbent")]),
            meant_for: (1, 16),
            ..crate::solver::Capabilities::DEFAULT
        }
    }

    fn params(&self) -> &'static [Param] {
        config::PARAMS
    }

    fn solve(&self, problem: &Problem, settings: &Settings, run: &Run) -> Result<(), SolveError> {
        solve_from(problem, settings, run, Sampling::Informed, None)
    }
}

/// Runs MA-RRT\* (`Uniform`) or isMA-RRT\* (`Informed`) into `run`. With `initial`, that plan
/// becomes every restart's first branch (whatever `warm_start` says); without it,
/// `warm_start = incumbent` uses the run's plan at the start, if any. The plan must solve the
/// problem (it is validated; an invalid one is an error).
pub fn solve_from(
    problem: &Problem,
    settings: &Settings,
    run: &Run,
    sampling: Sampling,
    initial: Option<&Plan>,
) -> Result<(), SolveError> {
    let cfg = Config::from_settings(problem, settings, sampling)?;
    for (k, v) in cfg.to_stats() {
        run.set_stat(&k, v);
    }
    let incumbent = match (initial, cfg.warm_start) {
        (None, WarmStart::Incumbent) => run.best_plan(),
        (None, WarmStart::Pp) => {
            // The pp plan is a solution found within this solve: it is traced like any other.
            let plan = crate::solvers::pp::first_plan(problem, run, settings);
            if let Some(p) = &plan {
                run.offer_tagged(p.clone(), "pp");
            }
            plan
        }
        _ => None,
    };
    let initial = initial.or(incumbent.as_ref());
    if let Some(plan) = initial {
        validate(problem.instance(), plan).map_err(|e| {
            SolveError::Settings(format!("the warm-start plan is not a solution: {e}"))
        })?;
        run.set_stat("warm_start_cost", run.objective_of(plan));
    }
    let sampler = Sampler::new(problem, &cfg);
    let restarts = settings.restarts.max(1);
    let threads = match settings.threads {
        0 => rayon::current_num_threads(),
        t => t,
    };
    let workers = restarts.min(threads).max(1);
    run.set_stat("threads", workers);
    let hashed = cfg.hashed_index(problem.num_agents());
    run.set_stat("index_used", if hashed { "hash" } else { "linear" });
    let start = Instant::now();
    let worker = |w: usize| -> Counters {
        let mut planner = Planner::new(problem, &cfg, &sampler);
        let mine: Vec<usize> = (w..restarts).step_by(workers).collect();
        let mut total = Counters::default();
        for (j, &r) in mine.iter().enumerate() {
            if run.should_stop() {
                break;
            }
            // Equal shares of the time left to this worker's remaining restarts.
            let left = run.deadline().saturating_duration_since(Instant::now());
            let deadline = Instant::now() + left / (mine.len() - j) as u32;
            let c = planner.run(settings, run, r as u64, deadline, initial);
            add(&mut total, &c);
        }
        total
    };
    let results: Vec<Counters> = if workers == 1 {
        vec![worker(0)]
    } else if settings.threads == 0 {
        (0..workers).into_par_iter().map(worker).collect()
    } else {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(workers)
            .build()
            .map_err(|e| SolveError::Internal(format!("cannot build the thread pool: {e}")))?;
        pool.install(|| (0..workers).into_par_iter().map(worker).collect())
    };
    let mut total = Counters::default();
    for c in &results {
        add(&mut total, c);
    }
    run.set_stat("iterations", total.iterations);
    run.set_stat("tree_vertices", total.tree_vertices);
    run.set_stat("failed_extensions", total.failed_extensions);
    run.set_stat("duplicates", total.duplicates);
    run.set_stat("pruned", total.pruned);
    run.set_stat("connections", total.connections);
    run.set_stat("rewires", total.rewires);
    run.set_stat("reseeds", total.reseeds);
    run.set_stat("tree_bytes", total.tree_bytes);
    if total.node_cap {
        run.set_stat("node_cap_reached", true);
    }
    let secs = start.elapsed().as_secs_f64();
    if secs > 0.0 {
        run.set_stat(
            "iterations_per_s",
            (total.iterations as f64 / secs).round() as u64,
        );
    }
    Ok(())
}

fn add(total: &mut Counters, c: &Counters) {
    total.iterations += c.iterations;
    total.tree_vertices += c.tree_vertices;
    total.failed_extensions += c.failed_extensions;
    total.duplicates += c.duplicates;
    total.pruned += c.pruned;
    total.connections += c.connections;
    total.rewires += c.rewires;
    total.reseeds += c.reseeds;
    total.tree_bytes = total.tree_bytes.max(c.tree_bytes);
    total.node_cap |= c.node_cap;
}
