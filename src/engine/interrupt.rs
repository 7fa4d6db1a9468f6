//! Interrupting a run from outside (Ctrl-C, `kill`): every in-flight solve is cancelled and no
//! further task starts.
//!
//! Signals are per process, so this state is too: [`interrupt`] records the signal and raises
//! the cancel flag of every solve [`execute`](super::execute) has in flight. Each solve has
//! a flag of its own, because a run raises its own flag when it proves its answer, which
//! must not stop the others. A cancelled solve's result is not a result of its task (it was
//! cut short, not timed out), so the engine drops it: `--resume` solves it again.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};

use parking_lot::Mutex;

static SIGNAL: AtomicI32 = AtomicI32::new(0);
static IN_FLIGHT: Mutex<Vec<Arc<AtomicBool>>> = Mutex::new(Vec::new());

/// Interrupts the process's runs: `signal` (e.g. 2 for SIGINT, 15 for SIGTERM) is recorded
/// and every solve in flight is cancelled. Later interrupts change nothing.
pub fn interrupt(signal: i32) {
    if SIGNAL
        .compare_exchange(0, signal.max(1), Ordering::SeqCst, Ordering::SeqCst)
        .is_ok()
    {
        for flag in IN_FLIGHT.lock().iter() {
            flag.store(true, Ordering::SeqCst);
        }
    }
}

/// The signal that interrupted the process's runs, if any.
pub fn interrupted() -> Option<i32> {
    match SIGNAL.load(Ordering::SeqCst) {
        0 => None,
        s => Some(s),
    }
}

/// A solve's cancel flag, raised by [`interrupt`] while the guard lives.
pub(super) struct InFlight(pub Arc<AtomicBool>);

impl InFlight {
    /// A new flag, already raised when the process was interrupted before.
    pub fn register() -> InFlight {
        let flag = Arc::new(AtomicBool::new(false));
        let mut all = IN_FLIGHT.lock();
        // Checked under the lock: an interrupt either sees this flag or is seen here.
        flag.store(interrupted().is_some(), Ordering::SeqCst);
        all.push(flag.clone());
        InFlight(flag)
    }
}

impl Drop for InFlight {
    fn drop(&mut self) {
        let mut all = IN_FLIGHT.lock();
        if let Some(i) = all.iter().position(|f| Arc::ptr_eq(f, &self.0)) {
            all.swap_remove(i);
        }
    }
}
