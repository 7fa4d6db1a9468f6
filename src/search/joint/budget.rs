//! The limits every search of one solve shares, and the counters they report.
//!
//! A solve may run many searches (ID plans groups over and over), but the deadline, the
//! cancel flag and the expansion budget (`settings.max_iterations`) belong to the solve: one
//! [`Budget`] is threaded through all of them, polling the run's [`StopCheck`].

use crate::solver::stats::{JointStats, StoppedBy};
use crate::solver::{SolveContext, StopCheck};

/// Counters of a solve's searches, reported in `stats` as [`JointStats`].
#[derive(Clone, Copy, Debug, Default)]
pub struct JointCounters {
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

/// The limits every search of one solve shares — the run's termination condition as a
/// [`StopCheck`] (deadline, cancel, `settings.max_iterations` counting expansions) — plus the
/// counters and the closed set's growth estimate.
pub struct Budget<'r> {
    pub(super) ctx: &'r SolveContext,
    /// The run's termination condition; a search that foresees a closed-set growth would
    /// overrun its deadline stops it ([`StopCheck::stop`]).
    pub(super) stop: StopCheck<'r>,
    /// The most a closed-set growth has cost per slot: predicts the next one's cost.
    pub(super) grow_ns_per_slot: f64,
    /// What the searches did.
    pub stats: JointCounters,
}

impl<'r> Budget<'r> {
    /// The budget of a run, with at most `max_expansions` expansions in all.
    pub fn new(ctx: &'r SolveContext, max_expansions: Option<u64>) -> Budget<'r> {
        Budget {
            ctx,
            stop: StopCheck::new(ctx, max_expansions),
            grow_ns_per_slot: 2.0,
            stats: JointCounters::default(),
        }
    }

    /// The run.
    pub fn run(&self) -> &'r SolveContext {
        self.ctx
    }

    /// The termination condition, for searches that poll it themselves (the space-time
    /// planner counts its expansions on it).
    pub fn stop_check(&mut self) -> &mut StopCheck<'r> {
        &mut self.stop
    }

    /// Whether the run must stop (reads the clock now); sticky once true.
    pub fn stopped(&mut self) -> bool {
        self.stop.now()
    }

    /// Counts one unit of work (a generated move); true when the run must stop.
    #[inline(always)]
    pub(super) fn tick(&mut self) -> bool {
        self.stop.tick()
    }

    /// Counts one expansion; true when the run must stop.
    #[inline(always)]
    pub(super) fn expand(&mut self) -> bool {
        self.stats.expansions += 1;
        self.stop.iteration()
    }
    /// Records the counters in the run's `stats`, with `stopped_by` when a cap of the
    /// searches' own ended the solve.
    pub fn report(&self, stopped_by: Option<StoppedBy>) {
        let s = &self.stats;
        self.ctx.record(&JointStats {
            searches: s.searches,
            expansions: s.expansions,
            generated: s.generated,
            max_stored_states: s.max_stored,
            max_closed_set_mb: s.max_bytes >> 20,
            stopped_by,
        });
    }
}
