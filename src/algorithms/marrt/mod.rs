//! MA-RRT\* and isMA-RRT\* (Čáp et al., AAMAS 2013): RRT\* in the joint state space.
//!
//! After OMPL's planner architecture, the algorithm is the composition of small, separately
//! testable parts — a [`sampler`] (uniform or around the agents' own paths, informed by the
//! incumbent), a flat-array [`tree`], a neighbour [`index`] that answers exactly like a linear
//! scan, the greedy [`steer`]ing that both extends and connects, the [`planner`] loop that
//! strings them into sample → nearest → extend → choose-parent → rewire, and the
//! [`shortcut`] step that shortens each new best plan. This module adds what is around one
//! run: parsing the [`config`], warm starts, and [`restarts`] spread over threads.
//!
//! ## Pruning, informed sampling and shortcuts
//! Once a plan of cost `c` exists, three additions to the paper's algorithm use it, all
//! through admissible bounds — each agent needs at least its BFS distance from its start to
//! come to a cell and its BFS distance to its goal to go on from it:
//! - `prune`: a new vertex whose bound cannot beat `c` is not added ([`planner`]);
//! - `informed`: uniform samples are drawn only from joint states whose bound beats `c`
//!   (Gammell et al.'s informed RRT\* on the grid, [`sampler`]);
//! - `shortcut`: each new best plan is shortened agent by agent, the others fixed, and
//!   grafted back into the tree as a branch, so the search goes on from it ([`shortcut`];
//!   reported apart in `stats.shortcuts`, `shortcut_gain`, `shortcut_ms`).
//!
//! Asymptotic optimality is RRT\*'s argument, and none of the three touches it: how a
//! vertex's near set is formed, its parent chosen and its neighbours rewired is unchanged;
//! pruning and informed sampling only skip states that cannot lie on a cheaper plan, and a
//! grafted shortcut only adds vertices and edges (as `goal_connect` does, see [`planner`]).
//!
//! ## Restarts and threads
//! `settings.restarts` independent trees, restart `r` seeded with `rng_for(seed, &[r])`, are
//! spread over `min(restarts, threads)` workers: worker `w` owns restarts `w, w + W, …` and
//! runs them in turn, [`BATCH`] iterations at a time, building each restart's tree just before
//! its first batch. Worker 0 is the calling thread, the others scoped threads spawned for the
//! solve (no pool to build) — with live sharing (below) only after worker 0's first batch, so
//! an instance solved by then never pays for a thread and a hard one starts at once, and at
//! the lowest priority ([`restarts::spare_cpu_only`]), so that on a loaded machine they take
//! no CPU from worker 0; `threads = 0` means the caller's rayon pool, which is what a batch
//! front end that already runs instances in parallel wants — no oversubscription.
//!
//! How restarts share the incumbent decides whether the thread count matters:
//! - **With an iteration cap** (`settings.max_iterations`) and more than one restart, they
//!   share it at the batch boundaries only: every restart prunes against the best cost when
//!   its batch began, and at the boundary their plans are offered in restart order. The result
//!   is then the same plan for any `threads`, unless the deadline ends the run first (then how
//!   far each restart got depends on timing). `threads = 0` runs these on one worker.
//!   `stats.sharing` says `"batch"`.
//! - **Without a cap** (time-limited runs, never reproducible), each plan is offered the moment
//!   it is found and every restart reads the run's best cost each iteration: no restart waits
//!   for another. `stats.sharing` says `"live"`.
//!
//! `settings.max_iterations` and `settings.max_nodes` bound each restart (each tree), not
//! their sum. Within a restart, a tree that has found nothing after `reseed_after`
//! iterations is replaced by a fresh one (budget doubling each time; see [`planner`]).

pub mod config;
pub mod index;
pub mod planner;
pub mod restarts;
pub mod sampler;
pub mod shortcut;
pub mod steer;
pub mod tree;

use std::time::Instant;

use rayon::prelude::*;

use crate::model::{Objective, Plan, Problem, validate};
use crate::solver::{
    Algorithm, Capabilities, Declaration, Incumbent, Settings, SolveContext, SolveError,
};

use crate::solver::stats::{RrtRunStats, RrtStats};
pub use config::Sampling;
use config::{RrtConfig, WarmStart};
use planner::{RrtStar, Sharing};
use restarts::{Rounds, spare_cpu_only};
use sampler::Sampler;

/// Iterations a restart runs between two batch boundaries: where a worker switches to its next
/// restart and, with an iteration cap, where restarts share their plans.
pub const BATCH: u64 = 256;

/// MA-RRT\*: uniform sampling.
pub struct Marrt;

impl Algorithm for Marrt {
    /// What `marrt` is; `ismarrt`'s declaration is this one with its own name, parameters and
    /// agent counts.
    const DECLARATION: Declaration = Declaration {
        name: "marrt",
        description: "MA-RRT*: anytime RRT* in the joint state space with uniform sampling",
        capabilities: Capabilities {
            anytime: true,
            incumbent: Incumbent::WarmStarts(&[("warm_start", "incumbent")]),
            meant_for: (1, 10),
            superseded_by: Some("ismarrt"),
            ..Capabilities::DEFAULT
        },
        params: &config::MARRT_PARAMS,
        objectives: &[Objective::Cost],
    };

    fn solve(problem: &Problem, settings: &Settings, ctx: &SolveContext) -> Result<(), SolveError> {
        solve_from(problem, settings, ctx, Sampling::Uniform, None)
    }
}

/// Runs MA-RRT\* (`Uniform`) or isMA-RRT\* (`Informed`) into `ctx`. With `initial`, that plan
/// becomes every restart's first branch (whatever `warm_start` says); without it,
/// `warm_start = incumbent` uses the run's plan at the start, if any. The plan must solve the
/// problem (it is validated; an invalid one is an error).
pub fn solve_from(
    problem: &Problem,
    settings: &Settings,
    ctx: &SolveContext,
    sampling: Sampling,
    initial: Option<&Plan>,
) -> Result<(), SolveError> {
    let cfg = RrtConfig::from_settings(problem, settings, sampling)?;
    ctx.record(&cfg.to_stats());
    let incumbent = match (initial, cfg.warm_start) {
        (None, WarmStart::Incumbent) => ctx.best_plan(),
        (None, WarmStart::Pp) => {
            // The pp plan is a solution found within this solve: it is traced like any other.
            let plan = crate::algorithms::pp::first_plan(problem, ctx, settings);
            if let Some(p) = &plan {
                ctx.offer_tagged(p.clone(), "pp");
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
    }
    let sampler = Sampler::new(problem, &cfg);
    let restarts = settings.restarts.max(1);
    let batched = restarts > 1 && settings.max_iterations.is_some();
    let workers = match settings.threads {
        0 if batched => 1,
        0 => rayon::current_num_threads(),
        t => t,
    }
    .min(restarts)
    .max(1);
    let hashed = cfg.hashed_index(problem.num_agents());
    let rounds = Rounds::new(restarts);
    let start = Instant::now();
    let worker = |w: usize, after_first_pass: &mut dyn FnMut()| -> RrtStats {
        // A restart's planner is built just before its first batch, so a worker's later
        // restarts cost nothing (allocation, page faults) before its first one has had its go.
        let mut mine: Vec<(usize, Option<RrtStar>)> =
            (w..restarts).step_by(workers).map(|r| (r, None)).collect();
        let mut bound = ctx.best_cost().unwrap_or(u64::MAX);
        let mut deposits = Vec::new();
        let mut first_pass = true;
        'passes: while mine
            .iter()
            .any(|(_, p)| p.as_ref().is_none_or(|p| !p.done()))
        {
            for (r, slot) in mine.iter_mut() {
                if !batched && ctx.should_stop() {
                    break 'passes;
                }
                let p = slot.get_or_insert_with(|| {
                    RrtStar::new(
                        problem,
                        &cfg,
                        &sampler,
                        ctx,
                        settings.seed,
                        *r as u64,
                        settings.max_iterations,
                        settings.max_nodes,
                        initial,
                    )
                });
                if p.done() {
                    continue;
                }
                if batched {
                    let mut share = Sharing::Batch { bound, found: None };
                    p.batch(BATCH, &mut share);
                    if let Sharing::Batch { found, .. } = share {
                        deposits.push((*r, found, p.done()));
                    }
                } else {
                    p.batch(BATCH, &mut Sharing::Live(ctx));
                }
            }
            if first_pass {
                first_pass = false;
                after_first_pass();
            }
            if batched {
                bound = rounds.end_round(ctx, &mut deposits);
            }
        }
        let mut total = RrtStats::default();
        for p in mine.iter().filter_map(|(_, p)| p.as_ref()) {
            total.add(&p.counters);
        }
        total
    };
    let results: Vec<RrtStats> = if workers == 1 {
        vec![worker(0, &mut || {})]
    } else if settings.threads == 0 {
        (0..workers)
            .into_par_iter()
            .map(|w| worker(w, &mut || {}))
            .collect()
    } else {
        // Live sharing spawns the other workers only after the calling thread's first batch:
        // an easy instance is solved (or proved) by then and pays for no thread at all, and a
        // hard one starts its first tree without waiting for the spawns; the helpers run on
        // spare CPU only (see `spare_cpu_only`). Batch sharing needs every worker at the first
        // boundary, so it spawns them first, at normal priority.
        std::thread::scope(|s| {
            let worker = &worker;
            let mut others = Vec::new();
            let mut spawn = |helpers_yield: bool| {
                if !ctx.should_stop() {
                    for w in 1..workers {
                        others.push(s.spawn(move || {
                            if helpers_yield {
                                spare_cpu_only();
                            }
                            worker(w, &mut || {})
                        }));
                    }
                }
            };
            let mut v = if batched {
                spawn(false);
                vec![worker(0, &mut || {})]
            } else {
                vec![worker(0, &mut || spawn(true))]
            };
            for h in others {
                v.push(h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)));
            }
            v
        })
    };
    // Summed from the counters of a restart that has not run, so that the shortcut's
    // counts are there (zero) even when none ran.
    let mut total = RrtStats::new(cfg.shortcut);
    for c in &results {
        total.add(c);
    }
    let secs = start.elapsed().as_secs_f64();
    ctx.record(&RrtRunStats {
        warm_start_cost: initial.map(|plan| ctx.objective_of(plan)),
        threads: workers,
        sharing: if batched { "batch" } else { "live" },
        index_used: if hashed { "hash" } else { "linear" },
        shortcut_ms: cfg
            .shortcut
            .then(|| crate::units::round_ms(total.shortcut_us as f64 / 1e3)),
        iterations_per_s: (secs > 0.0).then(|| (total.iterations as f64 / secs).round() as u64),
    });
    ctx.record(&total);
    Ok(())
}
