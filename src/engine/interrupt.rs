//! Interrupting runs from outside (Ctrl-C, `kill`, a Python `KeyboardInterrupt`): every
//! in-flight solve is cancelled and no further task starts.
//!
//! An [`Interrupt`] records the first signal raised on it and raises the cancel flag of every
//! solve [`execute_with`](super::execute_with) has in flight under it. Each solve has a flag
//! of its own, because a run raises its own flag when it proves its answer, which must not
//! stop the others. A cancelled solve's result is not a result of its task (it was cut short,
//! not timed out), so the engine drops it: `--resume` solves it again.
//!
//! Signals are per process, so the command line's runs share one, [`Interrupt::process`]
//! ([`interrupt`] and [`interrupted`] are its shorthands); it stays raised, since the process
//! is ending. A caller that goes on after an interrupt (a Python session after Ctrl-C) gives
//! each run an [`Interrupt`] of its own, so the next run starts unraised.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};

use parking_lot::Mutex;

/// The interrupt state of one or more runs: the signal that interrupted them, if any, and
/// the cancel flags of their solves in flight.
#[derive(Debug, Default)]
pub struct Interrupt {
    signal: AtomicI32,
    in_flight: Mutex<Vec<Arc<AtomicBool>>>,
}

static PROCESS: Interrupt = Interrupt::new();

impl Interrupt {
    /// An interrupt not yet raised, with no solve in flight.
    pub const fn new() -> Interrupt {
        Interrupt {
            signal: AtomicI32::new(0),
            in_flight: Mutex::new(Vec::new()),
        }
    }

    /// The process's interrupt, which the command line's signal handler raises and
    /// [`execute`](super::execute) runs under.
    pub fn process() -> &'static Interrupt {
        &PROCESS
    }

    /// Raises it: `signal` (e.g. 2 for SIGINT, 15 for SIGTERM; 0 counts as 1) is recorded
    /// and every solve in flight is cancelled. Later raises change nothing.
    pub fn raise(&self, signal: i32) {
        if self
            .signal
            .compare_exchange(0, signal.max(1), Ordering::SeqCst, Ordering::SeqCst)
            .is_ok()
        {
            for flag in self.in_flight.lock().iter() {
                flag.store(true, Ordering::SeqCst);
            }
        }
    }

    /// The signal it was raised with, if any.
    pub fn signal(&self) -> Option<i32> {
        match self.signal.load(Ordering::SeqCst) {
            0 => None,
            s => Some(s),
        }
    }

    /// A new solve's cancel flag, raised while the guard lives if this is raised (already
    /// raised when it was before).
    pub(super) fn register(&self) -> InFlight<'_> {
        let flag = Arc::new(AtomicBool::new(false));
        let mut all = self.in_flight.lock();
        // Checked under the lock: a raise either sees this flag or is seen here.
        flag.store(self.signal().is_some(), Ordering::SeqCst);
        all.push(flag.clone());
        InFlight { owner: self, flag }
    }
}

/// Interrupts the process's runs ([`Interrupt::process`]): `signal` is recorded and every
/// solve in flight is cancelled. Later interrupts change nothing.
pub fn interrupt(signal: i32) {
    PROCESS.raise(signal);
}

/// The signal that interrupted the process's runs, if any.
pub fn interrupted() -> Option<i32> {
    PROCESS.signal()
}

/// A solve's cancel flag, registered with an [`Interrupt`] while the guard lives.
pub(super) struct InFlight<'a> {
    owner: &'a Interrupt,
    /// The flag the solve polls.
    pub flag: Arc<AtomicBool>,
}

impl Drop for InFlight<'_> {
    fn drop(&mut self) {
        let mut all = self.owner.in_flight.lock();
        if let Some(i) = all.iter().position(|f| Arc::ptr_eq(f, &self.flag)) {
            all.swap_remove(i);
        }
    }
}
