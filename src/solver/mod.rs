//! The solver interface: the [`Solver`] trait, the [`Settings`] it reads, the [`SolveContext`] it
//! reports into, and [`solve`], which turns any solver's search into a checked result line.
//!
//! After OMPL's planner architecture, a solver is only the search. What it is given — the
//! [`Problem`] (instance plus derived tables), the [`Settings`] and a
//! [`SolveContext`] holding the termination condition — and what it produces — improvements offered
//! to the [`SolveContext`], proofs of optimality or infeasibility, counters — are pieces shared by all
//! solvers, one module each:
//!
//! - [`settings`] — [`Settings`], the parameters solvers declare ([`Param`]) and the one
//!   [`SettingsBuilder`] every front end uses;
//! - [`termination`] — when a solve ends (deadline, cancel flag, caps), and [`stop_check`]:
//!   [`StopCheck`], the one way a search polls it;
//! - [`context`] — [`SolveContext`], the shared state of one solve: incumbent, trace, proofs, stats;
//! - [`capabilities`] — what a solver declares about itself ([`Capabilities`]);
//! - [`checked`] — [`solve`](fn@solve): from settings to the result line.

pub mod capabilities;
pub mod checked;
pub mod context;
pub mod settings;
pub mod stop_check;
pub mod termination;

pub use capabilities::{Capabilities, Incumbent};
pub use checked::{solve, solve_with_cancel};
pub use context::{Proof, SolveContext, TracePoint};
pub use settings::{Param, Settings, SettingsBuilder};
pub use stop_check::{CHECK_EVERY, StopCheck};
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

/// A cooperative pathfinding solver. Implementations are unit structs in [`crate::algorithms`],
/// listed in its registry; front ends only ever see this trait.
pub trait Solver: Send + Sync {
    /// The name used by `--algorithm` and in result lines.
    fn name(&self) -> &'static str;

    /// One line for `--help` and `marrt algorithms`.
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

    /// What it declares about itself (proofs, anytime, warm starts, agent counts).
    fn capabilities(&self) -> Capabilities {
        Capabilities::DEFAULT
    }

    /// Searches until done or [`SolveContext::should_stop`], offering every improvement to `ctx` and
    /// declaring what it proves. The problem is feasible as far as its distance tables tell
    /// (every goal reachable alone); a solver that proves more declares it.
    fn solve(
        &self,
        problem: &Problem,
        settings: &Settings,
        ctx: &SolveContext,
    ) -> Result<(), SolveError>;
}

/// Checks that `solver` accepts every parameter and the objective in `settings`, and that the
/// counts are usable (`restarts` and `max_nodes` at least 1): the rules every front end and
/// [`solve`] apply.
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
    if settings.restarts == 0 {
        return Err(SolveError::Settings("restarts: must be at least 1".into()));
    }
    if settings.max_nodes == Some(0) {
        return Err(SolveError::Settings("max_nodes: must be at least 1".into()));
    }
    Ok(())
}
