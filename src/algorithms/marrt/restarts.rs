//! How one solve's restarts run side by side: the batch boundaries where restarts share their
//! plans deterministically ([`Rounds`]), and the helper threads' low priority
//! ([`spare_cpu_only`]).

use std::time::Duration;

use parking_lot::{Condvar, Mutex};

use crate::model::Plan;
use crate::solver::SolveContext;

/// The batch boundaries of restarts that share their plans deterministically: every restart
/// arrives with its batch's plan; the last to arrive offers them all in restart order and
/// releases the others with the new best cost.
pub struct Rounds {
    state: Mutex<RoundState>,
    turn: Condvar,
}

struct RoundState {
    round: u64,
    active: usize,
    arrived: usize,
    leaving: usize,
    found: Vec<Option<Plan>>,
}

impl Rounds {
    /// The boundaries of `restarts` restarts, all active, none arrived.
    pub fn new(restarts: usize) -> Rounds {
        Rounds {
            state: Mutex::new(RoundState {
                round: 0,
                active: restarts,
                arrived: 0,
                leaving: 0,
                found: vec![None; restarts],
            }),
            turn: Condvar::new(),
        }
    }

    /// Ends a batch for one worker's restarts (`(restart, plan, done)` each) and returns the
    /// cost the next batch prunes against.
    pub fn end_round(
        &self,
        ctx: &SolveContext,
        deposits: &mut Vec<(usize, Option<Plan>, bool)>,
    ) -> u64 {
        let mut s = self.state.lock();
        for (r, plan, done) in deposits.drain(..) {
            if plan.is_some() {
                s.found[r] = plan;
            }
            s.arrived += 1;
            s.leaving += usize::from(done);
        }
        if s.arrived >= s.active {
            for f in s.found.iter_mut() {
                if let Some(p) = f.take() {
                    ctx.offer(p);
                }
            }
            s.active -= s.leaving.min(s.active);
            s.leaving = 0;
            s.arrived = 0;
            s.round += 1;
            self.turn.notify_all();
        } else {
            let round = s.round;
            // A worker that died (a panic is caught by `solve`) never arrives: once the run
            // must stop, the others stop waiting for it.
            while s.round == round {
                let waited = self.turn.wait_for(&mut s, Duration::from_millis(5));
                if waited.timed_out() && ctx.should_stop() {
                    break;
                }
            }
        }
        ctx.best_cost().unwrap_or(u64::MAX)
    }
}

/// Gives the calling thread the lowest scheduling priority (nice 19) on Linux, where the nice
/// value belongs to a thread; elsewhere it does nothing.
///
/// A helper thread of live sharing calls it so that it runs on spare CPU only. On an idle
/// machine it still gets a core of its own. On a loaded one its CPU would otherwise come out
/// of the calling thread's: Linux shares the CPU between sessions (autogroups), so a solve's
/// two threads together got no more CPU than one had alone, and the calling thread's first
/// plans came later (`docs/reports/2026-12-16-marrt-ismarrt/`, "Two threads"). Batch sharing
/// never calls it: every restart waits for the slowest at each boundary.
pub fn spare_cpu_only() {
    #[cfg(target_os = "linux")]
    // SAFETY: `setpriority` reads only its three integer arguments; on Linux `who = 0` with
    // `PRIO_PROCESS` names the calling thread. A failure leaves the priority as it was, which
    // is harmless, so its result is not needed.
    unsafe {
        libc::setpriority(libc::PRIO_PROCESS, 0, 19);
    }
}
