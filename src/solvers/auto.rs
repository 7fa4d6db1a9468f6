//! `auto`: the portfolio — the solvers whose declared capabilities fit the instance, run
//! together on one incumbent, the best plan of any of them returned.
//!
//! Members are complementary: a fast incomplete solver (pp) finds a near-optimal plan in
//! milliseconds on sparse instances; an anytime sampler (isMA-RRT\*), warm-started from that
//! plan, improves it; the optimal searches (CBS and OA, which fail on different instances:
//! CBS on right-angle "staircases", OA on large interacting groups) can prove the optimum. So
//! the portfolio needs nothing but a shared incumbent and one stop signal, and it chooses its
//! members from what the registry's solvers declare ([`crate::solver::Capabilities`]), never
//! by name: by default every solver that is not superseded by another, is meant for the
//! instance's number of agents and minimises the objective; `members=optimal` takes the
//! optimal searches among them; named members are taken as named. A named member that cannot
//! run (too many agents, an objective it does not minimise) is skipped and named in
//! `stats.skipped`.
//!
//! ## How it runs
//! 1. Each member declaring a fast first plan runs first, alone, on the calling thread, until
//!    its first plan ([`Run::ending_at_first_plan`]), which is offered to the portfolio: the
//!    members that warm-start from the incumbent start from it.
//! 2. Each member runs on its own sub-[`Run`] that shares the portfolio's cancel flag and
//!    starts from the portfolio's incumbent, with the parameters its capabilities name for a
//!    warm start. The calling thread polls the sub-runs every millisecond: a sub-run cheaper
//!    than the portfolio is that member's find and is offered to the portfolio tagged with
//!    the member's name (`stats.trace_by`, `stats.best_by`), and the new incumbent is passed
//!    on to the other members' sub-runs, so every member prunes against the best plan of
//!    all. (Improvements therefore reach the trace up to about a millisecond late.)
//! 3. The first member to prove optimality (its sub-run's proof, or any cost equal to the
//!    lower bound, which cancels the shared flag) stops all; `stats.proved_by` names it.
//!
//! With at least as many threads as members (`Settings::threads`, 0 = all cores) every
//! member runs on its own scoped thread until the deadline. (Scoped OS threads rather than a
//! rayon pool: a pool with fewer threads than members would queue a member behind an anytime
//! one that never yields, and the polling thread, asleep but for microseconds a
//! millisecond, must not take a pool thread. Each member runs with `threads = 1` and
//! `restarts = 1`: the portfolio owns the threads.) With fewer, members are
//! interleaved in rounds of time slices, at most `threads` at once: each member runs for the
//! round's slice (`slice_ms`, doubled every round) and is then stopped. A member cannot be
//! resumed, so the next round runs it afresh with the doubled slice — for an optimal search
//! that is iterative doubling, which at most doubles its work; an anytime member restarts
//! from the portfolio's incumbent (with a new seed, so pp tries new orders), losing little.
//! The optimal searches take their turns first in every round, so that the round the
//! deadline cuts short still gives them their longest slices.
//! A member that ends before its slice without being stopped (pp having tried every order)
//! has nothing left to give and is not run again; once the members left fit the threads,
//! they all run to the deadline without further turns (`stats.concurrent_from_ms`).

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use serde_json::{Map, Value};

use crate::model::Problem;
use crate::solver::{
    Capabilities, Incumbent, Objective, Param, Proof, Run, Settings, SolveError, Solver,
    check_settings, round_ms,
};

/// The portfolio solver.
pub struct Auto;

/// How often the coordinator forwards improvements between the members' runs.
const POLL: Duration = Duration::from_millis(1);

const MEMBERS: Param = Param {
    name: "members",
    default: "all",
    help: "comma-separated solver names, `optimal` (the optimal searches `all` takes) or `all` \
           (every solver not superseded, meant for this many agents, minimising the objective)",
};

const SLICE_MS: Param = Param {
    name: "slice_ms",
    default: "0",
    help: "first time slice when members take turns (0: time limit / 64, at least 5 ms)",
};

const PARAMS: &[Param] = &[MEMBERS, SLICE_MS];

impl Solver for Auto {
    fn name(&self) -> &'static str {
        "auto"
    }

    fn description(&self) -> &'static str {
        "portfolio: every solver whose declared capabilities fit the instance, sharing one \
         incumbent, fast first plans first; the best plan of all"
    }

    fn capabilities(&self) -> Capabilities {
        Capabilities {
            anytime: true,
            fast_first_plan: true,
            incumbent: Incumbent::Prunes,
            ..Capabilities::DEFAULT
        }
    }

    fn params(&self) -> &'static [Param] {
        PARAMS
    }

    fn objectives(&self) -> &'static [Objective] {
        &[Objective::Cost, Objective::Soc]
    }

    fn solve(&self, problem: &Problem, settings: &Settings, run: &Run) -> Result<(), SolveError> {
        let spec: String = MEMBERS.read(settings)?;
        let slice_ms: u64 = SLICE_MS.read(settings)?;
        let mut skipped = Map::new();
        let members = choose_members(
            &spec,
            crate::solvers::REGISTRY,
            problem.num_agents(),
            settings,
            &mut skipped,
        )?;
        portfolio(problem, settings, run, &members, skipped, slice_ms)
    }
}

/// Runs `members` as a portfolio into `run` (see the module docs); `skipped` lists the
/// members left out and why.
fn portfolio(
    problem: &Problem,
    settings: &Settings,
    run: &Run,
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
    for m in members.iter().filter(|m| m.caps.fast_first_plan) {
        if run.should_stop() {
            break;
        }
        p.first_plan(m);
    }
    let workers = match settings.threads {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        t => t,
    };
    run.set_stat("workers", workers.min(members.len()) as u64);
    if run.should_stop() {
        // A first plan met the lower bound.
    } else if workers >= members.len() {
        run.set_stat("mode", "concurrent");
        let batch: Vec<(&Member, u64)> = members.iter().map(|m| (m, 0)).collect();
        p.run_batch(&batch, run.deadline());
    } else {
        run.set_stat("mode", "sliced");
        let limit = settings.time_limit;
        let mut slice = match slice_ms {
            0 => (limit / 64).max(Duration::from_millis(5)),
            ms => Duration::from_millis(ms),
        };
        run.set_stat("first_slice_ms", slice.as_secs_f64() * 1e3);
        let mut active: Vec<&Member> = members.iter().collect();
        // The optimal searches go first in every round, so that the round the deadline cuts
        // short still gives them their longest slices (a first plan is the incumbent already).
        active.sort_by_key(|m| !m.caps.proves_optimality);
        let mut round = 0u64;
        'rounds: while !run.should_stop() && !active.is_empty() {
            if active.len() <= workers {
                // The members left fit the threads: no more turns, all run to the end.
                run.set_stat("concurrent_from_ms", round_ms(run.elapsed_ms()));
                let batch: Vec<(&Member, u64)> = active.iter().map(|&m| (m, round)).collect();
                p.run_batch(&batch, run.deadline());
                break;
            }
            let mut finished = Vec::new();
            for chunk in active.chunks(workers) {
                let deadline = (Instant::now() + slice).min(run.deadline());
                let batch: Vec<(&Member, u64)> = chunk.iter().map(|&m| (m, round)).collect();
                for (k, done_early) in p.run_batch(&batch, deadline).into_iter().enumerate() {
                    if done_early {
                        finished.push(chunk[k].solver.name());
                    }
                }
                run.add_stat("slices", chunk.len() as u64);
                if run.should_stop() {
                    break 'rounds;
                }
            }
            active.retain(|m| !finished.contains(&m.solver.name()));
            slice *= 2;
            round += 1;
        }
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

/// A member: the registered solver, what it declares, and the settings it runs with.
struct Member {
    solver: &'static dyn Solver,
    caps: Capabilities,
    settings: Settings,
}

/// The members `spec` names, chosen from `registry` for an instance of `agents` agents (see
/// the module docs); the named ones that cannot run are recorded in `skipped` with the
/// reason. An unknown name is an error.
fn choose_members(
    spec: &str,
    registry: &[&'static dyn Solver],
    agents: usize,
    settings: &Settings,
    skipped: &mut Map<String, Value>,
) -> Result<Vec<Member>, SolveError> {
    let fits = |s: &&'static dyn Solver| {
        let caps = s.capabilities();
        s.name() != Auto.name()
            && caps.superseded_by.is_none()
            && caps.meant_for(agents)
            && s.objectives().contains(&settings.objective)
    };
    let mut chosen: Vec<&'static dyn Solver> = Vec::new();
    for name in spec.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let found: Vec<&'static dyn Solver> = match name {
            "all" => registry.iter().copied().filter(fits).collect(),
            "optimal" => registry
                .iter()
                .copied()
                .filter(|s| fits(s) && s.capabilities().proves_optimality)
                .collect(),
            _ if name == Auto.name() => {
                return Err(SolveError::Settings(
                    "auto cannot be a member of itself".into(),
                ));
            }
            _ => match registry.iter().find(|s| s.name() == name) {
                Some(&s) => vec![s],
                None => {
                    let known: Vec<&str> = registry.iter().map(|s| s.name()).collect();
                    return Err(SolveError::Settings(format!(
                        "parameter `members`: no algorithm `{name}` (known: all, optimal, {})",
                        known.join(", ")
                    )));
                }
            },
        };
        for s in found {
            if !chosen.iter().any(|c| c.name() == s.name()) {
                chosen.push(s);
            }
        }
    }
    let mut out = Vec::new();
    for solver in chosen {
        let caps = solver.capabilities();
        let mut ms = settings.clone();
        ms.params.clear();
        if let Incumbent::WarmStarts(params) = caps.incumbent {
            for &(k, v) in params {
                ms.params.insert(k.to_owned(), v.to_owned());
            }
        }
        // The portfolio owns the threads: one per member.
        ms.threads = 1;
        ms.restarts = 1;
        match check_settings(solver, &ms).and_then(|()| caps.check_agents(solver.name(), agents)) {
            Ok(()) => out.push(Member {
                solver,
                caps,
                settings: ms,
            }),
            Err(e) => {
                skipped.insert(solver.name().into(), e.to_string().into());
            }
        }
    }
    Ok(out)
}

/// The coordinator's view of one portfolio solve.
struct Portfolio<'a> {
    problem: &'a Problem,
    run: &'a Run,
    best_by: Option<&'static str>,
    proved_by: Option<&'static str>,
    errors: Map<String, Value>,
}

impl Portfolio<'_> {
    /// A sub-run of `member` ending at `deadline`, sharing the cancel flag and starting from
    /// the incumbent. `round` varies the seed of a re-run member.
    fn sub_run(&self, member: &Member, round: u64, deadline: Instant) -> (Run, Settings) {
        let mut s = member.settings.clone();
        s.time_limit = deadline.saturating_duration_since(Instant::now());
        s.seed = s.seed.wrapping_add(round);
        let sub = Run::new(self.problem, &s, self.run.cancel_flag().clone());
        if let Some(plan) = self.run.best_plan()
            && self.run.objective_of(&plan) > self.run.lower_bound()
        {
            sub.offer(plan);
        }
        (sub, s)
    }

    /// `member`'s first plan, found on the calling thread by its own search on a run that
    /// ends at its first plan, is offered to the portfolio.
    fn first_plan(&mut self, member: &Member) {
        let mut s = member.settings.clone();
        s.time_limit = self
            .run
            .deadline()
            .saturating_duration_since(Instant::now());
        let sub = Run::new(self.problem, &s, self.run.cancel_flag().clone()).ending_at_first_plan();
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

    /// Offers every sub-run's improvement to the portfolio and the portfolio's incumbent to
    /// every sub-run that lacks it.
    fn forward(&mut self, subs: &[(Run, Settings)], members: &[(&Member, u64)]) {
        for ((sub, _), (m, _)) in subs.iter().zip(members) {
            if let Some(c) = sub.best_cost()
                && self.run.best_cost().is_none_or(|b| c < b)
                && let Some(plan) = sub.best_plan()
                && self.run.offer_tagged(plan, m.solver.name())
            {
                self.best_by = Some(m.solver.name());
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
    /// shared stop), forwarding improvements. Returns, per member, whether it ended on its
    /// own before its deadline without a proof (it has nothing more to give).
    fn run_batch(&mut self, batch: &[(&Member, u64)], deadline: Instant) -> Vec<bool> {
        let subs: Vec<(Run, Settings)> = batch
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
                self.forward(&subs, batch);
            }
            handles
                .into_iter()
                .map(|h| {
                    h.join()
                        .unwrap_or_else(|_| Err("member thread panicked".into()))
                })
                .collect()
        });
        self.forward(&subs, batch);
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
            early.push(failed || (!sub.should_stop() && sub.proof() == Proof::None));
        }
        early
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::format::result::Status;
    use crate::model::{Grid, Instance, Plan};

    /// The corridor swap that defeats pp (see [`super::super::pp`]), and its optimal plan.
    fn corridor() -> (Problem, Plan) {
        let g = Arc::new(Grid::new(3, 2, |x, y| y == 0 || x == 1));
        let inst =
            Instance::from_coords("swap", g, &[([0, 0], [2, 0]), ([2, 0], [0, 0])], 0.8).unwrap();
        let p = Problem::new(inst);
        let c = |x, y| p.grid().cell_at(x, y).unwrap();
        let plan = Plan::new(vec![
            vec![c(0, 0), c(0, 0), c(0, 0), c(1, 0), c(2, 0)],
            vec![
                c(2, 0),
                c(1, 0),
                c(1, 1),
                c(1, 1),
                c(1, 1),
                c(1, 0),
                c(0, 0),
            ],
        ]);
        (p, plan)
    }

    /// A stand-in for an optimal search: needs 30 ms of its own run, then offers the
    /// corridor's optimal plan and proves it.
    struct SlowProver;

    impl Solver for SlowProver {
        fn name(&self) -> &'static str {
            "slow_prover"
        }
        fn description(&self) -> &'static str {
            "test member"
        }
        fn solve(&self, problem: &Problem, _: &Settings, run: &Run) -> Result<(), SolveError> {
            while run.elapsed_ms() < 30.0 {
                if run.should_stop() {
                    return Ok(());
                }
                std::thread::sleep(Duration::from_millis(1));
            }
            if run.should_stop() {
                return Ok(()); // overslept past the slice's end
            }
            let (p, plan) = corridor();
            assert_eq!(p.grid(), problem.grid());
            run.offer(plan);
            run.prove_optimal();
            Ok(())
        }
    }

    /// A member that always fails.
    struct Broken;

    impl Solver for Broken {
        fn name(&self) -> &'static str {
            "broken"
        }
        fn description(&self) -> &'static str {
            "test member"
        }
        fn solve(&self, _: &Problem, _: &Settings, _: &Run) -> Result<(), SolveError> {
            panic!("broken member")
        }
    }

    /// An anytime member that never improves: it only uses its time.
    struct Idler;

    impl Solver for Idler {
        fn name(&self) -> &'static str {
            "idler"
        }
        fn description(&self) -> &'static str {
            "test member"
        }
        fn solve(&self, _: &Problem, _: &Settings, run: &Run) -> Result<(), SolveError> {
            while !run.should_stop() {
                std::thread::sleep(Duration::from_millis(1));
            }
            Ok(())
        }
    }

    static SLOW: SlowProver = SlowProver;
    static IDLER: Idler = Idler;
    static BROKEN: Broken = Broken;

    /// pp and the test members `extra`, as the portfolio would run them.
    fn members(settings: &Settings, extra: &[&'static dyn Solver]) -> Vec<Member> {
        let mut registry = vec![crate::solvers::find("pp").unwrap()];
        registry.extend_from_slice(extra);
        let names: Vec<&str> = registry.iter().map(|s| s.name()).collect();
        let mut skipped = Map::new();
        choose_members(&names.join(","), &registry, 2, settings, &mut skipped).unwrap()
    }

    /// Runs the portfolio through `solve_with_cancel`'s contract by hand: a solver wrapper.
    struct Fixed(Vec<&'static dyn Solver>, u64);

    impl Solver for Fixed {
        fn name(&self) -> &'static str {
            "auto"
        }
        fn description(&self) -> &'static str {
            "test portfolio"
        }
        fn solve(
            &self,
            problem: &Problem,
            settings: &Settings,
            run: &Run,
        ) -> Result<(), SolveError> {
            let m = members(settings, &self.0);
            portfolio(problem, settings, run, &m, Map::new(), self.1)
        }
    }

    fn settings(threads: usize) -> Settings {
        Settings {
            time_limit: Duration::from_secs(2),
            threads,
            ..Settings::default()
        }
    }

    #[test]
    fn the_member_that_proves_stops_all_concurrently() {
        let (p, _) = corridor();
        let r = crate::solve(&p, &Fixed(vec![&SLOW, &BROKEN], 0), &settings(3));
        assert_eq!(r.status, Status::Solved);
        assert_eq!(r.cost, Some(10));
        assert!(r.optimal);
        assert_eq!(r.stats["mode"], "concurrent");
        assert_eq!(r.stats["proved_by"], "slow_prover");
        assert_eq!(r.stats["best_by"], "slow_prover");
        assert!(
            r.stats["member_errors"]["broken"]
                .as_str()
                .unwrap()
                .contains("panicked")
        );
        assert!(r.time_ms < 1000.0, "stopped at the proof, not the deadline");
    }

    #[test]
    fn one_thread_interleaves_and_reruns_with_longer_slices() {
        let (p, _) = corridor();
        // Slices of 5, 10, 20, 40 ms: the prover needs 30 ms, so its fourth run succeeds.
        let r = crate::solve(&p, &Fixed(vec![&SLOW, &IDLER], 5), &settings(1));
        assert_eq!(r.status, Status::Solved);
        assert_eq!(r.cost, Some(10));
        assert_eq!(r.stats["mode"], "sliced");
        assert_eq!(r.stats["proved_by"], "slow_prover");
        // pp ran once (it tried both orders and had nothing more to give), the prover and
        // the idler taking turns at least 4 times each.
        assert!(r.stats["slices"].as_u64().unwrap() >= 8, "{:?}", r.stats);
        assert!(!r.stats.contains_key("concurrent_from_ms"));
        assert_eq!(r.stats["trace_by"], serde_json::json!(["slow_prover"]));
    }

    #[test]
    fn members_that_fit_the_threads_stop_taking_turns() {
        let (p, _) = corridor();
        // pp is done after its first slice; the prover then runs alone until it proves.
        let r = crate::solve(&p, &Fixed(vec![&SLOW], 20), &settings(1));
        assert_eq!(r.cost, Some(10));
        assert_eq!(r.stats["slices"], 2, "{:?}", r.stats);
        assert!(r.stats.contains_key("concurrent_from_ms"));
        assert_eq!(r.stats["proved_by"], "slow_prover");
    }

    /// Declares capabilities and does nothing: for testing the choice of members.
    struct Declared(&'static str, Capabilities, &'static [Objective]);

    impl Solver for Declared {
        fn name(&self) -> &'static str {
            self.0
        }
        fn description(&self) -> &'static str {
            "test member"
        }
        fn capabilities(&self) -> Capabilities {
            self.1
        }
        fn objectives(&self) -> &'static [Objective] {
            self.2
        }
        fn solve(&self, _: &Problem, _: &Settings, _: &Run) -> Result<(), SolveError> {
            Ok(())
        }
    }

    const PROVER: Capabilities = Capabilities {
        proves_optimality: true,
        meant_for: (1, 20),
        max_agents: Some(30),
        ..Capabilities::DEFAULT
    };
    static OLD: Declared = Declared(
        "old",
        Capabilities {
            superseded_by: Some("prover"),
            ..PROVER
        },
        &[Objective::Cost],
    );
    static PROVER_COST: Declared = Declared("prover", PROVER, &[Objective::Cost]);
    static SAMPLER: Declared = Declared(
        "sampler",
        Capabilities {
            anytime: true,
            incumbent: Incumbent::WarmStarts(&[]),
            meant_for: (1, 10),
            ..Capabilities::DEFAULT
        },
        &[Objective::Cost, Objective::Soc],
    );
    static FAST: Declared = Declared(
        "fast",
        Capabilities {
            fast_first_plan: true,
            ..Capabilities::DEFAULT
        },
        &[Objective::Cost, Objective::Soc],
    );

    fn chosen(
        spec: &str,
        agents: usize,
        objective: Objective,
    ) -> Result<Vec<&'static str>, String> {
        let registry: [&'static dyn Solver; 5] = [&OLD, &PROVER_COST, &SAMPLER, &FAST, &Auto];
        let s = Settings {
            objective,
            ..settings(1)
        };
        let mut skipped = Map::new();
        choose_members(spec, &registry, agents, &s, &mut skipped)
            .map(|m| m.iter().map(|m| m.solver.name()).collect())
            .map_err(|e| e.to_string())
    }

    #[test]
    fn members_are_chosen_by_their_capabilities() {
        // Not the superseded one, not the portfolio itself.
        assert_eq!(
            chosen("all", 5, Objective::Cost).unwrap(),
            ["prover", "sampler", "fast"]
        );
        // Outside the sampler's and the prover's agent ranges.
        assert_eq!(chosen("all", 25, Objective::Cost).unwrap(), ["fast"]);
        // The prover does not minimise soc.
        assert_eq!(
            chosen("all", 5, Objective::Soc).unwrap(),
            ["sampler", "fast"]
        );
        assert_eq!(chosen("optimal", 5, Objective::Cost).unwrap(), ["prover"]);
        // Named members are taken as named, even superseded or outside their range, but
        // never beyond a hard limit.
        assert_eq!(
            chosen("old,fast", 25, Objective::Cost).unwrap(),
            ["old", "fast"]
        );
        assert_eq!(chosen("old,fast", 31, Objective::Cost).unwrap(), ["fast"]);
        assert!(
            chosen("nonesuch", 5, Objective::Cost)
                .unwrap_err()
                .contains("nonesuch")
        );
        assert!(chosen("auto", 5, Objective::Cost).is_err());
    }

    #[test]
    fn the_registry_default_is_pp_ismarrt_and_two_optimal_searches() {
        let mut skipped = Map::new();
        let s = settings(1);
        let names = |m: Vec<Member>| m.iter().map(|m| m.solver.name()).collect::<Vec<_>>();
        let all = choose_members("all", crate::solvers::REGISTRY, 5, &s, &mut skipped).unwrap();
        assert_eq!(names(all), ["oa", "cbs", "ismarrt", "pp"]);
        // The warm start comes from the sampler's declaration.
        let m = choose_members("ismarrt", crate::solvers::REGISTRY, 5, &s, &mut skipped);
        assert_eq!(m.unwrap()[0].settings.params["warm_start"], "incumbent");
        // Joint-state searches pack agents in a byte.
        let m = choose_members("ja,pp", crate::solvers::REGISTRY, 300, &s, &mut skipped);
        assert_eq!(names(m.unwrap()), ["pp"]);
        assert!(skipped["ja"].as_str().unwrap().contains("at most 255"));
        assert!(skipped.len() == 1, "{skipped:?}");
    }
}
