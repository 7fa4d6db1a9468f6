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
//! instance's number of agents and separation and minimises the objective (so at 0.8 with
//! many agents `lacam-retime`, first in the registry, makes the first plan, and at 0.5 it is
//! no member); `members=optimal` takes the
//! optimal searches among them; named members are taken as named. A named member that cannot
//! run (too many agents, an objective it does not minimise) is skipped and named in
//! `stats.skipped`.
//!
//! ## How it runs
//! 0. On a large instance, a member declaring a cheap configuration for its first plan at
//!    that size ([`Capabilities::first_plan_at_scale`]: LaCAM\* without guide paths, one
//!    PIBT draw, no anytime, from 1500 agents; `lacam-retime`'s also skips its attempt under
//!    the rule and makes its classic plan only when its straight-following attempt made none)
//!    runs it first, alone, until its first plan:
//!    the defaults' first plans below pay for guide paths and ten draws per expansion before
//!    any plan exists, ten times as long at 2000 agents, and fail within 30 s from about
//!    5000. Their runs then follow under the slice rule below (`at_scale`: `declared`, the
//!    member's own threshold, `always` or `never`; `stats.first_plan_at_scale` names the
//!    member whose cheap plan was the first).
//! 1. Each member declaring a fast first plan runs first, alone, on the calling thread, until
//!    its first plan
//!    ([`SubRun::ending_at_first_plan`](crate::solver::SubRun::ending_at_first_plan)), which
//!    is offered to the portfolio: the members that warm-start from the incumbent start from
//!    it. Once there is an incumbent, a later member's first plan gets one time slice at most
//!    (pp's "fast" first plan takes longer than the whole limit on den312d with 500 agents). A
//!    member that is not anytime and has given its first plan is done: it does not run again;
//!    nor does one whose search ended on its own without a plan (pp having tried every order).
//! 2. Each member runs on its own [`SubRun`](crate::solver::SubRun), which shares the
//!    portfolio's cancel flag, ends by the portfolio's deadline and starts from the
//!    portfolio's incumbent, with the parameters its capabilities name for a warm start. The
//!    calling thread polls the sub-runs every millisecond: a sub-run cheaper than the
//!    portfolio is that member's find and is offered to the portfolio tagged with the member's
//!    name (`stats.trace_by`, `stats.best_by`), and the new incumbent is passed on to the
//!    other members' sub-runs, so every member prunes against the best plan of all.
//!    (Improvements therefore reach the trace up to about a millisecond late.)
//! 3. The first member to prove optimality (its sub-run's proof, or any cost equal to the
//!    lower bound, which cancels the shared flag) stops all; `stats.proved_by` names it.
//!
//! Members run on scoped OS threads rather than a rayon pool: a pool with fewer threads than
//! members would queue a member behind an anytime one that never yields, and the polling
//! thread, asleep but for microseconds a millisecond, must not take a pool thread. Each
//! member runs with `restarts = 1` and one thread, but a member declaring itself parallel
//! ([`Capabilities::parallel`], LNS) takes every free thread for its turn when no other
//! member waits for one (it then waits for the slices running to end), or when no other
//! member's turn is running and its claim on the threads (module `shares`) is the least of
//! all, so that fair sharing would give it each free thread in turn. And when a thread
//! falls free while it runs on fewer, with its claim (its running turn counted) still the
//! least, its turn is ended and the next one takes every thread (`stats.parallel_turns`
//! counts those turns). Otherwise the second thread would always go to another member,
//! whatever that member's claim: at 1000 agents on two threads LaCAM\*'s restarts and pp,
//! which never paid there, took 8.2–11.8 s of the 20 s of thread time and LNS 7.0–9.7 s;
//! with the rule they take their first plans' 3.4 s and LNS about 14 s
//! (`docs/reports/2026-12-22-lns-resync/`). The portfolio owns the threads.
//!
//! - **With an iteration cap** (`Settings::max_iterations`; `stats.mode = sequential`) the
//!   members run one after another on one thread, optimal searches first, each once until
//!   its cap, each starting from the incumbent the ones before it left. The schedule is in
//!   units of work, so the plan is a function of the instance, the settings and the seed,
//!   the same whatever `threads` is — as long as the deadline does not come first.
//! - **With at least as many threads as members** (`Settings::threads`, 0 = all cores;
//!   `concurrent`) every member runs on its own thread until the deadline.
//! - **With fewer** (`sliced`) members take turns in time slices on the threads, and a
//!   member cannot be resumed, so its next turn runs it afresh from the portfolio's incumbent
//!   (with a new seed, so pp tries new orders and LaCAM\* makes a new first plan). Whose turn
//!   it is and for how long follows one rule, weighted fair sharing with exponential
//!   back-off (module `shares`): a free thread takes the member with the least *claim* — the
//!   thread time its runs have taken (its first plan's included), multiplied by `backoff`
//!   (default 2) for every turn in a row that gave the portfolio no cheaper plan. A
//!   member's slice (`slice_ms` at first) doubles after a turn that paid; after one that
//!   did not, it doubles too while the member has not paid yet on this instance (iterative
//!   doubling), and once it has, its turns are restarts on Luby's sequence in units of the
//!   turn that last paid (times 1.5). So the members that pay on this
//!   instance share the time; one whose turns give nothing beside them gets a share that
//!   shrinks with every turn (pp and LaCAM\*'s restarts at a thousand agents, where LNS
//!   pays: at 750–1000 agents on the warehouse and den312d, of 10 s LNS gets 4.8–6.3 s,
//!   LaCAM\* 2.5–4.0 s — its first plan with guide paths, 1.0–2.4 s, included — and pp
//!   1.1 s; `docs/reports/2026-12-17-auto-schedule/`), yet now and then a longer run, so a
//!   member that needs one long run (an optimal search proving, pp's order search finding
//!   a plan) still gets it — at once, by iterative doubling, where no member pays, later
//!   where another does. The optimal
//!   searches take the first turns. A restart of a member that starts afresh (not
//!   warm-started: LaCAM\*, pp) is judged by the incumbent it would have to beat: once
//!   another member has beaten its best plan (or has one while it has none) its claim
//!   counts one fruitless turn more, and
//!   it gets no turn when the time left is shorter than its first plan took (module
//!   `shares`). A member that ends before its slice without being
//!   stopped has nothing left to give and is not run again; once the members left fit the
//!   threads, they all run to the deadline without further turns
//!   (`stats.concurrent_from_ms`). `stats.time_ms_by` and `stats.turns_by` give each
//!   member's thread time and runs.
//!
//! Without a cap, which member runs when depends on the wall clock, and members exchange
//! plans when the coordinator polls them, so two runs with the same seed may return
//! different plans — by a lot at scale, where the machine's load decides how many LNS
//! iterations fit in a turn (warehouse with 500 agents, 10 s, one thread: 45 065, 47 113 and
//! 50 040 from three runs of one binary). With a cap the plan is the same on 1 and 2 threads
//! (59 958 with identical paths there, `--max-iterations 1000000 --time-limit 60s`), but the
//! cap must fit the time limit: a run the deadline cut before `lns` had its turn gave 65 100
//! (`docs/reports/2026-12-16-auto-vs-lacam3-10s/`, "When `auto`'s result depends on
//! timing").

mod portfolio;
mod shares;
#[cfg(test)]
mod tests;

use std::collections::BTreeMap;

use crate::model::Problem;
use crate::solver::{
    Algorithm, Capabilities, Declaration, Incumbent, Objective, Param, ParamKind, Settings,
    SolveContext, SolveError, Solver, check_settings,
};
use portfolio::portfolio;

/// The portfolio solver.
pub struct Auto;

const MEMBERS: Param = Param {
    name: "members",
    default: "all",
    kind: ParamKind::Checked {
        accepts: "comma-separated registered algorithms but `auto`, `all` or `optimal`",
        check: check_members,
    },
    help: "comma-separated solver names, `optimal` (the optimal searches `all` takes) or `all` \
           (every solver not superseded, meant for this many agents, minimising the objective)",
};

const SLICE_MS: Param = Param {
    name: "slice_ms",
    default: "0",
    kind: ParamKind::at_least(0),
    help: "first time slice when members take turns (0: time limit / 64, at least 5 ms)",
};

const AT_SCALE: Param = Param {
    name: "at_scale",
    default: "declared",
    kind: ParamKind::Choice(&["declared", "always", "never"]),
    help: "when a member's cheap first-plan configuration goes before every other first plan: \
           `declared` (from the agent count it declares), `always` or `never`",
};

const BACKOFF: Param = Param {
    name: "backoff",
    default: "2",
    kind: ParamKind::float(1.0, 1000.0),
    help: "in time slices, what each turn in a row that gives no cheaper plan multiplies a \
           member's claim on the threads by, 1 to 1000 (1: equal shares, gain or not)",
};

impl Algorithm for Auto {
    /// What `auto` is.
    const DECLARATION: Declaration = Declaration {
        name: "auto",
        description: "portfolio: every solver whose declared capabilities fit the instance, \
                      sharing one incumbent, fast first plans first; the best plan of all",
        capabilities: Capabilities {
            anytime: true,
            fast_first_plan: true,
            incumbent: Incumbent::Prunes,
            ..Capabilities::DEFAULT
        },
        params: &[MEMBERS, SLICE_MS, BACKOFF, AT_SCALE],
        objectives: &[Objective::Cost, Objective::Soc],
    };

    fn solve(problem: &Problem, settings: &Settings, ctx: &SolveContext) -> Result<(), SolveError> {
        let spec: String = MEMBERS.read(settings)?;
        let slice_ms: u64 = SLICE_MS.read(settings)?;
        let backoff: f64 = BACKOFF.read(settings)?;
        let at_scale: String = AT_SCALE.read(settings)?;
        let mut skipped = BTreeMap::new();
        let mut members = choose_members(
            &spec,
            crate::algorithms::REGISTRY,
            problem.num_agents(),
            problem.rule().separation(),
            settings,
            &mut skipped,
        )?;
        for m in &mut members {
            m.at_scale = at_scale_settings(m, &at_scale, problem.num_agents());
        }
        portfolio(problem, settings, ctx, &members, skipped, slice_ms, backoff)
    }
}

/// The names in a `members` list, blanks around them and empty entries ignored.
fn member_names(spec: &str) -> impl Iterator<Item = &str> {
    spec.split(',').map(str::trim).filter(|s| !s.is_empty())
}

/// The check of `members`: at least one name, each `all`, `optimal` or a registered solver's
/// but the portfolio's own.
fn check_members(spec: &str) -> Result<(), String> {
    if member_names(spec).next().is_none() {
        return Err("no member named: name at least one, or `all`".into());
    }
    for name in member_names(spec) {
        if name == Auto::DECLARATION.name {
            return Err("auto cannot be a member of itself".into());
        }
        if !matches!(name, "all" | "optimal") && crate::algorithms::find(name).is_err() {
            return Err(format!(
                "no algorithm `{name}` (known: all, optimal, {})",
                crate::algorithms::names().join(", ")
            ));
        }
    }
    Ok(())
}

/// A member: the registered solver, what it declares, and the settings it runs with.
struct Member {
    solver: &'static dyn Solver,
    caps: Capabilities,
    settings: Settings,
    /// The settings of its cheap first plan, when it declares one that applies here.
    at_scale: Option<Settings>,
}

/// The settings of `member`'s cheap first-plan configuration, when it has one and `when`
/// (`declared`, `always`, `never`) says it applies to `agents` agents: its own settings with
/// the configuration's parameters over them.
fn at_scale_settings(member: &Member, when: &str, agents: usize) -> Option<Settings> {
    let scale = member.caps.first_plan_at_scale?;
    let applies = match when {
        "always" => true,
        "never" => false,
        _ => agents >= scale.from_agents,
    };
    applies.then(|| {
        let mut s = member.settings.clone();
        for &(k, v) in scale.params {
            s.params.insert(k.to_owned(), v.to_owned());
        }
        s
    })
}

/// The members `spec` names, chosen from `registry` for an instance of `agents` agents at
/// `separation` (see the module docs); the named ones that cannot run are recorded in
/// `skipped` with the reason. An unknown name is an error.
fn choose_members(
    spec: &str,
    registry: &[&'static dyn Solver],
    agents: usize,
    separation: f64,
    settings: &Settings,
    skipped: &mut BTreeMap<&'static str, String>,
) -> Result<Vec<Member>, SolveError> {
    let fits = |s: &&'static dyn Solver| {
        let d = s.declaration();
        d.name != Auto::DECLARATION.name
            && d.capabilities.superseded_by.is_none()
            && d.capabilities.meant_for(agents)
            && d.capabilities.meant_for_separation(separation)
            && d.objectives.contains(&settings.objective)
    };
    let mut chosen: Vec<&'static dyn Solver> = Vec::new();
    for name in member_names(spec) {
        let found: Vec<&'static dyn Solver> = match name {
            "all" => registry.iter().copied().filter(fits).collect(),
            "optimal" => registry
                .iter()
                .copied()
                .filter(|s| fits(s) && s.declaration().capabilities.proves_optimality)
                .collect(),
            _ if name == Auto::DECLARATION.name => {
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
        let caps = solver.declaration().capabilities;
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
                at_scale: None,
            }),
            Err(e) => {
                skipped.insert(solver.name(), e.to_string());
            }
        }
    }
    Ok(out)
}
