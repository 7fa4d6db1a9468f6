//! Large neighbourhood search (`lns`): anytime improvement of a first plan by replanning a few
//! agents at a time against everyone else — what turns a quick plan into a good one at scale.
//!
//! After Li et al., *Anytime Multi-Agent Path Finding via Large Neighborhood Search* (IJCAI
//! 2021). A warm start gives the first plan: pp's first plan by default, or the first plan of
//! any registered solver named by `warm_start` (`lacam`, say), or the run's incumbent when
//! the run already holds one (as a portfolio member). Then, until the run stops, each
//! iteration picks a neighbourhood of `size` agents ([`neighbourhood`]: random, around a
//! delayed agent, or around an intersection, chosen adaptively), replans them one by one in a
//! random order with the space-time planner in SIPP mode against the paths of all the others,
//! and keeps the new paths when the plan's objective is lower ([`worker`]). Every plan it
//! offers is valid by construction: SIPP honours the separation rule against every reserved
//! path, an agent's rest on its goal included (see [`crate::model::separation`]).
//!
//! **Never worse than its warm start.** The warm start's plan is offered to the run first,
//! and LNS only ever offers cheaper ones. The warm start decides whether there is anything to
//! improve: pp fails on large dense instances (no order works), so at scale use
//! `warm_start=lacam` (the first plan of LaCAM\*, run with `anytime=false`).
//!
//! **Parallel.** With `threads > 1` each thread runs its own copy of the plan with its own
//! random stream (and its own share of the agents as agent-based centres), in rounds of
//! `sync_work` units of work (SIPP expansions plus path cells moved, [`Worker::work`]): a
//! round ends at the first iteration boundary past the next multiple of `sync_work`. At the
//! end of its round `r` a thread replays on its plan, in thread order, the changes every other
//! thread accepted in its round `r − 1` ([`board`]) — each change whose paths all still fit,
//! kept when cheaper than the plan's paths of those agents — and posts its own. Rounds by
//! work rather than by iterations keep the threads level, as one iteration may cost a hundred
//! times another (two agents against thirty-two); taking the round before the last lets them
//! drift a round apart without waiting, so one slow repair does not stall the others. What a
//! thread takes is fixed by the rounds, not by timing: with an iteration cap
//! (`max_iterations`, counted per thread) the result depends only on the instance, the
//! settings and the seed. Thread 0 offers its plan after each round; at the end the cheapest
//! thread's plan is offered.
//!
//! A replayed path that no longer fits is replanned in the replaying thread's plan, so left
//! alone the threads' plans drift apart round by round and ever fewer of the paths they
//! exchange fit. So every `resync` rounds (8 by default) each thread posts a snapshot of its
//! plan with its changes, and one round later every thread whose plan is dearer than the
//! cheapest snapshot takes that plan (moving only the paths that differ) and replays onto
//! it what the snapshot lacks, the round's changes of every other thread and its own since
//! ([`LnsConfig::catch_up`]). `stats.lns_catch_up_work` is the work all this took,
//! `lns_adopted` how often a thread took another's plan.

mod board;
pub mod neighbourhood;
pub mod size;
mod warm;
pub mod worker;

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Barrier};
use std::time::{Duration, Instant};

use crate::model::{Objective, Plan, Problem, validate};
use crate::rng::rng_for;
use crate::solver::stats::LnsStats;
use crate::solver::{
    Algorithm, Capabilities, Declaration, Incumbent, Param, ParamKind, Settings, SolveContext,
    SolveError, StopCheck,
};

use board::{Board, Post, Round, Snapshot};
pub use neighbourhood::Kind;
use neighbourhood::Picker;
pub use size::Size;
use size::Sizer;
use warm::warm_start;
use worker::{Step, Worker};

/// Large neighbourhood search, warm-started, parallel over threads.
pub struct Lns;

/// The solver whose first plan LNS improves.
const WARM_START: Param = Param {
    name: "warm_start",
    default: "pp",
    kind: ParamKind::Checked {
        accepts: "a registered algorithm but `lns`",
        check: warm::check_name,
    },
    help: "the registered solver whose first plan LNS starts from (`pp`, `lacam`, …); the \
           run's incumbent, when there is one, takes precedence",
};

/// How neighbourhoods are chosen.
const NEIGHBOURHOOD: Param = Param {
    name: "neighbourhood",
    default: "adaptive",
    kind: ParamKind::Choice(&Kind::NAMES),
    help: "destroy heuristic: `random`, `agent` (a delayed agent and those blocking it), \
           `map` (agents around an intersection) or `adaptive` (weighted by past gains)",
};

/// Agents per neighbourhood.
const SIZE: Param = Param {
    name: "size",
    default: "adaptive",
    kind: ParamKind::Or("adaptive", &ParamKind::int(2, usize::MAX as u64)),
    help: "agents replanned per iteration: a number (at least 2), or `adaptive` (2, 4, 8, 16 \
           or 32, drawn by the improvement each has bought per unit of search work)",
};

/// Work per round of the threads.
const SYNC_WORK: Param = Param {
    name: "sync_work",
    default: "50000",
    kind: ParamKind::at_least(1),
    help: "units of work (search expansions plus path cells moved) each thread spends per \
           round between two exchanges of improvements (threads > 1)",
};

/// Rounds between two convergences of the threads' plans.
const RESYNC: Param = Param {
    name: "resync",
    default: "8",
    kind: ParamKind::at_least(0),
    help: "every this many rounds the threads converge on the cheapest of their plans \
           (threads > 1; 0: never): a thread whose plan is dearer takes it and replays onto \
           it the changes it lacks",
};

/// The random streams of LNS under the master seed, one per thread.
const STREAM: u64 = 0x1a5;

impl Algorithm for Lns {
    /// What `lns` is.
    const DECLARATION: Declaration = Declaration {
        name: "lns",
        description: "large neighbourhood search: replans a few agents at a time with SIPP from a \
                      warm start (pp or lacam); anytime, parallel over threads",
        capabilities: Capabilities {
            anytime: true,
            incumbent: Incumbent::WarmStarts(&[]),
            parallel: true,
            // Below a few dozen agents pp's orders and the optimal searches do better.
            meant_for: (32, usize::MAX),
            ..Capabilities::DEFAULT
        },
        params: &[WARM_START, NEIGHBOURHOOD, SIZE, SYNC_WORK, RESYNC],
        objectives: &[Objective::Cost, Objective::Soc],
    };

    fn solve(problem: &Problem, settings: &Settings, ctx: &SolveContext) -> Result<(), SolveError> {
        let warm: String = WARM_START.read(settings)?;
        let kind: Kind = NEIGHBOURHOOD.read(settings)?;
        let size: Size = SIZE.read(settings)?;
        let sync_work: u64 = SYNC_WORK.read(settings)?;
        let resync: u64 = RESYNC.read(settings)?;
        let Some((plan, from_incumbent)) = warm_start(problem, settings, ctx, &warm)? else {
            return Ok(()); // no first plan before the run had to stop
        };
        // Every repair keeps the plan valid only if it starts valid. A warm-start solver's
        // plan is checked here; the run's incumbent is not, again: a portfolio hands one to
        // every turn of this member, and on a thousand agents the check takes a good part of
        // a turn (the plan a run reports is validated when it is reported).
        if !from_incumbent {
            validate(problem.instance(), &plan).map_err(|e| {
                SolveError::Settings(format!("the warm-start plan is not a solution: {e}"))
            })?;
        }
        let threads = match settings.threads {
            0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
            t => t,
        };
        ctx.record(&LnsStats {
            warm_start_cost: Some(ctx.objective_of(&plan)),
            threads: Some(threads),
            ..LnsStats::default()
        });
        let cfg = LnsConfig {
            problem,
            settings,
            ctx,
            plan: &plan,
            kind,
            size,
            sync_work,
            resync,
            threads,
        };
        cfg.improve();
        Ok(())
    }
}

/// What every thread of one LNS solve shares.
struct LnsConfig<'a> {
    problem: &'a Problem,
    settings: &'a Settings,
    ctx: &'a SolveContext,
    plan: &'a Plan,
    kind: Kind,
    size: Size,
    sync_work: u64,
    resync: u64,
    threads: usize,
}

/// What a thread reports when it ends.
struct ThreadOutcome {
    total: u64,
    /// Its final plan, when it was cheaper than the run's incumbent at the end.
    plan: Option<Plan>,
    iterations: u64,
    expansions: u64,
    merged: u64,
    catch_up_work: u64,
    /// Times it took another thread's cheaper plan.
    adopted: u64,
    /// Its own iterations that lowered the cost.
    accepted: u64,
    used: [u64; 3],
    improved: [u64; 3],
    weights: [f64; 3],
    /// Iterations per size of [`Sizer::sizes`].
    sizes: Vec<(usize, u64)>,
    /// Wall time spent waiting for the other threads' posts.
    waited: Duration,
}

impl LnsConfig<'_> {
    /// Runs the threads until the run stops and offers the best final plan.
    fn improve(&self) {
        let n = self.threads;
        let barrier = Barrier::new(n);
        let board = Board::new(n);
        let abandoned = AtomicBool::new(false);
        let outcomes: Vec<Option<ThreadOutcome>> = if n == 1 {
            vec![self.thread(0, &barrier, &board, &abandoned)]
        } else {
            std::thread::scope(|scope| {
                let handles: Vec<_> = (0..n)
                    .map(|w| {
                        let (barrier, board, abandoned) = (&barrier, &board, &abandoned);
                        scope.spawn(move || self.thread(w, barrier, board, abandoned))
                    })
                    .collect();
                handles
                    .into_iter()
                    .map(|h| h.join().expect("an LNS thread panicked"))
                    .collect()
            })
        };
        let mut outcomes: Vec<ThreadOutcome> = outcomes.into_iter().flatten().collect();
        if outcomes.is_empty() {
            return; // stopped before the plan was tabled
        }
        // In thread order, so that equal costs resolve the same way every time.
        for o in &mut outcomes {
            if let Some(plan) = o.plan.take()
                && self.ctx.best_cost().is_none_or(|b| o.total < b)
            {
                self.ctx.offer_tagged(plan, "lns");
            }
        }
        let sum = |f: &dyn Fn(&ThreadOutcome) -> u64| outcomes.iter().map(f).sum::<u64>();
        let by = |f: &dyn Fn(&ThreadOutcome) -> [u64; 3]| -> Vec<u64> {
            (0..3)
                .map(|h| outcomes.iter().map(|o| f(o)[h]).sum())
                .collect()
        };
        // Iterations per neighbourhood size, over all threads.
        let mut sizes = BTreeMap::new();
        for o in &outcomes {
            for &(size, n) in &o.sizes {
                *sizes.entry(size.to_string()).or_insert(0) += n;
            }
        }
        let waited: Duration = outcomes.iter().map(|o| o.waited).sum();
        self.ctx.record(&LnsStats {
            lns_iterations: Some(sum(&|o| o.iterations)),
            lns_expansions: Some(sum(&|o| o.expansions)),
            lns_merged: Some(sum(&|o| o.merged)),
            lns_catch_up_work: (n > 1).then(|| sum(&|o| o.catch_up_work)),
            lns_adopted: (n > 1).then(|| sum(&|o| o.adopted)),
            lns_accepted: Some(outcomes.iter().map(|o| o.accepted).collect()),
            lns_wait_ms: (n > 1).then(|| (waited.as_secs_f64() * 1e4).round() / 10.0),
            lns_neighbourhoods: Some(by(&|o| o.used)),
            lns_sizes: Some(sizes),
            lns_improving: Some(by(&|o| o.improved)),
            lns_weights: Some(
                outcomes[0]
                    .weights
                    .iter()
                    .map(|w| (w * 1e3).round() / 1e3)
                    .collect(),
            ),
            ..LnsStats::default()
        });
    }

    /// Brings thread `w`'s plan up to the others' round-before posts `posts`, given its own
    /// post of that round, `own`, and its changes since, `changes` (already on its plan).
    /// On a round of convergence, when another thread's snapshot is the cheapest (equal
    /// totals go to the lower thread), the worker takes that plan and replays onto it what
    /// it lacks: the round's posts of every other thread, its own included, and then
    /// `changes`; otherwise it replays the others' posts. Returns whether it adopted a plan.
    ///
    /// Why converge: a change that another thread replays is replanned where its paths no
    /// longer fit, so the threads' plans drift apart with every round, and ever fewer of the
    /// paths they exchange fit (on the warehouse with 1000 agents, from three in four in the
    /// first fifth of a 10 s run to one in four in the last; the replays then took 39 % of
    /// the threads' work). Each thread decides from the same posts, so what it adopts is
    /// fixed by the rounds, not by timing.
    fn catch_up(
        &self,
        worker: &mut Worker<'_>,
        w: usize,
        own: &Round,
        posts: &[(usize, Post)],
        changes: &[worker::Change],
        stop: &mut StopCheck<'_>,
    ) -> bool {
        let cheapest = own
            .snapshot
            .as_ref()
            .map(|s| (s.total, w, s))
            .into_iter()
            .chain(
                posts
                    .iter()
                    .filter_map(|(v, p)| p.snapshot.as_ref().map(|s| (s.total, *v, s))),
            )
            .min_by_key(|&(total, v, _)| (total, v));
        match cheapest {
            Some((_, c, snapshot)) if c != w && own.snapshot.is_some() => {
                worker.adopt(&snapshot.paths);
                let rounds = posts
                    .iter()
                    .map(|(v, p)| (*v, &**p))
                    .chain(std::iter::once((w, own)));
                let mut lacking: Vec<(usize, &Round)> = rounds.filter(|&(v, _)| v != c).collect();
                lacking.sort_by_key(|&(v, _)| v);
                for (_, round) in lacking {
                    for change in &round.changes {
                        worker.replay(change, stop);
                    }
                }
                for change in changes {
                    worker.replay(change, stop);
                }
                true
            }
            _ => {
                for change in posts.iter().flat_map(|(_, p)| p.changes.iter()) {
                    worker.replay(change, stop);
                }
                false
            }
        }
    }

    /// Thread `w`: rounds of `sync_work` units of work, each ended (when there are other
    /// threads) by replaying the others' posts of the round before and posting its own, and
    /// on thread 0 by an offer of any improvement. `None` when the run stopped while a thread
    /// was still tabling the plan (`abandoned` tells the others).
    fn thread(
        &self,
        w: usize,
        barrier: &Barrier,
        board: &Board,
        abandoned: &AtomicBool,
    ) -> Option<ThreadOutcome> {
        let problem = self.problem;
        let max_nodes = self
            .settings
            .max_nodes
            .map_or(usize::MAX, |m| m.min(usize::MAX as u64) as usize);
        let rng = rng_for(self.settings.seed, &[STREAM, w as u64]);
        let picker = Picker::new(problem, self.kind, (w, self.threads));
        let sizer = Sizer::new(self.size, problem.num_agents());
        let mut stop = StopCheck::new(self.ctx, self.settings.max_iterations);
        let worker = Worker::new(
            problem,
            self.settings.objective,
            self.plan,
            (picker, sizer),
            rng,
            max_nodes,
            &mut stop,
        );
        if worker.is_none() {
            abandoned.store(true, Ordering::Relaxed);
        }
        // The threads meet once before the first round: all go on, or none.
        if self.threads > 1 {
            barrier.wait();
        }
        let (Some(mut worker), false) = (worker, abandoned.load(Ordering::Relaxed)) else {
            return None;
        };
        let lb = problem.lower_bound().unwrap_or(0);
        let (mut round, mut waited) = (0u64, Duration::ZERO);
        let (mut accepted, mut adopted) = (0u64, 0u64);
        // This thread's post of the round before: the others take it one round late, and
        // after adopting a plan this thread replays it too.
        let mut own_last: Option<Post> = None;
        loop {
            let mut stopped = false;
            let end = (round + 1).saturating_mul(self.sync_work);
            while worker.work() < end {
                // An iteration counts against the cap even when its repair is cut off before
                // any search; a plan at the sum of distances cannot improve.
                if stop.iteration() || stop.now() || worker.total() <= lb {
                    stopped = true;
                    break;
                }
                match worker.step(&mut stop) {
                    Step::Stopped => {
                        stopped = true;
                        break;
                    }
                    Step::Improved(_) => accepted += 1,
                    Step::Kept => {}
                }
            }
            if self.threads > 1 {
                let changes = worker.take_log();
                if round > 0 {
                    let since = Instant::now();
                    let posts = board.take(w, round - 1);
                    waited += since.elapsed();
                    let own = own_last.take().expect("posted the round before");
                    if self.catch_up(&mut worker, w, &own, &posts, &changes, &mut stop) {
                        adopted += 1;
                    }
                }
                let snapshot =
                    (self.resync > 0 && round % self.resync == self.resync - 1).then(|| Snapshot {
                        total: worker.total(),
                        paths: worker.paths().to_vec(),
                    });
                let post = Arc::new(Round { changes, snapshot });
                board.post(w, round, Arc::clone(&post), stopped);
                own_last = Some(post);
            }
            if w == 0 && self.ctx.best_cost().is_none_or(|b| worker.total() < b) {
                self.ctx.offer_tagged(worker.plan(), "lns");
            }
            if stopped {
                break;
            }
            round += 1;
        }
        // Copied only when it may be offered: at a thousand agents a plan is megabytes.
        let better = self.ctx.best_cost().is_none_or(|b| worker.total() < b);
        Some(ThreadOutcome {
            total: worker.total(),
            plan: better.then(|| worker.plan()),
            iterations: worker.iterations,
            expansions: worker.expansions(),
            merged: worker.merged,
            catch_up_work: worker.catch_up_work,
            adopted,
            accepted,
            used: worker.picker.used,
            sizes: worker
                .sizer
                .sizes()
                .iter()
                .copied()
                .zip(worker.sizer.tries())
                .collect(),
            improved: worker.picker.improved,
            weights: worker.picker.weights(),
            waited,
        })
    }
}
