//! The solver interface: one trait, the settings it reads, the run it reports into.
//!
//! The one idea, after OMPL's planner architecture: a solver is only the search. What it is
//! given — the [`Problem`] (instance plus derived tables), the [`Settings`] and a [`Run`] that
//! holds the termination condition — and what it produces — improvements offered to the
//! [`Run`], proofs of optimality or infeasibility, counters — are separate pieces shared by all
//! solvers. [`solve`] wraps any solver with what every result needs and no solver should
//! repeat: the instant `infeasible` answer for an unreachable goal, the deadline, panic
//! containment, the validator's check of the returned plan, the metrics and the result line.
//!
//! A [`Run`] is `Sync`: parallel restarts and portfolio members share one, so the best cost is
//! common knowledge (an atomic read) and the first proof of optimality stops them all.

use std::collections::BTreeMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

use parking_lot::Mutex;
use serde_json::{Map, Value};

use crate::format::result::{SolveResult, Status};
pub use crate::model::Objective;
use crate::model::{Cell, Plan, Problem, validate};

/// The settings of one solve. Algorithm-specific parameters live in `params` as text, each
/// declared by its solver ([`Solver::params`]) and read with [`Settings::param`].
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// The wall-clock limit of the whole solve.
    pub time_limit: Duration,
    /// The master seed of every random choice.
    pub seed: u64,
    /// Stop after this many iterations (sampling solvers) or expansions (searches).
    pub max_iterations: Option<u64>,
    /// Stop when the search holds this many nodes (a memory cap); the run then ends as a
    /// timeout with the best solution so far.
    pub max_nodes: Option<u64>,
    /// Independent seeded restarts of a randomised solver, run in parallel.
    pub restarts: usize,
    /// Threads a single solve may use (restarts, portfolio members). 0 means all cores.
    pub threads: usize,
    /// What to minimise.
    pub objective: Objective,
    /// Algorithm-specific parameters, `name → text`.
    pub params: BTreeMap<String, String>,
}

impl Default for Settings {
    fn default() -> Settings {
        Settings {
            time_limit: Duration::from_secs(5),
            seed: 1,
            max_iterations: None,
            max_nodes: None,
            restarts: 1,
            threads: 1,
            objective: Objective::Cost,
            params: BTreeMap::new(),
        }
    }
}

/// A parameter a solver accepts in [`Settings::params`].
#[derive(Clone, Copy, Debug)]
pub struct Param {
    /// Its name.
    pub name: &'static str,
    /// Its default, as text.
    pub default: &'static str,
    /// One line saying what it does.
    pub help: &'static str,
}

impl Param {
    /// This parameter's value in `settings`, or its declared default when unset, parsed as a
    /// `T`. The default is written once, in the declaration; a value that does not parse is
    /// an error naming the parameter and saying what was expected (`T`'s own parse error),
    /// never a silent default.
    pub fn read<T>(&self, settings: &Settings) -> Result<T, SolveError>
    where
        T: std::str::FromStr,
        T::Err: std::fmt::Display,
    {
        let text = settings
            .params
            .get(self.name)
            .map_or(self.default, |s| s.as_str())
            .trim();
        text.parse().map_err(|e: T::Err| {
            SolveError::Settings(format!("parameter `{}`: `{text}`: {e}", self.name))
        })
    }
}

impl Settings {
    /// Reads parameter `name` as a `T`, or its `default` when unset. A value that does not
    /// parse is an error naming the parameter, never a silent default.
    pub fn param<T: std::str::FromStr>(&self, name: &str, default: T) -> Result<T, SolveError> {
        match self.params.get(name) {
            None => Ok(default),
            Some(text) => text.trim().parse().map_err(|_| {
                SolveError::Settings(format!(
                    "parameter `{name}`: cannot read `{text}` as {}",
                    std::any::type_name::<T>()
                ))
            }),
        }
    }

    /// The settings as `stats` entries (the common ones; solvers add their own).
    pub fn to_stats(&self) -> Map<String, Value> {
        let mut m = Map::new();
        m.insert("time_limit_ms".into(), json_ms(self.time_limit));
        if let Some(n) = self.max_iterations {
            m.insert("max_iterations".into(), n.into());
        }
        if let Some(n) = self.max_nodes {
            m.insert("max_nodes".into(), n.into());
        }
        m.insert("restarts".into(), self.restarts.into());
        m.insert("objective".into(), self.objective.name().into());
        for (k, v) in &self.params {
            m.insert(k.clone(), v.clone().into());
        }
        m
    }
}

fn json_ms(d: Duration) -> Value {
    Value::from(round_ms(d.as_secs_f64() * 1e3))
}

/// Rounds milliseconds to microsecond precision, for readable result lines.
pub fn round_ms(ms: f64) -> f64 {
    (ms * 1e3).round() / 1e3
}

/// Why a solve failed (as opposed to ending without a plan, which is not a failure).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// No solver of that name.
    #[error("unknown algorithm `{0}` (known: {1})")]
    UnknownAlgorithm(String, String),
    /// A setting or parameter the solver cannot use.
    #[error("{0}")]
    Settings(String),
    /// The solver does not handle this instance or objective.
    #[error("{0}")]
    Unsupported(String),
    /// A bug: a panic, or a plan that fails the validator.
    #[error("internal error: {0}")]
    Internal(String),
}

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

struct RunState {
    best: Option<Plan>,
    trace: Vec<TracePoint>,
    trace_by: Vec<&'static str>,
    proof: Proof,
    stats: Map<String, Value>,
}

/// The shared state of one solve: termination condition, incumbent, trace, proofs, counters.
pub struct Run {
    start: Instant,
    deadline: Instant,
    cancel: Arc<AtomicBool>,
    /// The incumbent's cost, `u64::MAX` before the first plan: read lock-free by every thread.
    best_cost: AtomicU64,
    lower_bound: u64,
    goals: Vec<Cell>,
    objective: Objective,
    state: Mutex<RunState>,
}

impl Run {
    /// A run of `problem` that must end by `start + time_limit` or when `cancel` is raised.
    pub fn new(problem: &Problem, settings: &Settings, cancel: Arc<AtomicBool>) -> Run {
        let start = Instant::now();
        Run {
            start,
            deadline: start + settings.time_limit,
            cancel,
            best_cost: AtomicU64::new(u64::MAX),
            lower_bound: problem.lower_bound().unwrap_or(0),
            goals: problem.instance().goals(),
            objective: settings.objective,
            state: Mutex::new(RunState {
                best: None,
                trace: Vec::new(),
                trace_by: Vec::new(),
                proof: Proof::None,
                stats: Map::new(),
            }),
        }
    }

    /// When the solve began.
    pub fn start(&self) -> Instant {
        self.start
    }

    /// When it must end.
    pub fn deadline(&self) -> Instant {
        self.deadline
    }

    /// Milliseconds since the solve began.
    pub fn elapsed_ms(&self) -> f64 {
        self.start.elapsed().as_secs_f64() * 1e3
    }

    /// Whether the solver should stop now: the deadline has passed, the run was cancelled, or
    /// the incumbent is proved optimal. Costs one clock read; call it every few hundred
    /// microseconds of work at most, so that no run overshoots its limit by more than 10 ms.
    #[inline]
    pub fn should_stop(&self) -> bool {
        self.cancel.load(Ordering::Relaxed) || Instant::now() >= self.deadline
    }

    /// Stops every thread working on this run.
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// The cancel flag, for sub-runs that must stop with this one.
    pub fn cancel_flag(&self) -> &Arc<AtomicBool> {
        &self.cancel
    }

    /// The incumbent's cost under the run's objective, if there is one.
    #[inline]
    pub fn best_cost(&self) -> Option<u64> {
        match self.best_cost.load(Ordering::Relaxed) {
            u64::MAX => None,
            c => Some(c),
        }
    }

    /// The problem's lower bound (SPEC §3).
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

    /// [`Run::offer`] recording which part of a composite solver (a restart, a portfolio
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
        s.best = Some(plan);
        s.trace.push((ms, cost));
        s.trace_by.push(tag);
        if self.objective == Objective::Cost && cost <= self.lower_bound {
            s.proof = Proof::Optimal;
            self.cancel();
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

    /// Sets a counter or setting in the result's `stats`.
    pub fn set_stat(&self, key: &str, value: impl Into<Value>) {
        self.state.lock().stats.insert(key.to_owned(), value.into());
    }

    /// Adds to a numeric counter in `stats` (parallel restarts sum their counters).
    pub fn add_stat(&self, key: &str, amount: u64) {
        let mut s = self.state.lock();
        let v = s.stats.get(key).and_then(Value::as_u64).unwrap_or(0);
        s.stats.insert(key.to_owned(), (v + amount).into());
    }

    /// A copy of the incumbent plan.
    pub fn best_plan(&self) -> Option<Plan> {
        self.state.lock().best.clone()
    }
}

/// Work units between two clock reads of a [`StopCheck`]. A unit is one expansion, one
/// generated successor or one sampling iteration: tens to hundreds of nanoseconds, so a
/// search reads the clock every few tens of microseconds and overshoots its deadline by far
/// less than a millisecond.
pub const CHECK_EVERY: u32 = 256;

/// The termination condition as one search sees it: the run's deadline and cancel flag,
/// read once per [`CHECK_EVERY`] units of work, and the solve's iteration cap
/// (`settings.max_iterations`: expansions for searches, iterations for samplers).
///
/// Every solver polls through one of these (or [`Run::should_stop`] directly between
/// coarse steps), so "how often is the clock read" and "what does the cap count" have one
/// answer. Once it says stop it keeps saying so.
pub struct StopCheck<'r> {
    run: &'r Run,
    ticks: u32,
    iterations_left: u64,
    stopped: bool,
}

impl<'r> StopCheck<'r> {
    /// A check of `run`, allowing at most `max_iterations` calls of [`StopCheck::iteration`].
    pub fn new(run: &'r Run, max_iterations: Option<u64>) -> StopCheck<'r> {
        StopCheck {
            run,
            ticks: 0,
            iterations_left: max_iterations.unwrap_or(u64::MAX),
            stopped: false,
        }
    }

    /// The run being checked.
    pub fn run(&self) -> &'r Run {
        self.run
    }

    /// Counts one unit of work; reads the clock every [`CHECK_EVERY`] units. True: stop.
    #[inline(always)]
    pub fn tick(&mut self) -> bool {
        self.ticks += 1;
        if self.ticks >= CHECK_EVERY {
            self.ticks = 0;
            return self.now();
        }
        self.stopped
    }

    /// Counts one iteration against the cap, then [`StopCheck::tick`]s. True: stop.
    #[inline(always)]
    pub fn iteration(&mut self) -> bool {
        if self.iterations_left == 0 {
            self.stopped = true;
            return true;
        }
        self.iterations_left -= 1;
        self.tick()
    }

    /// Reads the clock and the cancel flag now. True: stop.
    pub fn now(&mut self) -> bool {
        if !self.stopped && self.run.should_stop() {
            self.stopped = true;
        }
        self.stopped
    }

    /// Whether a stop has been seen (no clock read).
    pub fn stopped(&self) -> bool {
        self.stopped
    }

    /// Whether the iteration cap (not the clock) ended the search.
    pub fn capped(&self) -> bool {
        self.iterations_left == 0
    }
}

/// A cooperative pathfinding solver. Implementations are unit structs in [`crate::solvers`],
/// listed in its registry; front ends only ever see this trait.
pub trait Solver: Send + Sync {
    /// The name used by `--algorithm` and in result lines.
    fn name(&self) -> &'static str;

    /// One line for `--help` and README.
    fn description(&self) -> &'static str;

    /// The parameters it accepts in [`Settings::params`]; any other is rejected before the
    /// solve starts.
    fn params(&self) -> &'static [Param] {
        &[]
    }

    /// The objectives it can minimise.
    fn objectives(&self) -> &'static [Objective] {
        &[Objective::Cost]
    }

    /// Searches until done or [`Run::should_stop`], offering every improvement to `run` and
    /// declaring what it proves. The problem is feasible as far as its distance tables tell
    /// (every goal reachable alone); a solver that proves more declares it.
    fn solve(&self, problem: &Problem, settings: &Settings, run: &Run) -> Result<(), SolveError>;
}

/// Checks that `solver` accepts every parameter and the objective in `settings`.
pub fn check_settings(solver: &dyn Solver, settings: &Settings) -> Result<(), SolveError> {
    for name in settings.params.keys() {
        if !solver.params().iter().any(|p| p.name == name) {
            let known: Vec<&str> = solver.params().iter().map(|p| p.name).collect();
            return Err(SolveError::Settings(format!(
                "algorithm `{}` has no parameter `{name}` (it has: {})",
                solver.name(),
                if known.is_empty() {
                    "none".to_string()
                } else {
                    known.join(", ")
                }
            )));
        }
    }
    if !solver.objectives().contains(&settings.objective) {
        return Err(SolveError::Unsupported(format!(
            "algorithm `{}` does not minimise `{}`",
            solver.name(),
            settings.objective.name()
        )));
    }
    Ok(())
}

/// Solves `problem` with `solver` and assembles the result line: the whole contract of
/// SPEC §7 in one place.
pub fn solve(problem: &Problem, solver: &dyn Solver, settings: &Settings) -> SolveResult {
    solve_with_cancel(problem, solver, settings, Arc::new(AtomicBool::new(false)))
}

/// [`solve`] with an external cancel flag (Ctrl-C, a portfolio, a front end shutting down).
pub fn solve_with_cancel(
    problem: &Problem,
    solver: &dyn Solver,
    settings: &Settings,
    cancel: Arc<AtomicBool>,
) -> SolveResult {
    let instance = problem.instance();
    let mut result = SolveResult::new(instance.name(), solver.name(), settings.seed);
    result.num_agents = Some(instance.num_agents());
    result.width = Some(instance.grid().width());
    result.height = Some(instance.grid().height());
    result.stats = settings.to_stats();

    if let Err(e) = check_settings(solver, settings) {
        result.status = Status::Error;
        result.error = Some(e.to_string());
        return result;
    }
    // The clock starts before the lower bound, which builds the distance tables: they count.
    let run = Run::new(problem, settings, cancel);
    result.lower_bound = problem.lower_bound();
    if let Some(agent) = problem.unreachable_agent() {
        result.status = Status::Infeasible;
        result
            .stats
            .insert("unreachable_agent".into(), agent.into());
        result.time_ms = round_ms(run.elapsed_ms());
        return result;
    }
    let outcome = catch_unwind(AssertUnwindSafe(|| solver.solve(problem, settings, &run)));
    let time_ms = round_ms(run.elapsed_ms());
    let state = run.state.into_inner();
    result.time_ms = time_ms;
    result.stats.extend(state.stats);
    if state.trace_by.iter().any(|t| !t.is_empty()) {
        result
            .stats
            .insert("trace_by".into(), state.trace_by.clone().into());
    }
    let failure = match outcome {
        Ok(Ok(())) => None,
        Ok(Err(e)) => Some(e.to_string()),
        Err(panic) => Some(format!(
            "internal error: solver panicked: {}",
            panic
                .downcast_ref::<String>()
                .map(String::as_str)
                .or_else(|| panic.downcast_ref::<&str>().copied())
                .unwrap_or("(no message)")
        )),
    };
    if let Some(msg) = failure {
        result.status = Status::Error;
        result.error = Some(msg);
        return result;
    }
    if let Some(mut plan) = state.best {
        plan.trim();
        match validate(instance, &plan) {
            Ok(m) => {
                result.status = Status::Solved;
                result.cost = Some(m.cost);
                result.soc = Some(m.soc);
                result.makespan = Some(m.makespan);
                result.optimal = state.proof == Proof::Optimal
                    || (settings.objective == Objective::Cost
                        && Some(m.cost) == problem.lower_bound());
                result.trace = state.trace;
                result.first_cost = result.trace.first().map(|t| t.1);
                result.first_solution_ms = result.trace.first().map(|t| t.0);
                result.best_solution_ms = result.trace.last().map(|t| t.0);
                result.paths = Some(
                    plan.paths
                        .iter()
                        .map(|p| {
                            p.iter()
                                .map(|&c| {
                                    let (x, y) = instance.grid().xy(c);
                                    [x as i64, y as i64]
                                })
                                .collect()
                        })
                        .collect(),
                );
            }
            Err(e) => {
                result.status = Status::Error;
                result.error = Some(format!(
                    "internal error: {} returned an invalid plan: {e}",
                    solver.name()
                ));
            }
        }
    } else if state.proof == Proof::Infeasible {
        result.status = Status::Infeasible;
    } else {
        result.status = Status::Timeout;
    }
    result
}
