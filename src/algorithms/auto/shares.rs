//! The members' shares of the threads when they take turns in time slices: whose turn is
//! next and how long it is, from what each member's turns have cost and given so far.
//!
//! The rule is weighted fair sharing (stride scheduling) with exponential back-off:
//! - every member's **claim** is the thread time its turns have used so far, multiplied by
//!   `backoff` for each turn in a row that gave the portfolio nothing (no cheaper plan);
//!   a free thread takes the member with the smallest claim (on a tie, the one whose last
//!   turn ended first; members that have not run yet in their order);
//! - a member's **slice** doubles after a turn that gave a cheaper plan (a member that pays
//!   runs longer, restarting less). After one that gave nothing, a member that has not
//!   paid yet on this instance needs a longer run to give anything (an optimal search that
//!   must finish, pp's first order): its slice doubles too — iterative doubling, which at
//!   most doubles the work of a search that needs one long run. A member that has paid,
//!   whose runs are known to give plans, restarts (with a new seed: LaCAM\*'s new first
//!   plan, pp's new orders) on Luby's universal restart schedule (Luby, Sinclair and
//!   Zuckerman 1993): in units of 1.5 times the turn that last paid (restarts vary in how
//!   long they take to give a plan), 1, 1, 2, 1, 1, 2, 4, 1, … — many short restarts and,
//!   now and then, a long run.
//!
//! A restart is judged by the incumbent it would have to beat. A member whose turns start
//! afresh (LaCAM\*, pp: they do not warm-start from the incumbent) pays only by making, from
//! nothing, a plan cheaper than the incumbent; once another member has beaten the best plan
//! it ever made (or has a plan while it has made none), that is less likely than it was when
//! it last paid, so its claim counts one fruitless turn more (it is *behind*). And a restart cannot pay before it has a plan at
//! all: such a member gets no turn when the time left is shorter than its first plan took.
//! At 1000 agents on one thread these two take LaCAM\*'s restarts out of the time LNS,
//! warm-started from LaCAM\*'s first plan, is still paying in.
//!
//! A turn that gives a cheaper plan resets the member's claim to its plain time used, so
//! the members that pay on this instance share the time evenly, and when none pays they all
//! back off alike and take turns in order. Beside a member that keeps paying, one that has
//! never paid has its `n`-th turn (of `first · 2ⁿ`) once the other has used about
//! `first · (2·backoff)ⁿ`: with the default `backoff = 2` its share of the first `T`
//! seconds falls like `√(first / T)`, yet it gets a run of any length `L` by about
//! `T = L² / first`. One that has paid before but no longer does restarts on shorter
//! slices, more often, but its share falls all the same. With `backoff = 1` the claims are
//! plain time used: every member gets the same share, gain or not.

use std::time::Duration;

/// One member's account.
#[derive(Clone, Debug)]
struct FairShare {
    used: Duration,
    slice: Duration,
    /// Turns in a row that gave nothing.
    fruitless: u32,
    /// The unit of its Luby slices, 1.5 times its turn that last paid (`None`: it has not
    /// paid yet).
    paid: Option<Duration>,
    /// Its fruitless turns since it last paid, the index into Luby's sequence.
    restarted: u32,
    /// When its last turn ended, in turns recorded (0: it has not run).
    ended: u64,
    /// Its turns start afresh, not from the incumbent (it is not warm-started).
    afresh: bool,
    /// The cost of the cheapest plan it has given the portfolio.
    best: Option<u64>,
    /// How far into a turn its first plan came, in the first turn that gave one.
    first_plan: Option<Duration>,
    /// Its turns recorded.
    turns: u64,
    retired: bool,
}

/// The accounts of a schedule's members, indexed as the schedule's order.
#[derive(Clone, Debug)]
pub(super) struct Shares {
    members: Vec<FairShare>,
    backoff: f64,
    recorded: u64,
    /// The cost of the cheapest plan any member has given.
    incumbent: Option<u64>,
}

impl Shares {
    /// `n` members that have not run, each with a first slice of `first`; `backoff` ≥ 1 is
    /// what each fruitless turn in a row multiplies a claim by.
    pub(super) fn new(n: usize, first: Duration, backoff: f64) -> Shares {
        let share = FairShare {
            used: Duration::ZERO,
            slice: first,
            fruitless: 0,
            paid: None,
            restarted: 0,
            ended: 0,
            afresh: false,
            best: None,
            first_plan: None,
            turns: 0,
            retired: false,
        };
        Shares {
            members: vec![share; n],
            backoff,
            recorded: 0,
            incumbent: None,
        }
    }

    /// Member `k`'s turns start afresh: it is judged by the incumbent it would have to beat
    /// (see the module docs).
    pub(super) fn starts_afresh(&mut self, k: usize) {
        self.members[k].afresh = true;
    }

    /// Member `k` gave the portfolio a plan of `cost`, `after` the start of its turn.
    pub(super) fn gave(&mut self, k: usize, cost: u64, after: Duration) {
        let m = &mut self.members[k];
        m.best = Some(m.best.map_or(cost, |b| b.min(cost)));
        m.first_plan.get_or_insert(after);
        self.incumbent = Some(self.incumbent.map_or(cost, |i| i.min(cost)));
    }

    /// Whether member `k` starts afresh and another member has a plan cheaper than its best
    /// (any plan, when it has given none).
    fn behind(&self, k: usize) -> bool {
        let m = &self.members[k];
        m.afresh && self.incumbent.is_some_and(|i| m.best.is_none_or(|b| i < b))
    }

    /// Records member `k`'s turn: it ran for `wall` on `threads` threads and gave a cheaper
    /// plan or not.
    pub(super) fn record(&mut self, k: usize, wall: Duration, threads: u32, fruitful: bool) {
        self.recorded += 1;
        let m = &mut self.members[k];
        m.used += wall.saturating_mul(threads);
        m.ended = self.recorded;
        m.turns += 1;
        if fruitful {
            m.fruitless = 0;
            // Restarts vary in how long they take to give a plan: half as long again as the
            // turn that paid leaves them room.
            m.paid = Some(wall.saturating_mul(3) / 2);
            m.restarted = 0;
            m.slice = m.slice.saturating_mul(2);
            return;
        }
        m.fruitless += 1;
        match m.paid {
            None => m.slice = m.slice.saturating_mul(2),
            Some(unit) => {
                m.restarted += 1;
                m.slice = unit.saturating_mul(luby(u64::from(m.restarted) + 1));
            }
        }
    }

    /// Records member `k`'s turn that the portfolio ended early, after `wall` on `threads`
    /// threads, to give the member a turn on more threads: its time counts, but the turn is
    /// neither fruitless nor fruitful, and its slice stays.
    pub(super) fn record_cut(&mut self, k: usize, wall: Duration, threads: u32) {
        self.recorded += 1;
        let m = &mut self.members[k];
        m.used += wall.saturating_mul(threads);
        m.ended = self.recorded;
        m.turns += 1;
    }

    /// Whether member `k`, having run `running` of thread time in a turn not recorded yet
    /// (zero between turns), is owed every thread: its claim, with that time counted, is at
    /// most the claim of every other member that `waits` and can give a plan in the time
    /// `left`. A free thread takes the smallest claim, so such a member is the one a free
    /// thread would take, were it not running already (see `portfolio`).
    pub(super) fn owed_every_thread(
        &self,
        k: usize,
        running: Duration,
        waits: impl Fn(usize) -> bool,
        left: Duration,
    ) -> bool {
        let after = self.claim(k) + running.as_secs_f64();
        (0..self.members.len())
            .filter(|&j| j != k && !self.members[j].retired && waits(j))
            .filter(|&j| self.in_time(j, left))
            .all(|j| self.claim(j) >= after)
    }

    /// Whether member `j` can give a plan in the time `left`: one starting afresh needs as
    /// long as its first plan took.
    fn in_time(&self, j: usize, left: Duration) -> bool {
        let m = &self.members[j];
        !m.afresh || m.first_plan.is_none_or(|f| f <= left)
    }

    /// Member `k` has nothing more to give: it takes no more turns.
    pub(super) fn retire(&mut self, k: usize) {
        self.members[k].retired = true;
    }

    /// How many members are not retired.
    pub(super) fn left(&self) -> usize {
        self.members.iter().filter(|m| !m.retired).count()
    }

    /// How many turns of member `k` have been recorded: a new turn's seed offset, so that no
    /// turn repeats an earlier one's search.
    pub(super) fn turns(&self, k: usize) -> u64 {
        self.members[k].turns
    }

    /// Member `k`'s next slice.
    pub(super) fn slice(&self, k: usize) -> Duration {
        self.members[k].slice
    }

    /// Member `k`'s claim on the threads, in seconds (see the module docs).
    pub(super) fn claim(&self, k: usize) -> f64 {
        let m = &self.members[k];
        let fruitless = m.fruitless.min(64) + u32::from(self.behind(k));
        // Capped so that the factor stays finite (`backoff` is at most 1000).
        m.used.as_secs_f64() * self.backoff.powi(fruitless as i32)
    }

    /// The member to run next among those not retired for which `idle` holds and which can
    /// give a plan in the time `left` (one starting afresh needs as long as its first plan
    /// took): the smallest claim, then the earliest end of its last turn, then the order.
    pub(super) fn next(&self, idle: impl Fn(usize) -> bool, left: Duration) -> Option<usize> {
        (0..self.members.len())
            .filter(|&k| !self.members[k].retired && idle(k) && self.in_time(k, left))
            .min_by(|&a, &b| {
                self.claim(a)
                    .total_cmp(&self.claim(b))
                    .then(self.members[a].ended.cmp(&self.members[b].ended))
                    .then(a.cmp(&b))
            })
    }
}

/// The `i`-th term (from 1) of Luby's sequence 1, 1, 2, 1, 1, 2, 4, 1, 1, 2, 1, 1, 2, 4, 8, …
fn luby(mut i: u64) -> u32 {
    loop {
        // The k with 2^(k-1) ≤ i < 2^k: the term is 2^(k-1) at i = 2^k - 1, and otherwise
        // the sequence repeats from its start after 2^(k-1) - 1 terms.
        let k = 64 - i.leading_zeros();
        if i == (1u64 << k) - 1 {
            return 1u32 << (k - 1).min(31);
        }
        i -= (1u64 << (k - 1)) - 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FIRST: Duration = Duration::from_millis(10);

    /// One turn of a simulated schedule on one thread.
    #[derive(Debug)]
    struct SimTurn {
        member: usize,
        start: Duration,
        slice: Duration,
    }

    /// Runs `shares` on one thread on a simulated clock until `horizon`: each turn uses
    /// its whole slice, and `gives(member, slice)` says whether it gave a cheaper plan and
    /// whether the member is then done.
    fn simulate(
        mut shares: Shares,
        horizon: Duration,
        mut gives: impl FnMut(usize, Duration) -> (bool, bool),
    ) -> Vec<SimTurn> {
        let mut clock = Duration::ZERO;
        let mut turns = Vec::new();
        while clock < horizon {
            let Some(k) = shares.next(|_| true, Duration::MAX) else {
                break;
            };
            let slice = shares.slice(k);
            let (fruitful, done) = gives(k, slice);
            turns.push(SimTurn {
                member: k,
                start: clock,
                slice,
            });
            clock += slice;
            shares.record(k, slice, 1, fruitful);
            if done {
                shares.retire(k);
            }
        }
        turns
    }

    /// The time `member` has had in `turns` up to (not including) `until`.
    fn used_by(turns: &[SimTurn], member: usize, until: Duration) -> Duration {
        turns
            .iter()
            .filter(|t| t.member == member && t.start < until)
            .map(|t| t.slice.min(until - t.start))
            .sum()
    }

    #[test]
    fn a_member_that_never_pays_gets_a_shrinking_share_and_ever_longer_runs() {
        let horizon = FIRST * 4096;
        // Member 0 gives a cheaper plan every turn, member 1 never.
        let turns = simulate(Shares::new(2, FIRST, 2.0), horizon, |k, _| (k == 0, false));
        let idle: Vec<&SimTurn> = turns.iter().filter(|t| t.member == 1).collect();
        assert!(idle.len() >= 4, "{turns:?}");
        // Its share of the time up to each of its turns shrinks, turn after turn...
        let shares: Vec<f64> = idle
            .iter()
            .map(|t| used_by(&turns, 1, t.start).as_secs_f64() / t.start.as_secs_f64())
            .collect();
        assert!(shares[1..].windows(2).all(|w| w[1] < w[0]), "{shares:?}");
        assert!(*shares.last().unwrap() < 0.05, "{shares:?}");
        // ...its runs still double, so a run of any length comes: the n-th (of FIRST·2ⁿ)
        // once the other has used about FIRST·4ⁿ.
        for (n, t) in idle.iter().enumerate() {
            assert_eq!(t.slice, FIRST * (1 << n));
            let other = used_by(&turns, 0, t.start).as_secs_f64() / FIRST.as_secs_f64();
            assert!(n == 0 || other <= 4f64.powi(n as i32), "turn {n}: {other}");
        }
    }

    #[test]
    fn a_one_shot_member_that_needs_a_long_run_gets_it() {
        // Member 1 gives its plan only in a single run of 150 ms or more; member 0 pays
        // every turn. Doubling reaches 160 ms after 10 + 20 + 40 + 80 ms of fruitless runs.
        let need = Duration::from_millis(150);
        let mut succeeded = None;
        let turns = simulate(Shares::new(2, FIRST, 2.0), FIRST * 100_000, |k, slice| {
            if k == 0 {
                return (true, false);
            }
            let ok = slice >= need;
            if ok {
                succeeded = Some(slice);
            }
            (ok, ok)
        });
        assert_eq!(succeeded, Some(FIRST * 16));
        let end = turns.last().unwrap().start;
        let before = used_by(&turns, 1, end) - FIRST * 16;
        assert_eq!(
            before,
            FIRST * 15,
            "iterative doubling: less than the run it needed"
        );
    }

    #[test]
    fn members_that_never_pay_take_turns_in_order_with_doubling_slices() {
        // Four rounds of 3 · (1 + 2 + 4 + 8) slices of FIRST.
        let turns = simulate(Shares::new(3, FIRST, 2.0), FIRST * 45, |_, _| {
            (false, false)
        });
        let order: Vec<usize> = turns.iter().map(|t| t.member).collect();
        assert_eq!(order, [0, 1, 2, 0, 1, 2, 0, 1, 2, 0, 1, 2]);
        for (i, t) in turns.iter().enumerate() {
            assert_eq!(t.slice, FIRST * (1 << (i / 3)));
        }
    }

    #[test]
    fn a_member_that_paid_restarts_on_luby_slices_and_doubles_while_it_pays() {
        let luby: Vec<u32> = (1..=15).map(luby).collect();
        assert_eq!(luby, [1, 1, 2, 1, 1, 2, 4, 1, 1, 2, 1, 1, 2, 4, 8]);
        // It pays in its first turn (of FIRST) only: its doubled slice, then Luby's from its
        // second term in units of 1.5 · FIRST.
        let mut first = true;
        let turns = simulate(Shares::new(1, FIRST, 2.0), FIRST * 19, |_, _| {
            (std::mem::replace(&mut first, false), false)
        });
        let slices: Vec<u128> = turns
            .iter()
            .map(|t| t.slice.as_nanos() * 2 / FIRST.as_nanos())
            .collect();
        assert_eq!(slices, [2, 4, 3, 6, 3, 3, 6, 12]);
        // One that pays runs twice as long each turn.
        let turns = simulate(Shares::new(1, FIRST, 2.0), FIRST * 15, |_, _| (true, false));
        let slices: Vec<Duration> = turns.iter().map(|t| t.slice).collect();
        assert_eq!(slices, [FIRST, FIRST * 2, FIRST * 4, FIRST * 8]);
    }

    #[test]
    fn a_member_that_pays_again_gets_its_share_back_and_backoff_one_ignores_gain() {
        let mut shares = Shares::new(2, FIRST, 2.0);
        shares.record(0, FIRST * 3, 1, true);
        shares.record(1, FIRST, 1, false);
        shares.record(1, FIRST, 1, false);
        // 2 slices used, two fruitless turns in a row: a claim of 2 · 2² = 8 against 3.
        assert_eq!(shares.next(|_| true, Duration::MAX), Some(0));
        shares.record(1, FIRST, 1, true);
        assert_eq!(
            shares.next(|_| true, Duration::MAX),
            Some(0),
            "3 slices used against 3: 0 ended first"
        );
        assert_eq!(shares.next(|k| k != 0, Duration::MAX), Some(1));
        // With backoff 1 the claims are the time used: equal shares, gain or not.
        let turns = simulate(Shares::new(2, FIRST, 1.0), FIRST * 4096, |k, _| {
            (k == 0, false)
        });
        let horizon = turns.last().unwrap().start;
        let (a, b) = (used_by(&turns, 0, horizon), used_by(&turns, 1, horizon));
        assert!(a.abs_diff(b) <= turns.last().unwrap().slice, "{a:?} {b:?}");
    }

    #[test]
    fn a_member_starting_afresh_is_judged_by_the_incumbent_it_would_have_to_beat() {
        let s = Duration::from_secs;
        // Member 0 starts afresh (LaCAM*), member 1 is warm-started (LNS).
        let mut shares = Shares::new(2, FIRST, 2.0);
        shares.starts_afresh(0);
        assert_eq!(shares.claim(0), 0.0);
        // One with no plan is behind any incumbent (pp beside LaCAM* at 1000 agents).
        let mut none = shares.clone();
        none.record(0, s(1), 1, false);
        assert_eq!(none.claim(0), 2.0);
        none.gave(1, 90, s(1));
        assert_eq!(none.claim(0), 4.0);
        shares.gave(0, 100, s(2));
        shares.record(0, s(2), 1, true);
        shares.gave(1, 90, s(1));
        shares.record(1, s(3), 1, true);
        // 0 has used 2 s, 1 has used 3 s, both paid their last turn: by time used 0 would
        // go next, but 1 has beaten 0's best plan, so 0's claim is 2 s · 2.
        assert_eq!(shares.claim(0), 4.0);
        assert_eq!(shares.next(|_| true, Duration::MAX), Some(1));
        // A warm-started member is never behind: the incumbent is where it starts.
        let mut warm = shares.clone();
        warm.members[0].afresh = false;
        assert_eq!(warm.next(|_| true, Duration::MAX), Some(0));
        // Once 0 beats the incumbent again it is level.
        shares.gave(0, 80, s(1));
        shares.record(0, s(1), 1, true);
        assert_eq!(shares.claim(0), 3.0);
        // Its first plan took 2 s: with 1.5 s left a restart could not give one, and
        // member 1 runs however large its claim.
        for _ in 0..5 {
            shares.record(1, s(1), 1, false);
        }
        assert_eq!(shares.next(|_| true, s(3)), Some(0));
        assert_eq!(shares.next(|_| true, Duration::from_millis(1500)), Some(1));
        assert_eq!(shares.next(|k| k == 0, Duration::from_millis(1500)), None);
    }

    #[test]
    fn a_member_is_owed_every_thread_while_its_claim_is_the_least_and_a_cut_turn_is_neutral() {
        let s = Duration::from_secs;
        // Member 0 pays (LNS), member 1 has backed off (pp, two fruitless turns: 1 s · 2²).
        let mut shares = Shares::new(2, FIRST, 2.0);
        shares.record(0, s(2), 1, true);
        shares.record(1, s(1) / 2, 1, false);
        shares.record(1, s(1) / 2, 1, false);
        assert_eq!((shares.claim(0), shares.claim(1)), (2.0, 4.0));
        assert!(shares.owed_every_thread(0, Duration::ZERO, |_| true, Duration::MAX));
        // Its running turn counts: 2 s more on two threads puts it past member 1.
        assert!(shares.owed_every_thread(0, s(2), |_| true, Duration::MAX));
        assert!(!shares.owed_every_thread(0, s(2) + FIRST, |_| true, Duration::MAX));
        // A member that does not wait (running, or retired) does not count.
        assert!(shares.owed_every_thread(0, s(3), |k| k != 1, Duration::MAX));
        // Member 1 is not owed them: member 0's claim is the smaller.
        assert!(!shares.owed_every_thread(1, Duration::ZERO, |_| true, Duration::MAX));
        // A turn cut short to widen it counts its time but neither pays nor backs off.
        let (slice, fruitless) = (shares.slice(0), shares.members[0].fruitless);
        shares.record_cut(0, s(1), 1);
        assert_eq!(shares.claim(0), 3.0);
        assert_eq!(
            (shares.slice(0), shares.members[0].fruitless),
            (slice, fruitless)
        );
        shares.record_cut(1, s(1), 2);
        assert_eq!(
            shares.claim(1),
            12.0,
            "3 s used, still two fruitless turns in a row"
        );
    }
}
