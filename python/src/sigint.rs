//! Ctrl-C during a solve on Python's main thread, with no second thread: while the solve
//! runs, SIGINT's handler is one that raises the solve's cancel flag; afterwards Python's
//! handler is put back and, if SIGINT came, Python is told (`PyErr_SetInterrupt`), so its own
//! handler raises `KeyboardInterrupt` (or whatever the program installed).
//!
//! Why not always a solving thread and a waiting one ([`super::solve`]'s `wait`): handing each
//! solve to another thread and back costs two thread wake-ups, which on a loaded machine took
//! 0.5–1 ms a call — more than a small solve itself (docs/reports/2026-12-22-python). Linux
//! only, where the main thread is told by its id; elsewhere, and off the main thread, the
//! caller falls back to the waiting thread.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

use pyo3::prelude::*;

/// The cancel flag of the main thread's solve (one at a time: the main thread runs them in
/// turn), reachable from the signal handler.
static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();
/// Whether SIGINT came during the solve.
static SEEN: AtomicBool = AtomicBool::new(false);

/// The handler while a solve runs: two atomic stores, all a signal handler may safely do.
extern "C" fn on_sigint(_: libc::c_int) {
    SEEN.store(true, Ordering::SeqCst);
    if let Some(flag) = FLAG.get() {
        flag.store(true, Ordering::SeqCst);
    }
}

/// Runs `work` with its cancel flag on this thread, the GIL released and Ctrl-C raising the
/// flag; `None` (nothing run) when this is not the process's main thread or SIGINT is not
/// Python's to handle (ignored, or left at the default).
pub fn solve_here<T>(
    py: Python<'_>,
    work: impl FnOnce(Arc<AtomicBool>) -> T + Send,
) -> Option<PyResult<std::thread::Result<T>>>
where
    T: Send,
{
    // SAFETY: getpid and gettid only return ids; the main thread's id is the process's.
    if unsafe { libc::gettid() != libc::getpid() } {
        return None;
    }
    // SAFETY: a zeroed sigaction is a valid value (no handler, empty mask, no flags), which
    // the kernel overwrites with the current one; the null `act` changes nothing.
    let mut python: libc::sigaction = unsafe { std::mem::zeroed() };
    if unsafe { libc::sigaction(libc::SIGINT, std::ptr::null(), &mut python) } != 0
        || python.sa_sigaction == libc::SIG_IGN
        || python.sa_sigaction == libc::SIG_DFL
    {
        return None;
    }
    let flag = FLAG
        .get_or_init(|| Arc::new(AtomicBool::new(false)))
        .clone();
    // A solve raises its own flag when it proves its answer: each starts with it lowered.
    flag.store(false, Ordering::SeqCst);
    SEEN.store(false, Ordering::SeqCst);
    // SAFETY: as above, zeroed is a valid sigaction; `on_sigint` is an `extern "C"
    // fn(c_int)` that only stores to atomics (async-signal-safe), and stays valid for the
    // process's life. The mask is emptied with sigemptyset before use.
    let mut ours: libc::sigaction = unsafe { std::mem::zeroed() };
    ours.sa_sigaction = on_sigint as *const () as libc::sighandler_t;
    ours.sa_flags = libc::SA_RESTART;
    unsafe {
        libc::sigemptyset(&mut ours.sa_mask);
        libc::sigaction(libc::SIGINT, &ours, std::ptr::null_mut());
    }
    let out = py.detach(|| std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| work(flag))));
    // SAFETY: `python` is the sigaction read above, put back as it was.
    unsafe {
        libc::sigaction(libc::SIGINT, &python, std::ptr::null_mut());
    }
    if SEEN.swap(false, Ordering::SeqCst) {
        // SAFETY: PyErr_SetInterrupt only marks SIGINT as arrived for Python, which runs its
        // handler at the check below; the GIL is held here.
        unsafe { pyo3::ffi::PyErr_SetInterrupt() };
        if let Err(e) = py.check_signals() {
            return Some(Err(e));
        }
    }
    Some(Ok(out))
}
