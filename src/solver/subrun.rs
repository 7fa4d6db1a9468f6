//! [`SubRun`]: the one way to run a solver — inside another's solve (a portfolio's member, the
//! warm start of LNS) or as the outermost solve of a result line — with its own
//! [`SolveContext`], its panic caught, its [`Outcome`] handed back.
//!
//! A sub-run gets a share of its outer run's time: its deadline is the end of its slice or
//! the outer run's deadline, whichever comes first, and it follows the outer deadline as
//! that moves earlier (the outermost run reserves the time its result line will take with
//! every new incumbent, see [`Termination::reserve`]). It shares the outer
//! run's cancel flag, so cancelling the outer run, or a proof in any run sharing the flag,
//! stops it; its own end — its slice, or its first plan when it ends there — leaves the outer
//! run going. What it finds stays in its own context until the caller hands it on (offers
//! its plan to the outer run, takes up its proof): each caller decides what a member's or a
//! warm start's plan means to it.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

use super::context::Outcome;
use super::{Settings, SolveContext, SolveError, Solver, Termination};
use crate::model::{Plan, Problem};

/// One run of a solver on `problem` with its settings and its own context.
pub struct SubRun<'p> {
    problem: &'p Problem,
    settings: Settings,
    ctx: SolveContext,
}

impl<'p> SubRun<'p> {
    /// The outermost run: a solve of its own under `settings`, ending at its time limit (less
    /// the time its result line will take to finish) or when `cancel` is raised.
    pub fn outermost(
        problem: &'p Problem,
        settings: Settings,
        cancel: Arc<AtomicBool>,
    ) -> SubRun<'p> {
        SubRun::outermost_from(problem, settings, cancel, Instant::now())
    }

    /// [`SubRun::outermost`], its clock started at `start` (before the instance was loaded).
    pub fn outermost_from(
        problem: &'p Problem,
        settings: Settings,
        cancel: Arc<AtomicBool>,
        start: Instant,
    ) -> SubRun<'p> {
        let termination = Termination::started_at(start, settings.time_limit, cancel);
        let ctx = SolveContext::with_termination(problem, &settings, termination)
            .finishing_a_result_line();
        SubRun {
            problem,
            settings,
            ctx,
        }
    }

    /// A run inside `outer`'s under `settings`, for at most `slice` (`None`: the rest of
    /// `outer`'s time) and never past `outer`'s deadline, stopping when `outer`'s cancel
    /// flag is raised. Its `settings.time_limit` becomes the time it has.
    pub fn inside(
        outer: &SolveContext,
        problem: &'p Problem,
        mut settings: Settings,
        slice: Option<Duration>,
    ) -> SubRun<'p> {
        let termination = Termination::inside(outer.termination(), slice);
        settings.time_limit = termination
            .deadline()
            .saturating_duration_since(termination.start());
        let ctx = SolveContext::with_termination(problem, &settings, termination);
        SubRun {
            problem,
            settings,
            ctx,
        }
    }

    /// This run, ending as soon as a plan is offered to it, without raising the shared cancel
    /// flag: a solver's first plan, through the same [`Solver::solve`] as its whole search.
    pub fn ending_at_first_plan(mut self) -> SubRun<'p> {
        self.ctx = self.ctx.ending_at_first_plan();
        self
    }

    /// This run, starting from `plan` as its incumbent.
    pub fn starting_from(self, plan: Plan) -> SubRun<'p> {
        self.ctx.offer(plan);
        self
    }

    /// The run's context: its incumbent, proofs and termination, readable (and offered to)
    /// from other threads while its solver runs.
    pub fn ctx(&self) -> &SolveContext {
        &self.ctx
    }

    /// The settings the solver runs with.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// Runs `solver` on this run; a panic becomes an internal error naming it. Callable from
    /// another thread than the one reading [`SubRun::ctx`].
    pub fn run(&self, solver: &dyn Solver) -> Result<(), SolveError> {
        // The deadline came while the tables were grown to the starts: the answer is a
        // timeout, and a solver started now would grow them on past it.
        if self.ctx.set_up_cut_short() {
            return Ok(());
        }
        catch_unwind(AssertUnwindSafe(|| {
            solver.solve(self.problem, &self.settings, &self.ctx)
        }))
        .unwrap_or_else(|panic| {
            let message = panic
                .downcast_ref::<String>()
                .map(String::as_str)
                .or_else(|| panic.downcast_ref::<&str>().copied())
                .unwrap_or("(no message)");
            Err(SolveError::Internal(format!(
                "{} panicked: {message}",
                solver.name()
            )))
        })
    }

    /// Runs `solver` ([`SubRun::run`]) and hands back what the run gathered.
    pub fn solve(self, solver: &dyn Solver) -> Outcome {
        let result = self.run(solver);
        self.into_outcome(result)
    }

    /// What the run gathered, with `result`, its solver's answer.
    pub fn into_outcome(self, result: Result<(), SolveError>) -> Outcome {
        let mut outcome = self.ctx.into_outcome();
        outcome.error = result.err();
        outcome
    }
}

#[cfg(test)]
mod tests {
    use std::time::Instant;

    use super::*;
    use crate::model::{Grid, Instance};

    /// Two agents swapping ends of an open 3×2 grid, and a plan of theirs.
    fn swap() -> (Problem, Plan) {
        let grid = Arc::new(Grid::new(3, 2, |_, _| true));
        let inst = Instance::from_coords("swap", grid, &[([0, 0], [2, 0]), ([2, 0], [0, 0])], 0.5)
            .unwrap();
        let p = Problem::new(inst);
        let c = |x, y| p.grid().cell_at(x, y).unwrap();
        let plan = Plan::new(vec![
            vec![c(0, 0), c(1, 0), c(2, 0)],
            vec![c(2, 0), c(2, 1), c(1, 1), c(0, 1), c(0, 0)],
        ]);
        (p, plan)
    }

    fn settings(secs: u64) -> Settings {
        Settings {
            time_limit: Duration::from_secs(secs),
            ..Settings::default()
        }
    }

    #[test]
    fn a_sub_run_ends_by_its_slice_and_never_after_the_outer_deadline() {
        let (p, plan) = swap();
        let outer = SubRun::outermost(&p, settings(60), Arc::new(AtomicBool::new(false)));
        let short = SubRun::inside(
            outer.ctx(),
            &p,
            settings(3600),
            Some(Duration::from_millis(10)),
        );
        assert!(short.ctx().deadline() <= Instant::now() + Duration::from_millis(10));
        assert!(short.settings().time_limit <= Duration::from_millis(10));
        let long = SubRun::inside(
            outer.ctx(),
            &p,
            settings(3600),
            Some(Duration::from_secs(3600)),
        );
        let rest = SubRun::inside(outer.ctx(), &p, settings(3600), None);
        assert_eq!(long.ctx().deadline(), outer.ctx().deadline());
        assert_eq!(rest.ctx().deadline(), outer.ctx().deadline());
        // The outermost run reserves its result line's time with a new incumbent: the
        // sub-runs' deadlines come earlier with its own.
        let before = outer.ctx().deadline();
        outer.ctx().offer(plan);
        assert!(outer.ctx().deadline() < before);
        assert_eq!(long.ctx().deadline(), outer.ctx().deadline());
        assert_eq!(rest.ctx().deadline(), outer.ctx().deadline());
    }

    #[test]
    fn cancelling_the_outer_run_stops_a_sub_run_and_its_own_end_does_not_stop_the_outer() {
        let (p, plan) = swap();
        let outer = SubRun::outermost(&p, settings(60), Arc::new(AtomicBool::new(false)));
        let first = SubRun::inside(outer.ctx(), &p, settings(60), None).ending_at_first_plan();
        let other = SubRun::inside(outer.ctx(), &p, settings(60), None);
        assert!(!first.ctx().should_stop());
        first.ctx().offer(plan.clone());
        assert!(first.ctx().should_stop(), "its first plan ends it");
        assert!(!outer.ctx().should_stop() && !other.ctx().should_stop());
        assert_eq!(outer.ctx().best_cost(), None, "its plan stays its own");
        let started = SubRun::inside(outer.ctx(), &p, settings(60), None).starting_from(plan);
        assert!(started.ctx().best_cost().is_some());
        assert!(!started.ctx().should_stop());
        outer.ctx().cancel();
        assert!(other.ctx().should_stop() && started.ctx().should_stop());
    }

    /// A solver that panics after counting something.
    struct Panicking;

    impl Solver for Panicking {
        fn declaration(&self) -> &crate::solver::Declaration {
            const PANICKING: crate::solver::Declaration =
                crate::solver::Declaration::new("panicking", "test solver");
            &PANICKING
        }
        fn solve(&self, _: &Problem, _: &Settings, ctx: &SolveContext) -> Result<(), SolveError> {
            ctx.record(&crate::solver::stats::SeqStats {
                orderings_tried: 1,
                seq_rejected: None,
            });
            panic!("at the {}", "disco")
        }
    }

    #[test]
    fn a_panic_is_an_internal_error_naming_the_solver_and_what_was_gathered_is_kept() {
        let (p, _) = swap();
        let outer = SubRun::outermost(&p, settings(60), Arc::new(AtomicBool::new(false)));
        let outcome = SubRun::inside(outer.ctx(), &p, settings(60), None).solve(&Panicking);
        assert_eq!(
            outcome.error,
            Some(SolveError::Internal(
                "panicking panicked: at the disco".into()
            ))
        );
        assert_eq!(outcome.stats["orderings_tried"], 1);
        assert!(!outer.ctx().should_stop(), "a sub-run's failure is its own");
    }
}
