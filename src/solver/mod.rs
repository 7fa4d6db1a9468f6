//! The solver interface: the [`Solver`] trait, the [`Settings`] it reads, the [`SolveContext`] it
//! reports into, and [`solve`], which turns any solver's search into a checked result line.
//!
//! After OMPL's planner architecture, a solver is only the search. What it is given — the
//! [`Problem`] (instance plus derived tables), the [`Settings`] and a
//! [`SolveContext`] holding the termination condition — and what it produces — improvements offered
//! to the [`SolveContext`], proofs of optimality or infeasibility, counters — are pieces shared by all
//! solvers, one module each:
//!
//! - [`declaration`] — what a solver declares about itself, as one constant
//!   ([`Declaration`]: name, description, [`Capabilities`], parameters, objectives);
//! - [`params`] — a declared parameter ([`Param`]) and the values it accepts ([`ParamKind`]),
//!   checked when settings are built;
//! - [`settings`] — [`Settings`] and the one [`SettingsBuilder`] every front end uses;
//! - [`termination`] — when a solve ends (deadline, cancel flag, caps), and [`stop_check`]:
//!   [`StopCheck`], the one way a search polls it;
//! - [`context`] — [`SolveContext`], the shared state of one solve: incumbent, trace, proofs, stats;
//! - [`stats`] — the typed stats solvers record: every key of the result line's `stats`;
//! - [`subrun`] — [`SubRun`], the one way to run a solver: inside another's solve on a share
//!   of its time, or as the outermost solve; its panic caught, its [`Outcome`] handed back;
//! - [`checked`] — [`solve`](fn@solve): from settings to the result line.

pub mod checked;
pub mod context;
pub mod declaration;
pub mod params;
pub mod settings;
pub mod stats;
pub mod stop_check;
pub mod subrun;
pub mod termination;

pub use checked::{solve, solve_from, solve_with_cancel};
pub use context::{Outcome, Proof, SolveContext, TracePoint};
pub use declaration::{Capabilities, Declaration, FirstPlanAtScale, Incumbent};
pub use params::{Param, ParamKind};
pub use settings::{Settings, SettingsBuilder};
pub use stop_check::{CHECK_EVERY, StopCheck};
pub use subrun::SubRun;
pub use termination::Termination;

pub use crate::model::Objective;
use crate::model::Problem;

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

/// A cooperative pathfinding solver. The registered ones are unit structs in
/// [`crate::algorithms`], each an [`Algorithm`]; front ends only ever see this trait. What a
/// solver is — its name, parameters, objectives, capabilities — is data, its
/// [`Declaration`]; only its search is code.
pub trait Solver: Send + Sync {
    /// What it declares about itself.
    fn declaration(&self) -> &Declaration;

    /// Searches until done or [`SolveContext::should_stop`], offering every improvement to `ctx` and
    /// declaring what it proves. The problem is feasible as far as its distance tables tell
    /// (every goal reachable alone); a solver that proves more declares it. The settings
    /// have passed [`check_settings`].
    fn solve(
        &self,
        problem: &Problem,
        settings: &Settings,
        ctx: &SolveContext,
    ) -> Result<(), SolveError>;

    /// Its declared name: the one used by `--algorithm` and in result lines.
    fn name(&self) -> &'static str {
        self.declaration().name
    }
}

/// A registered solver (every one in [`crate::algorithms`]): what it declares is a
/// constant, and its search needs nothing but the problem, the settings and the context — no
/// state of its own. Every `Algorithm` is a [`Solver`]; one that carries state (a wrapper
/// around a plan, a test's stand-in) implements [`Solver`] itself.
pub trait Algorithm: Send + Sync + 'static {
    /// What it declares about itself.
    const DECLARATION: Declaration;

    /// Its search, as [`Solver::solve`] describes it.
    fn solve(problem: &Problem, settings: &Settings, ctx: &SolveContext) -> Result<(), SolveError>;
}

impl<A: Algorithm> Solver for A {
    fn declaration(&self) -> &Declaration {
        &A::DECLARATION
    }

    fn solve(
        &self,
        problem: &Problem,
        settings: &Settings,
        ctx: &SolveContext,
    ) -> Result<(), SolveError> {
        <A as Algorithm>::solve(problem, settings, ctx)
    }
}

/// Checks `settings` against what `solver` declares: every parameter is one it has, with a
/// value that parameter accepts ([`Param::check`]), the objective is one it minimises, and the
/// counts are usable (`restarts` and `max_nodes` at least 1) — the rules every front end
/// applies when it builds settings ([`SettingsBuilder::build`]) and [`solve`] applies again.
pub fn check_settings(solver: &dyn Solver, settings: &Settings) -> Result<(), SolveError> {
    let d = solver.declaration();
    for (name, value) in &settings.params {
        let Some(param) = d.param(name) else {
            let known: Vec<&str> = d.params.iter().map(|p| p.name).collect();
            return Err(SolveError::Settings(format!(
                "algorithm `{}` has no parameter `{name}` (it has: {})",
                d.name,
                if known.is_empty() {
                    "none".to_string()
                } else {
                    known.join(", ")
                }
            )));
        };
        param.check(value)?;
    }
    if !d.objectives.contains(&settings.objective) {
        return Err(SolveError::Unsupported(format!(
            "algorithm `{}` does not minimise `{}`",
            d.name,
            settings.objective.name()
        )));
    }
    if settings.restarts == 0 {
        return Err(SolveError::Settings("restarts: must be at least 1".into()));
    }
    crate::limits::check_count(
        "MAX_RESTARTS",
        settings.restarts as u64,
        crate::limits::MAX_RESTARTS as u64,
        "restarts",
    )
    .map_err(|e| SolveError::Settings(format!("restarts: {e}")))?;
    if settings.max_nodes == Some(0) {
        return Err(SolveError::Settings("max_nodes: must be at least 1".into()));
    }
    Ok(())
}
