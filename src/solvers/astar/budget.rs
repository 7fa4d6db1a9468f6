//! The limits every search of one solve shares, and the counters they report.
//!
//! The one idea: a solve may run many searches (ID plans groups over and over), but the
//! deadline, the cancel flag and the expansion budget (`settings.max_iterations`) belong to
//! the solve. One [`Budget`] is threaded through all of them; it reads the clock only once
//! per 1024 units of work, so checking is cheap and the overshoot small.

use crate::solver::Run;

/// Counters of a solve's searches, reported in `stats`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Stats {
    /// Searches run.
    pub searches: u64,
    /// States expanded.
    pub expansions: u64,
    /// Successors generated (valid moves, before duplicate detection).
    pub generated: u64,
    /// The most states one search stored.
    pub max_stored: u64,
    /// The most bytes one search's closed set held.
    pub max_bytes: u64,
}

/// The limits every search of one solve shares: the run's deadline and cancel flag, and the
/// expansion budget (`settings.max_iterations`).
pub struct Budget<'r> {
    pub(super) run: &'r Run,
    expansions_left: u64,
    ticks: u32,
    pub(super) stopped: bool,
    /// The most a closed-set growth has cost per slot: predicts the next one's cost.
    pub(super) grow_ns_per_slot: f64,
    /// What the searches did.
    pub stats: Stats,
}

/// Clock reads happen once per this many units of work (an expansion or a generated move,
/// tens of nanoseconds each), so a run overshoots its deadline by well under a millisecond.
const TICKS_PER_CHECK: u32 = 1024;

impl<'r> Budget<'r> {
    /// The budget of a run, with at most `max_expansions` expansions in all.
    pub fn new(run: &'r Run, max_expansions: Option<u64>) -> Budget<'r> {
        Budget {
            run,
            expansions_left: max_expansions.unwrap_or(u64::MAX),
            ticks: 0,
            stopped: false,
            grow_ns_per_slot: 2.0,
            stats: Stats::default(),
        }
    }

    /// The run.
    pub fn run(&self) -> &'r Run {
        self.run
    }

    /// Whether the run must stop; sticky once true.
    pub fn stopped(&mut self) -> bool {
        if !self.stopped && self.run.should_stop() {
            self.stopped = true;
        }
        self.stopped
    }

    #[inline(always)]
    pub(super) fn tick(&mut self) -> bool {
        self.ticks += 1;
        if self.ticks >= TICKS_PER_CHECK {
            self.ticks = 0;
            return self.stopped();
        }
        self.stopped
    }

    #[inline(always)]
    pub(super) fn expand(&mut self) -> bool {
        self.stats.expansions += 1;
        if self.expansions_left == 0 {
            self.stopped = true;
            return true;
        }
        self.expansions_left -= 1;
        self.tick()
    }

    /// Writes the counters into the run's `stats`.
    pub fn report(&self) {
        let s = &self.stats;
        self.run.set_stat("searches", s.searches);
        self.run.set_stat("expansions", s.expansions);
        self.run.set_stat("generated", s.generated);
        self.run.set_stat("max_stored_states", s.max_stored);
        self.run.set_stat("max_closed_set_mb", s.max_bytes >> 20);
    }
}
