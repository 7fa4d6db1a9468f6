//! The shared state of one solve: its termination condition, the incumbent plan, the trace of
//! improvements, what has been proved, and the counters that go into `stats`.
//!
//! A [`SolveContext`] is `Sync`: parallel restarts and portfolio members share one, so the best cost is
//! common knowledge (an atomic read) and the first proof of optimality stops them all.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

use parking_lot::Mutex;
use serde::Serialize;
use serde_json::{Map, Value};

use super::{Settings, SolveError, Termination};
use crate::model::{Cell, Objective, Plan, Problem};
use crate::units::round_ms;

/// The time the result line takes per cell of its plan once the search has stopped: trimming,
/// validating and converting it to coordinates, then writing it out as JSON and the process
/// ending. It is reserved at the end of the time limit for the incumbent, so that a plan of
/// millions of cells still ends on time. Measured on the project's two-core machine with
/// `/usr/bin/time`, the line written to a file: on Berlin_1_256 with 10 000 agents, 146 ns a
/// cell at separation 0.5 (6.1 M cells: 105 ns to the line's `time_ms`, 41 ns more to write its
/// 56 MB and exit) and 178 ns at 0.8 (19.5 M cells: 111 ns, then 67 ns for 180 MB; the rule's
/// check of the plan costs more there); `docs/reports/2026-12-22-lns-resync/`.
pub const FINISH_NS_PER_CELL: u64 = 180;

/// What a solver has proved about the problem.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Proof {
    /// Nothing.
    None,
    /// The best plan offered is optimal.
    Optimal,
    /// No plan exists.
    Infeasible,
}

/// One improvement: when (ms since the solve began) and the new cost.
pub type TracePoint = (f64, u64);

/// What a run has gathered, handed back when its solver returns (see
/// [`super::subrun::SubRun::solve`]).
#[derive(Debug)]
pub struct Outcome {
    /// The incumbent: the cheapest plan offered.
    pub best: Option<Plan>,
    /// Every improvement, in order.
    pub trace: Vec<TracePoint>,
    /// Which part of the solver found each improvement (`""`: the solver itself), in order.
    pub trace_by: Vec<&'static str>,
    /// What the solver proved.
    pub proof: Proof,
    /// Its counters and settings, the result line's `stats`.
    pub stats: Map<String, Value>,
    /// Why the solver failed, if it did: its error, or its panic as an internal error.
    pub error: Option<SolveError>,
}

/// The shared state of one solve: termination condition, incumbent, trace, proofs, counters.
pub struct SolveContext {
    termination: Termination,
    /// Whether the first plan offered ends this run (see [`SolveContext::ending_at_first_plan`]).
    first_plan_ends: bool,
    /// Whether the run ends in a result line, whose finishing time it then reserves (see
    /// [`SolveContext::finishing_a_result_line`]).
    reserves_finish: bool,
    /// The incumbent's cost, `u64::MAX` before the first plan: read lock-free by every thread.
    best_cost: AtomicU64,
    lower_bound: u64,
    /// See [`SolveContext::set_up_cut_short`].
    set_up_cut_short: bool,
    goals: Vec<Cell>,
    objective: Objective,
    state: Mutex<Outcome>,
}

impl SolveContext {
    /// A run of `problem` that must end by `start + time_limit` or when `cancel` is raised.
    pub fn new(problem: &Problem, settings: &Settings, cancel: Arc<AtomicBool>) -> SolveContext {
        SolveContext::with_termination(
            problem,
            settings,
            Termination::new(settings.time_limit, cancel),
        )
    }

    /// Whether the run had to stop while it grew the distance tables to the agents' starts
    /// (the set-up before any search): then no solver runs, since its first read of an
    /// ungrown table would grow it past the deadline.
    pub fn set_up_cut_short(&self) -> bool {
        self.set_up_cut_short
    }

    /// A run of `problem` ending by `termination` (a sub-run's, see [`super::subrun`]).
    pub(super) fn with_termination(
        problem: &Problem,
        settings: &Settings,
        termination: Termination,
    ) -> SolveContext {
        // Without the bound (the run had to stop while growing the tables) 0 is the trivial
        // bound: only a cost-0 plan is then called optimal, which it is. A table's growth is
        // a coarse step: the condition is polled directly.
        let bound = problem.lower_bound_unless(|| termination.should_stop());
        let set_up_cut_short = bound.is_none();
        let lower_bound = bound.flatten().unwrap_or(0);
        SolveContext {
            set_up_cut_short,
            termination,
            first_plan_ends: false,
            reserves_finish: false,
            best_cost: AtomicU64::new(u64::MAX),
            lower_bound,
            goals: problem.instance().goals(),
            objective: settings.objective,
            state: Mutex::new(Outcome {
                best: None,
                trace: Vec::new(),
                trace_by: Vec::new(),
                proof: Proof::None,
                stats: Map::new(),
                error: None,
            }),
        }
    }

    /// This run, ending as soon as a plan is offered to it (without raising the shared cancel
    /// flag): a solver's first plan, through the same [`Solver::solve`](super::Solver::solve)
    /// as its whole search.
    pub(super) fn ending_at_first_plan(mut self) -> SolveContext {
        self.first_plan_ends = true;
        self
    }

    /// This run, ending in a result line: each new incumbent brings the search's deadline
    /// earlier by the time its line will take to finish ([`FINISH_NS_PER_CELL`]), so the
    /// line is out by the time limit. Only the outermost run ([`super::solve`]'s) does this; a
    /// member's or a warm start's sub-run hands its plan on instead, and its deadline follows
    /// the outer run's (see [`super::subrun`]).
    pub(super) fn finishing_a_result_line(mut self) -> SolveContext {
        self.reserves_finish = true;
        self
    }

    /// The run's termination condition (see [`super::termination`]).
    pub fn termination(&self) -> &Termination {
        &self.termination
    }

    /// When the solve began.
    pub fn start(&self) -> Instant {
        self.termination.start()
    }

    /// When it must end.
    pub fn deadline(&self) -> Instant {
        self.termination.deadline()
    }

    /// Milliseconds since the solve began.
    pub fn elapsed_ms(&self) -> f64 {
        self.termination.elapsed_ms()
    }

    /// Whether the solver should stop now (see [`super::termination`]). Costs one clock read:
    /// searches poll it through a [`super::StopCheck`].
    #[inline]
    pub fn should_stop(&self) -> bool {
        self.termination.should_stop()
    }

    /// Stops every thread working on this run.
    pub fn cancel(&self) {
        self.termination.cancel();
    }

    /// The incumbent's cost under the run's objective, if there is one.
    #[inline]
    pub fn best_cost(&self) -> Option<u64> {
        match self.best_cost.load(Ordering::Relaxed) {
            u64::MAX => None,
            c => Some(c),
        }
    }

    /// The problem's lower bound (see [`crate::model::Problem::lower_bound`]).
    pub fn lower_bound(&self) -> u64 {
        self.lower_bound
    }

    /// The objective value of a plan under this run's objective.
    pub fn objective_of(&self, plan: &Plan) -> u64 {
        plan.objective(self.objective, &self.goals)
    }

    /// Offers a plan. It becomes the incumbent and is traced when it is strictly cheaper than
    /// the current one; returns whether it was. A plan whose cost equals the lower bound is
    /// optimal and cancels the run.
    pub fn offer(&self, plan: Plan) -> bool {
        self.offer_tagged(plan, "")
    }

    /// [`SolveContext::offer`] recording which part of a composite solver (a restart, a portfolio
    /// member) found the plan; the tags appear in `stats.trace_by`.
    pub fn offer_tagged(&self, plan: Plan, tag: &'static str) -> bool {
        let cost = self.objective_of(&plan);
        if cost >= self.best_cost.load(Ordering::Relaxed) {
            return false;
        }
        let ms = round_ms(self.elapsed_ms());
        let mut s = self.state.lock();
        // Re-check under the lock: another thread may have offered a better plan meanwhile.
        if cost >= self.best_cost.load(Ordering::Relaxed) {
            return false;
        }
        self.best_cost.store(cost, Ordering::Relaxed);
        if self.reserves_finish {
            let cells: usize = plan.paths.iter().map(Vec::len).sum();
            self.termination
                .reserve(Duration::from_nanos(cells as u64 * FINISH_NS_PER_CELL));
        }
        s.best = Some(plan);
        s.trace.push((ms, cost));
        s.trace_by.push(tag);
        if self.objective == Objective::Cost && cost <= self.lower_bound {
            s.proof = Proof::Optimal;
            self.cancel();
        }
        if self.first_plan_ends {
            self.termination.end();
        }
        true
    }

    /// Declares the incumbent optimal (an optimal search finished) and stops the run.
    pub fn prove_optimal(&self) {
        self.state.lock().proof = Proof::Optimal;
        self.cancel();
    }

    /// Declares that no plan exists and stops the run.
    pub fn prove_infeasible(&self) {
        self.state.lock().proof = Proof::Infeasible;
        self.cancel();
    }

    /// What has been proved so far.
    pub fn proof(&self) -> Proof {
        self.state.lock().proof
    }

    /// Records `stats`, one of the structs of [`super::stats`], into the result's `stats`:
    /// its present fields are written under their names, over what was there.
    pub fn record(&self, stats: &impl Serialize) {
        let mut fields = Map::new();
        super::stats::merge(&mut fields, stats);
        self.state.lock().stats.extend(fields);
    }

    /// A copy of the incumbent plan.
    pub fn best_plan(&self) -> Option<Plan> {
        self.state.lock().best.clone()
    }

    /// Everything gathered, once the solver has returned.
    pub(super) fn into_outcome(self) -> Outcome {
        self.state.into_inner()
    }
}
