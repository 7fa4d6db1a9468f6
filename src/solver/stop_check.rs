//! [`StopCheck`]: the one way a search polls its solve's termination condition
//! ([`super::termination`]), cheap enough for its innermost loop.

use std::time::Instant;

use super::SolveContext;

/// Work units between two clock reads of a [`StopCheck`]. A unit is one expansion, one
/// generated successor or one sampling iteration: tens to hundreds of nanoseconds, so a
/// search reads the clock every few tens of microseconds and overshoots its deadline by far
/// less than a millisecond.
pub const CHECK_EVERY: u32 = 256;

/// The termination condition as one search sees it: the run's deadline and flags, read once
/// per [`CHECK_EVERY`] units of work, the iteration cap (see [`super::termination`]), and
/// optionally an earlier deadline of the search's own ([`StopCheck::until`]: a phase given
/// part of the run's time). Once it says stop it keeps saying so.
pub struct StopCheck<'r> {
    ctx: &'r SolveContext,
    ticks: u32,
    iterations_left: u64,
    /// A deadline of this search's own, earlier than the run's.
    until: Option<Instant>,
    stopped: bool,
}

impl<'r> StopCheck<'r> {
    /// A check of `ctx`, allowing at most `max_iterations` calls of [`StopCheck::iteration`].
    pub fn new(ctx: &'r SolveContext, max_iterations: Option<u64>) -> StopCheck<'r> {
        StopCheck {
            ctx,
            ticks: 0,
            iterations_left: max_iterations.unwrap_or(u64::MAX),
            until: None,
            stopped: false,
        }
    }

    /// This check, also stopping at `deadline` when that comes before the run's.
    pub fn until(mut self, deadline: Instant) -> StopCheck<'r> {
        self.until = Some(self.until.map_or(deadline, |u| u.min(deadline)));
        self
    }

    /// The solve being checked.
    pub fn ctx(&self) -> &'r SolveContext {
        self.ctx
    }

    /// When the search must end: the run's deadline, or this check's own when earlier.
    pub fn deadline(&self) -> Instant {
        let run = self.ctx.deadline();
        self.until.map_or(run, |u| u.min(run))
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

    /// Reads the clock and the flags now. True: stop.
    pub fn now(&mut self) -> bool {
        if !self.stopped
            && (self.ctx.should_stop() || self.until.is_some_and(|u| Instant::now() >= u))
        {
            self.stopped = true;
        }
        self.stopped
    }

    /// Stops the search: every later poll says stop. For a search that foresees that its
    /// next step would overrun [`StopCheck::deadline`] (the joint searches' closed-set growth).
    pub fn stop(&mut self) {
        self.stopped = true;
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

#[cfg(test)]
mod tests {
    use std::sync::Arc;
    use std::time::Duration;

    use super::*;
    use crate::model::{Grid, Instance, Problem};
    use crate::solver::Settings;

    fn ctx() -> SolveContext {
        let grid = Arc::new(Grid::new(2, 1, |_, _| true));
        let inst = Instance::from_coords("one", grid, &[([0, 0], [1, 0])], 0.5).unwrap();
        let settings = Settings {
            time_limit: Duration::from_secs(60),
            ..Settings::default()
        };
        SolveContext::new(&Problem::new(inst), &settings, Default::default())
    }

    #[test]
    fn an_earlier_deadline_of_its_own_stops_the_check_and_not_the_run() {
        let ctx = ctx();
        let soon = Instant::now() + Duration::from_millis(1);
        let mut check = StopCheck::new(&ctx, None).until(soon);
        assert_eq!(check.deadline(), soon);
        let later = StopCheck::new(&ctx, None).until(ctx.deadline() + Duration::from_secs(1));
        assert_eq!(
            later.deadline(),
            ctx.deadline(),
            "never later than the run's"
        );
        std::thread::sleep(Duration::from_millis(2));
        assert!(check.now() && check.tick(), "stopped, and it stays stopped");
        assert!(!ctx.should_stop());
        assert!(!StopCheck::new(&ctx, None).now());
    }

    #[test]
    fn a_search_that_stops_itself_stays_stopped() {
        let ctx = ctx();
        let mut check = StopCheck::new(&ctx, Some(10));
        assert!(!check.iteration());
        check.stop();
        assert!(check.stopped() && check.tick() && check.now());
        assert!(!check.capped() && !ctx.should_stop());
    }
}
