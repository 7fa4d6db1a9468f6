//! The portfolio's coordinator: first plans, members on their threads or in time slices,
//! improvements forwarded between their runs, proofs collected.

use std::collections::BTreeMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use super::Member;
use super::shares::Shares;
use crate::model::Problem;
use crate::solver::stats::AutoStats;
use crate::solver::{Incumbent, Proof, Settings, SolveContext, SolveError, SubRun};
use crate::units::round_ms;

/// How often the coordinator forwards improvements between the members' runs.
const POLL: Duration = Duration::from_millis(1);

/// Runs `members` as a portfolio into `ctx` (see the module docs); `skipped` lists the
/// members left out and why.
pub(super) fn portfolio(
    problem: &Problem,
    settings: &Settings,
    ctx: &SolveContext,
    members: &[Member],
    skipped: BTreeMap<&'static str, String>,
    slice_ms: u64,
    backoff: f64,
) -> Result<(), SolveError> {
    let stats = AutoStats {
        members: members.iter().map(|m| m.solver.name()).collect(),
        skipped: (!skipped.is_empty()).then_some(skipped),
        ..AutoStats::default()
    };
    if members.is_empty() {
        ctx.record(&stats);
        return Err(SolveError::Unsupported(
            "auto: none of its members can run with these settings".into(),
        ));
    }
    let mut p = Portfolio {
        problem,
        ctx,
        stats: AutoStats {
            time_ms_by: Some(BTreeMap::new()),
            turns_by: Some(BTreeMap::new()),
            ..stats
        },
    };
    let limit = settings.time_limit;
    let first_slice = match slice_ms {
        0 => (limit / 64).max(Duration::from_millis(5)),
        ms => Duration::from_millis(ms),
    };
    // The optimal searches go first, so that they may stop the others with a proof (and,
    // in time slices, so that the round the deadline cuts short still gives them their
    // longest slices; a first plan is the incumbent already).
    let mut order: Vec<&Member> = members.iter().collect();
    order.sort_by_key(|m| !m.caps.proves_optimality);
    let mut shares = Shares::new(order.len(), first_slice, backoff);
    for (k, m) in order.iter().enumerate() {
        if !matches!(m.caps.incumbent, Incumbent::WarmStarts(_)) {
            shares.starts_afresh(k);
        }
    }
    // The first plans' runs are the members' first turns when they take turns in slices.
    let mut first_turns: Vec<(usize, Duration, bool)> = Vec::new();
    let position = |m: &Member| {
        order
            .iter()
            .position(|o| std::ptr::eq(*o, m))
            .expect("a member")
    };
    // On a large instance the cheap configurations' first plans go before every other: the
    // defaults' first plans then refine it, or are cut at one slice.
    for m in members.iter() {
        let Some(cheap) = &m.at_scale else { continue };
        if ctx.should_stop() {
            break;
        }
        let start = Instant::now();
        let found = p.first_plan(m, cheap.clone(), first_slice);
        let used = start.elapsed();
        p.account(m, used);
        if found == FirstPlan::Cheaper && p.stats.first_plan_at_scale.is_none() {
            p.stats.first_plan_at_scale = Some(m.solver.name());
        }
        if found == FirstPlan::Cheaper {
            shares.gave(position(m), ctx.best_cost().unwrap_or(u64::MAX), used);
        }
        first_turns.push((position(m), used, found == FirstPlan::Cheaper));
    }
    for m in members.iter().filter(|m| m.caps.fast_first_plan) {
        if ctx.should_stop() {
            break;
        }
        let k = position(m);
        let start = Instant::now();
        let found = p.first_plan(m, m.settings.clone(), first_slice);
        let used = start.elapsed();
        p.account(m, used);
        if found == FirstPlan::Cheaper {
            shares.gave(k, ctx.best_cost().unwrap_or(u64::MAX), used);
        }
        first_turns.push((k, used, found == FirstPlan::Cheaper));
        // A one-shot member that has given its first plan has nothing more to give, nor
        // has one that searched everything it could (pp having tried every order).
        let given = matches!(found, FirstPlan::Cheaper | FirstPlan::NotCheaper);
        if (given && !m.caps.anytime) || found == FirstPlan::Exhausted {
            shares.retire(k);
        }
    }
    let workers = match settings.threads {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        t => t,
    };
    p.stats.workers = Some(workers.min(shares.left()) as u64);
    if ctx.should_stop() || shares.left() == 0 {
        // A first plan met the lower bound.
    } else if settings.max_iterations.is_some() {
        p.stats.mode = Some("sequential");
        p.stats.workers = Some(1);
        p.schedule(&order, shares, 1, true);
    } else if workers >= shares.left() {
        p.stats.mode = Some("concurrent");
        p.schedule(&order, shares, workers, true);
    } else {
        p.stats.mode = Some("sliced");
        p.stats.first_slice_ms = Some(first_slice.as_secs_f64() * 1e3);
        for (k, used, fruitful) in first_turns {
            shares.record(k, used, 1, fruitful);
        }
        p.schedule(&order, shares, workers, false);
    }
    if ctx.proof() == Proof::Optimal && p.stats.proved_by.is_none() {
        p.stats.proved_by = Some("lower_bound");
    }
    ctx.record(&p.stats);
    Ok(())
}

/// The coordinator's view of one portfolio solve.
struct Portfolio<'a> {
    problem: &'a Problem,
    ctx: &'a SolveContext,
    /// What it records when it ends.
    stats: AutoStats,
}

impl<'a> Portfolio<'a> {
    /// A sub-run of `member` for at most `slice` (`None`: to the deadline) on `threads`
    /// threads, starting from the incumbent. `round` varies the seed of a re-run member.
    fn sub_run(
        &self,
        member: &Member,
        round: u64,
        slice: Option<Duration>,
        threads: usize,
    ) -> SubRun<'a> {
        let mut s = member.settings.clone();
        s.seed = s.seed.wrapping_add(round);
        s.threads = threads;
        let sub = SubRun::inside(self.ctx, self.problem, s, slice);
        match self.ctx.best_plan() {
            Some(plan) if self.ctx.objective_of(&plan) > self.ctx.lower_bound() => {
                sub.starting_from(plan)
            }
            _ => sub,
        }
    }

    /// `member`'s first plan, found on the calling thread by its own search with settings
    /// `s` on a run that ends at its first plan, is offered to the portfolio. Once there is
    /// an incumbent, the search gets at most `slice` (without an iteration cap): a "fast"
    /// first plan that is not fast on this instance (pp's on a crowded map) must not eat the
    /// improvers' time.
    fn first_plan(&mut self, member: &Member, s: Settings, slice: Duration) -> FirstPlan {
        let capped = s.max_iterations.is_some();
        let slice = (self.ctx.best_cost().is_some() && !capped).then_some(slice);
        let sub = SubRun::inside(self.ctx, self.problem, s, slice).ending_at_first_plan();
        let name = member.solver.name();
        if sub.run(member.solver).is_err() {
            // Its error is recorded when it runs as a member.
            return FirstPlan::Nothing;
        }
        let sub = sub.ctx();
        let Some(plan) = sub.best_plan() else {
            // A proof of infeasibility is collected when it runs as a member; a search
            // ending at an iteration cap has not searched everything.
            let exhausted = !sub.should_stop() && sub.proof() == Proof::None && !capped;
            return match exhausted {
                true => FirstPlan::Exhausted,
                false => FirstPlan::Nothing,
            };
        };
        if !self.ctx.offer_tagged(plan, name) {
            return FirstPlan::NotCheaper;
        }
        self.stats.best_by = Some(name);
        if self.ctx.proof() == Proof::Optimal {
            self.stats.proved_by = Some(name);
        }
        FirstPlan::Cheaper
    }

    /// Records `member`'s failure (`stats.member_errors`).
    fn error(&mut self, member: &'static str, error: String) {
        self.stats
            .member_errors
            .get_or_insert_default()
            .insert(member, error);
    }

    /// Adds a run of `member` that took `thread_time` to its stats.
    fn account(&mut self, member: &Member, thread_time: Duration) {
        let name = member.solver.name();
        let ms = self
            .stats
            .time_ms_by
            .get_or_insert_default()
            .entry(name)
            .or_default();
        *ms = round_ms(*ms + thread_time.as_secs_f64() * 1e3);
        *self
            .stats
            .turns_by
            .get_or_insert_default()
            .entry(name)
            .or_default() += 1;
    }

    /// Runs the members in `order` on `workers` threads, forwarding improvements between
    /// their runs; with `to_end`, each once, until the deadline (or its cap), in order.
    /// Otherwise they take turns in time slices: whenever a thread is free it takes the
    /// member `shares` names, for that member's slice (see [`Shares`]); so on two threads
    /// one improver can run its long turns while the other thread serves the rest.
    fn schedule(&mut self, order: &[&Member], mut shares: Shares, workers: usize, to_end: bool) {
        let ctx = self.ctx;
        let (mut sliced, mut concurrent_from) = (false, false);
        std::thread::scope(|scope| {
            let mut running: Vec<Turn<'_, 'a>> = Vec::new();
            loop {
                while !ctx.should_stop() {
                    let busy: usize = running.iter().map(|t| t.threads).sum();
                    let idle = |k: usize| running.iter().all(|t| t.k != k);
                    let left = ctx.deadline().saturating_duration_since(Instant::now());
                    let Some(k) = shares.next(idle, left).filter(|_| busy < workers) else {
                        break;
                    };
                    // A parallel member running on fewer threads than there are, and owed
                    // them all, ends its turn to start the next on every thread: otherwise
                    // the free thread would go to a member whose claim is far larger.
                    if running.iter().any(|t| t.cut) {
                        break; // its threads are kept for its next turn
                    }
                    let widen = running.iter().position(|t| {
                        order[t.k].caps.parallel && !t.last && !t.cut && t.threads < workers
                    });
                    if let Some(i) = widen
                        && shares.owed_every_thread(
                            running[i].k,
                            running[i].started.elapsed() * running[i].threads as u32,
                            idle,
                            left,
                        )
                    {
                        running[i].sub.ctx().termination().end();
                        running[i].cut = true;
                        break;
                    }
                    // A parallel member takes every thread when no other member waits for
                    // one, or when it is owed them all (see `Shares::owed_every_thread`)
                    // and no other member's turn is running. Beside members that still pay
                    // it takes one: their turns are then worth more than its second thread.
                    // It waits for the slices running to end only when no other member
                    // waits (those of members running to the deadline stay theirs).
                    let waiting = shares.left() - running.len() - 1;
                    let others = running.iter().any(|t| !t.last);
                    let owed = !others && shares.owed_every_thread(k, Duration::ZERO, idle, left);
                    let spread = order[k].caps.parallel && (waiting == 0 || owed);
                    if spread && running.iter().any(|t| !t.last) {
                        break;
                    }
                    // The members left fit the threads: no more turns, all run to the end.
                    let last = to_end || shares.left() <= workers;
                    let threads = if spread { workers - busy } else { 1 };
                    let slice = if last {
                        if sliced && !concurrent_from {
                            concurrent_from = true;
                            self.stats.concurrent_from_ms = Some(round_ms(ctx.elapsed_ms()));
                        }
                        None
                    } else {
                        sliced = true;
                        *self.stats.slices.get_or_insert(0) += 1;
                        Some(shares.slice(k))
                    };
                    if threads > 1 {
                        *self.stats.parallel_turns.get_or_insert(0) += 1;
                    }
                    let sub = Arc::new(self.sub_run(order[k], shares.turns(k), slice, threads));
                    let done = Arc::new(AtomicBool::new(false));
                    let (m, sub2, flag) = (order[k], sub.clone(), done.clone());
                    let handle = scope.spawn(move || {
                        let r = sub2.run(m.solver);
                        flag.store(true, Ordering::Release);
                        r
                    });
                    running.push(Turn {
                        k,
                        threads,
                        started: Instant::now(),
                        sub,
                        done,
                        handle,
                        improved: false,
                        last,
                        cut: false,
                    });
                }
                if running.is_empty() {
                    break;
                }
                std::thread::sleep(POLL);
                for t in &mut running {
                    if let Some(cost) = self.take_improvement(t.sub.ctx(), order[t.k]) {
                        shares.gave(t.k, cost, t.started.elapsed());
                        t.improved = true;
                    }
                }
                self.pass_on(running.iter().map(|t| t.sub.ctx()));
                let mut i = 0;
                while i < running.len() {
                    if !running[i].done.load(Ordering::Acquire) {
                        i += 1;
                        continue;
                    }
                    let t = running.swap_remove(i);
                    let outcome = t.handle.join().unwrap_or_else(|_| {
                        Err(SolveError::Internal("member thread panicked".into()))
                    });
                    let last_gift = self.take_improvement(t.sub.ctx(), order[t.k]);
                    if let Some(cost) = last_gift {
                        shares.gave(t.k, cost, t.started.elapsed());
                    }
                    let improved = t.improved || last_gift.is_some();
                    let done_early = self.collect(order[t.k], t.sub.ctx(), outcome);
                    let wall = t.started.elapsed();
                    self.account(order[t.k], wall * t.threads as u32);
                    match t.cut && !improved {
                        true => shares.record_cut(t.k, wall, t.threads as u32),
                        false => shares.record(t.k, wall, t.threads as u32, improved),
                    }
                    if done_early || t.last {
                        shares.retire(t.k);
                    }
                }
            }
        });
    }

    /// Offers `sub`'s plan to the portfolio when it is cheaper, tagged with `member`'s
    /// name; returns its cost when it was.
    fn take_improvement(&mut self, sub: &SolveContext, member: &Member) -> Option<u64> {
        if let Some(c) = sub.best_cost()
            && self.ctx.best_cost().is_none_or(|b| c < b)
            && let Some(plan) = sub.best_plan()
            && self.ctx.offer_tagged(plan, member.solver.name())
        {
            self.stats.best_by = Some(member.solver.name());
            return Some(c);
        }
        None
    }

    /// Offers the portfolio's incumbent to every sub-run that lacks it.
    fn pass_on<'s>(&self, subs: impl Iterator<Item = &'s SolveContext>) {
        // A plan at the lower bound has stopped everyone: passing it on would only make the
        // other sub-runs claim its proof.
        if let Some(best) = self.ctx.best_cost()
            && best > self.ctx.lower_bound()
        {
            for sub in subs {
                if sub.best_cost().is_none_or(|c| c > best)
                    && let Some(plan) = self.ctx.best_plan()
                {
                    sub.offer(plan);
                }
            }
        }
    }

    /// Records how `member`'s run `sub` ended (its error, its proof); returns whether it
    /// ended on its own before its deadline without a proof, or failed: either way it has
    /// nothing more to give.
    fn collect(
        &mut self,
        member: &Member,
        sub: &SolveContext,
        outcome: Result<(), SolveError>,
    ) -> bool {
        let name = member.solver.name();
        let failed = match outcome {
            Ok(()) => false,
            Err(e) => {
                self.error(name, e.to_string());
                true
            }
        };
        match sub.proof() {
            Proof::Optimal if self.stats.proved_by.is_none() => {
                self.stats.proved_by = Some(name);
                self.ctx.prove_optimal();
            }
            Proof::Infeasible if self.ctx.best_cost().is_none() => {
                self.stats.proved_by = Some(name);
                self.ctx.prove_infeasible();
            }
            Proof::Infeasible => {
                self.error(
                    name,
                    "claimed infeasibility although a plan is known".into(),
                );
            }
            _ => {}
        }
        failed || (!sub.should_stop() && sub.proof() == Proof::None)
    }
}

/// What a member's first-plan run gave.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum FirstPlan {
    /// A plan cheaper than the incumbent.
    Cheaper,
    /// A plan, no cheaper than the incumbent.
    NotCheaper,
    /// No plan, the run stopped (its slice or the deadline ended), failed or proved the
    /// instance infeasible.
    Nothing,
    /// No plan, the search ended on its own: it has nothing more to give.
    Exhausted,
}

/// One member's turn on a thread of [`Portfolio::schedule`].
struct Turn<'s, 'p> {
    /// The member's index in the schedule's order.
    k: usize,
    /// The threads it runs on.
    threads: usize,
    started: Instant,
    sub: Arc<SubRun<'p>>,
    done: Arc<AtomicBool>,
    handle: std::thread::ScopedJoinHandle<'s, Result<(), SolveError>>,
    /// Whether it has given the portfolio a plan during this turn.
    improved: bool,
    /// Whether this turn runs to the deadline (the member is not run again).
    last: bool,
    /// Whether the portfolio ended this turn early to run the member on more threads.
    cut: bool,
}
