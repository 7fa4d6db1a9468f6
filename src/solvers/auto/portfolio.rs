//! The portfolio's coordinator: first plans, members on their threads or in time slices,
//! improvements forwarded between their runs, proofs collected.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use serde_json::{Map, Value};

use super::Member;
use crate::model::Problem;
use crate::solver::{Proof, Settings, SolveContext, SolveError, round_ms};

/// How often the coordinator forwards improvements between the members' runs.
const POLL: Duration = Duration::from_millis(1);

/// Runs `members` as a portfolio into `run` (see the module docs); `skipped` lists the
/// members left out and why.
pub(super) fn portfolio(
    problem: &Problem,
    settings: &Settings,
    run: &SolveContext,
    members: &[Member],
    skipped: Map<String, Value>,
    slice_ms: u64,
) -> Result<(), SolveError> {
    run.set_stat(
        "members",
        members.iter().map(|m| m.solver.name()).collect::<Vec<_>>(),
    );
    if !skipped.is_empty() {
        run.set_stat("skipped", skipped);
    }
    if members.is_empty() {
        return Err(SolveError::Unsupported(
            "auto: none of its members can run with these settings".into(),
        ));
    }
    let mut p = Portfolio {
        problem,
        run,
        best_by: None,
        proved_by: None,
        errors: Map::new(),
    };
    let limit = settings.time_limit;
    let first_slice = match slice_ms {
        0 => (limit / 64).max(Duration::from_millis(5)),
        ms => Duration::from_millis(ms),
    };
    for m in members.iter().filter(|m| m.caps.fast_first_plan) {
        if run.should_stop() {
            break;
        }
        p.first_plan(m, first_slice);
    }
    let workers = match settings.threads {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        t => t,
    };
    run.set_stat("workers", workers.min(members.len()) as u64);
    // The optimal searches go first, so that they may stop the others with a proof (and,
    // in time slices, so that the round the deadline cuts short still gives them their
    // longest slices; a first plan is the incumbent already).
    let mut order: Vec<&Member> = members.iter().collect();
    order.sort_by_key(|m| !m.caps.proves_optimality);
    if run.should_stop() {
        // A first plan met the lower bound.
    } else if settings.max_iterations.is_some() {
        run.set_stat("mode", "sequential");
        run.set_stat("workers", 1u64);
        for m in order {
            if run.should_stop() {
                break;
            }
            p.run_batch(&[(m, 0)], run.deadline());
        }
    } else if workers >= members.len() {
        run.set_stat("mode", "concurrent");
        let batch: Vec<(&Member, u64)> = members.iter().map(|m| (m, 0)).collect();
        p.run_batch(&batch, run.deadline());
    } else {
        run.set_stat("mode", "sliced");
        run.set_stat("first_slice_ms", first_slice.as_secs_f64() * 1e3);
        p.sliced(order, workers, first_slice);
    }
    if let Some(by) = p.best_by {
        run.set_stat("best_by", by);
    }
    if run.proof() == Proof::Optimal && p.proved_by.is_none() {
        p.proved_by = Some("lower_bound");
    }
    if let Some(by) = p.proved_by {
        run.set_stat("proved_by", by);
    }
    if !p.errors.is_empty() {
        run.set_stat("member_errors", p.errors);
    }
    Ok(())
}

/// How one member's run in a batch went.
struct BatchOutcome {
    /// It ended on its own before its deadline without a proof: nothing more to give.
    done_early: bool,
    /// It gave the portfolio a plan cheaper than the incumbent.
    improved: bool,
}

/// The coordinator's view of one portfolio solve.
struct Portfolio<'a> {
    problem: &'a Problem,
    run: &'a SolveContext,
    best_by: Option<&'static str>,
    proved_by: Option<&'static str>,
    errors: Map<String, Value>,
}

impl Portfolio<'_> {
    /// A sub-run of `member` ending at `deadline`, sharing the cancel flag and starting from
    /// the incumbent. `round` varies the seed of a re-run member.
    fn sub_run(&self, member: &Member, round: u64, deadline: Instant) -> (SolveContext, Settings) {
        let mut s = member.settings.clone();
        s.time_limit = deadline.saturating_duration_since(Instant::now());
        s.seed = s.seed.wrapping_add(round);
        let sub = SolveContext::new(self.problem, &s, self.run.cancel_flag().clone());
        if let Some(plan) = self.run.best_plan()
            && self.run.objective_of(&plan) > self.run.lower_bound()
        {
            sub.offer(plan);
        }
        (sub, s)
    }

    /// `member`'s first plan, found on the calling thread by its own search on a run that
    /// ends at its first plan, is offered to the portfolio. Once there is an incumbent, the
    /// search gets at most `slice` (without an iteration cap): a "fast" first plan that is
    /// not fast on this instance (pp's on a crowded map) must not eat the improvers' time.
    fn first_plan(&mut self, member: &Member, slice: Duration) {
        let mut s = member.settings.clone();
        let mut deadline = self.run.deadline();
        if self.run.best_cost().is_some() && s.max_iterations.is_none() {
            deadline = deadline.min(Instant::now() + slice);
        }
        s.time_limit = deadline.saturating_duration_since(Instant::now());
        let sub = SolveContext::new(self.problem, &s, self.run.cancel_flag().clone())
            .ending_at_first_plan();
        let name = member.solver.name();
        let outcome = catch_unwind(AssertUnwindSafe(|| {
            member.solver.solve(self.problem, &s, &sub)
        }));
        if !matches!(outcome, Ok(Ok(()))) {
            // Its error is recorded when it runs as a member.
            return;
        }
        if let Some(plan) = sub.best_plan()
            && self.run.offer_tagged(plan, name)
        {
            self.best_by = Some(name);
            if self.run.proof() == Proof::Optimal {
                self.proved_by = Some(name);
            }
        }
    }

    /// Members in `active` take turns in time slices, at most `workers` at once (see the
    /// module docs): a member's slice starts at `first` and doubles every round, except an
    /// anytime member's that improved nothing in its last slice, which stays as it was, so
    /// the members that pay on this instance get the time.
    fn sliced(&mut self, mut active: Vec<&Member>, workers: usize, first: Duration) {
        let run = self.run;
        let mut slices: Vec<Duration> = vec![first; active.len()];
        let mut round = 0u64;
        'rounds: while !run.should_stop() && !active.is_empty() {
            if active.len() <= workers {
                // The members left fit the threads: no more turns, all run to the end.
                run.set_stat("concurrent_from_ms", round_ms(run.elapsed_ms()));
                let batch: Vec<(&Member, u64)> = active.iter().map(|&m| (m, round)).collect();
                self.run_batch(&batch, run.deadline());
                break;
            }
            let mut finished = Vec::new();
            for (k0, chunk) in active.chunks(workers).enumerate() {
                let at = k0 * workers;
                let longest = slices[at..at + chunk.len()].iter().max().copied();
                let deadline = (Instant::now() + longest.unwrap_or(first)).min(run.deadline());
                let batch: Vec<(&Member, u64)> = chunk.iter().map(|&m| (m, round)).collect();
                for (k, out) in self.run_batch(&batch, deadline).into_iter().enumerate() {
                    if out.done_early {
                        finished.push(chunk[k].solver.name());
                    }
                    if out.improved || !chunk[k].caps.anytime {
                        slices[at + k] *= 2;
                    }
                }
                run.add_stat("slices", chunk.len() as u64);
                if run.should_stop() {
                    break 'rounds;
                }
            }
            let mut keep = active.iter().map(|m| !finished.contains(&m.solver.name()));
            slices.retain(|_| keep.next().unwrap_or(true));
            active.retain(|m| !finished.contains(&m.solver.name()));
            round += 1;
        }
    }

    /// Offers every sub-run's improvement to the portfolio and the portfolio's incumbent to
    /// every sub-run that lacks it.
    /// `improved` records, per member, whether it has given the portfolio a plan.
    fn forward(
        &mut self,
        subs: &[(SolveContext, Settings)],
        members: &[(&Member, u64)],
        improved: &mut [bool],
    ) {
        for (((sub, _), (m, _)), gave) in subs.iter().zip(members).zip(improved) {
            if let Some(c) = sub.best_cost()
                && self.run.best_cost().is_none_or(|b| c < b)
                && let Some(plan) = sub.best_plan()
                && self.run.offer_tagged(plan, m.solver.name())
            {
                self.best_by = Some(m.solver.name());
                *gave = true;
            }
        }
        // A plan at the lower bound has stopped everyone: passing it on would only make the
        // other sub-runs claim its proof.
        if let Some(best) = self.run.best_cost()
            && best > self.run.lower_bound()
        {
            for (sub, _) in subs {
                if sub.best_cost().is_none_or(|c| c > best)
                    && let Some(plan) = self.run.best_plan()
                {
                    sub.offer(plan);
                }
            }
        }
    }

    /// Runs `batch` concurrently, each member on its own thread until `deadline` (or the
    /// shared stop), forwarding improvements. Returns, per member, how its run went.
    fn run_batch(&mut self, batch: &[(&Member, u64)], deadline: Instant) -> Vec<BatchOutcome> {
        let mut improved = vec![false; batch.len()];
        let subs: Vec<(SolveContext, Settings)> = batch
            .iter()
            .map(|&(m, round)| self.sub_run(m, round, deadline))
            .collect();
        let done: Vec<AtomicBool> = batch.iter().map(|_| AtomicBool::new(false)).collect();
        let problem = self.problem;
        let outcomes: Vec<Result<Result<(), SolveError>, String>> = std::thread::scope(|scope| {
            let handles: Vec<_> = batch
                .iter()
                .zip(&subs)
                .zip(&done)
                .map(|((&(m, _), (sub, s)), flag)| {
                    scope.spawn(move || {
                        let r = catch_unwind(AssertUnwindSafe(|| m.solver.solve(problem, s, sub)))
                            .map_err(|p| {
                                p.downcast_ref::<String>()
                                    .cloned()
                                    .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                                    .unwrap_or_else(|| "(no message)".into())
                            });
                        flag.store(true, Ordering::Release);
                        r
                    })
                })
                .collect();
            while !done.iter().all(|d| d.load(Ordering::Acquire)) {
                std::thread::sleep(POLL);
                self.forward(&subs, batch, &mut improved);
            }
            handles
                .into_iter()
                .map(|h| {
                    h.join()
                        .unwrap_or_else(|_| Err("member thread panicked".into()))
                })
                .collect()
        });
        self.forward(&subs, batch, &mut improved);
        let mut early = Vec::with_capacity(batch.len());
        for (((m, _), (sub, _)), outcome) in batch.iter().zip(&subs).zip(outcomes) {
            let name = m.solver.name();
            let failed = match outcome {
                Ok(Ok(())) => false,
                Ok(Err(e)) => {
                    self.errors.insert(name.into(), e.to_string().into());
                    true
                }
                Err(panic) => {
                    self.errors
                        .insert(name.into(), format!("panicked: {panic}").into());
                    true
                }
            };
            match sub.proof() {
                Proof::Optimal if self.proved_by.is_none() => {
                    self.proved_by = Some(name);
                    self.run.prove_optimal();
                }
                Proof::Infeasible if self.run.best_cost().is_none() => {
                    self.proved_by = Some(name);
                    self.run.prove_infeasible();
                }
                Proof::Infeasible => {
                    self.errors.insert(
                        name.into(),
                        "claimed infeasibility although a plan is known".into(),
                    );
                }
                _ => {}
            }
            // A failed member is not run again either.
            early.push(BatchOutcome {
                done_early: failed || (!sub.should_stop() && sub.proof() == Proof::None),
                improved: false,
            });
        }
        for (out, gave) in early.iter_mut().zip(improved) {
            out.improved = gave;
        }
        early
    }
}
