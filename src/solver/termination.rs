//! When a solve ends: the termination condition every solver polls, written once.
//!
//! A solve ends at the first of:
//!
//! - **the deadline**: `start + Settings::time_limit`, the wall-clock limit of the whole solve
//!   (restarts and portfolio members included) up to its result line, less the time that
//!   line will take to finish once the search stops (checking, converting and writing out
//!   the incumbent: see [`Termination::reserve`]). A sub-run's deadline is the end of its
//!   share of that time and never later than its outer run's ([`Termination::inside`],
//!   [`super::subrun`]);
//! - **the cancel flag**: an `Arc<AtomicBool>` shared with whoever may stop the solve from
//!   outside (Ctrl-C, a front end shutting down, a portfolio whose member has proved the
//!   optimum). Proving a plan optimal or the instance infeasible raises it too, so every
//!   thread working on the solve stops at its next poll;
//! - **the run's own end**: a run told to stop at its first plan (a portfolio member's first
//!   plan, LNS's warm start) ends when a plan is offered, without touching the shared flag;
//! - **the caps**, which bound work rather than time: `Settings::max_iterations` counts
//!   [`StopCheck::iteration`](super::StopCheck::iteration) calls — one expansion of a search, one iteration of a
//!   sampler — per search; `Settings::max_nodes` caps the nodes one search stores (its closed
//!   set, its constraint tree or its sampling tree), checked by the search against its own
//!   store; the joint-state searches cap themselves at 4 000 000 states when it is unset.
//!   Reaching a cap ends the search as if the deadline had passed (`stats.stopped_by` says
//!   which cap): the best plan so far is the answer.
//!
//! Searches poll through a [`StopCheck`](super::StopCheck), which reads the clock once per
//! [`CHECK_EVERY`](super::CHECK_EVERY) units of work ([`super::stop_check`]); a phase given
//! part of the run's time polls a check with an earlier deadline of its own
//! ([`StopCheck::until`](super::StopCheck::until): LaCAM's guide paths get half the time
//! left), and a search that foresees its next step would overrun the deadline stops its check
//! ([`StopCheck::stop`](super::StopCheck::stop): a joint search's closed-set growth). Code
//! between coarse steps (one agent order, one restart, one distance table) may call
//! [`crate::solver::SolveContext::should_stop`] directly. That is the whole protocol: no
//! solver has its own polling interval, its own deadline comparison or its own meaning of a
//! cap.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// The clock and flags of one run: when it began, when it must end, and what can end it early.
pub struct Termination {
    start: Instant,
    limit: Arc<Limit>,
    cancel: Arc<AtomicBool>,
    ended: AtomicBool,
}

/// When a run's search must end: its own end, less the time it reserves for finishing its
/// result line, and never after the run it is part of (see [`Termination::inside`]). Shared
/// by `Arc` with the runs inside it, so that the reserve an outer run grows with every new
/// incumbent brings its sub-runs' deadlines earlier too.
struct Limit {
    start: Instant,
    /// When the run must be over: `start + limit`, or the end of a sub-run's slice.
    end: Instant,
    /// Nanoseconds before `end` at which the search must stop so that checking and writing
    /// out the incumbent ends by then (see [`Termination::reserve`]).
    reserve_ns: AtomicU64,
    outer: Option<Arc<Limit>>,
}

impl Limit {
    #[inline]
    fn deadline(&self) -> Instant {
        let reserve = Duration::from_nanos(self.reserve_ns.load(Ordering::Relaxed));
        let own = self
            .end
            .checked_sub(reserve)
            .map_or(self.start, |d| d.max(self.start));
        match &self.outer {
            Some(outer) => own.min(outer.deadline()),
            None => own,
        }
    }
}

/// `start + duration`, or a century later when `Instant` cannot hold that: a limit beyond
/// what it can hold is no limit, and a century is as good.
fn after(start: Instant, duration: Duration) -> Instant {
    start
        .checked_add(duration)
        .unwrap_or_else(|| start + Duration::from_secs(100 * 365 * 86_400))
}

impl Termination {
    /// A condition that begins now and ends at `start + limit` or when `cancel` is raised.
    pub fn new(limit: Duration, cancel: Arc<AtomicBool>) -> Termination {
        Termination::started_at(Instant::now(), limit, cancel)
    }

    /// A condition that began at `start` (a task's start, before its instance was loaded:
    /// loading counts against the limit) and ends at `start + limit` or when `cancel` is
    /// raised.
    pub fn started_at(start: Instant, limit: Duration, cancel: Arc<AtomicBool>) -> Termination {
        Termination {
            start,
            limit: Arc::new(Limit {
                start,
                end: after(start, limit),
                reserve_ns: AtomicU64::new(0),
                outer: None,
            }),
            cancel,
            ended: AtomicBool::new(false),
        }
    }

    /// A condition for a run inside `outer`'s, beginning now: it ends at the end of `slice`
    /// (`None`: the rest of `outer`'s time) or at `outer`'s deadline, whichever comes first —
    /// and `outer`'s deadline as it is at each poll, so it follows `outer`'s reserve —, or
    /// when `outer`'s cancel flag is raised. Ending it ([`Termination::end`]) leaves `outer`
    /// running.
    pub fn inside(outer: &Termination, slice: Option<Duration>) -> Termination {
        let start = Instant::now();
        let end = match slice {
            Some(slice) => after(start, slice).min(outer.deadline()),
            None => outer.deadline(),
        };
        Termination {
            start,
            limit: Arc::new(Limit {
                start,
                end,
                reserve_ns: AtomicU64::new(0),
                outer: Some(outer.limit.clone()),
            }),
            cancel: outer.cancel.clone(),
            ended: AtomicBool::new(false),
        }
    }

    /// When the run began.
    pub fn start(&self) -> Instant {
        self.start
    }

    /// When the search must end: the time limit's end, less the time reserved for
    /// finishing the result line (see [`Termination::reserve`]), but never before the start,
    /// nor after the deadline of the run this one is inside.
    #[inline]
    pub fn deadline(&self) -> Instant {
        self.limit.deadline()
    }

    /// Sets the time the result line needs after the search: validating the incumbent,
    /// converting it and writing it out grow with its cells, and a plan of tens of millions of
    /// cells takes seconds, so the search stops that much before the time limit ends.
    pub fn reserve(&self, finish: Duration) {
        let ns = u64::try_from(finish.as_nanos()).unwrap_or(u64::MAX);
        self.limit.reserve_ns.store(ns, Ordering::Relaxed);
    }

    /// Milliseconds since the run began.
    pub fn elapsed_ms(&self) -> f64 {
        self.start.elapsed().as_secs_f64() * 1e3
    }

    /// Whether the run must stop now. Costs a clock read: searches call it through a
    /// [`StopCheck`](super::StopCheck).
    #[inline]
    pub fn should_stop(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
            || self.ended.load(Ordering::Relaxed)
            || Instant::now() >= self.deadline()
    }

    /// Raises the shared cancel flag: every run sharing it stops.
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// Ends this run only; runs sharing its cancel flag go on.
    pub fn end(&self) {
        self.ended.store(true, Ordering::Relaxed);
    }
}
