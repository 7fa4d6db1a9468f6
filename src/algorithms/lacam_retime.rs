//! `lacam-retime`: LaCAM\* under the classic rule, every plan it finds retimed to the
//! instance's separation ([`crate::search::retime`]) — the fast first plan at scale for
//! separations in [√½, 1).
//!
//! At 0.8 PIBT under the rule itself cannot turn a dense train round a corner within one
//! step (no right-angle following), so crowded maps jam. Under the classic rule PIBT moves
//! them freely, and the classic plan's routes and visiting order survive retiming, which
//! only inserts the waits the finer rule needs. The search forbids rotations (agents
//! following each other round a cycle of cells in one step), the one thing retiming cannot
//! order, so every classic plan it finds can be retimed. Rotations are common otherwise:
//! `lacam`'s classic first plan for room-32-32-4 with 300 agents (random-1, `--separation
//! 0.5`) turns 2 × 2 blocks of agents in most of its steps. The distance tables are the
//! problem's own: they do not depend on the rule.
//!
//! **First, the rule itself.** Unless `native_try=false`, a quick LaCAM search under the
//! instance's rule runs first: one PIBT draw per expansion and no guide paths, given up
//! once 100 expansions in a row have brought no configuration nearer the goal, or after a
//! quarter of the time left (no time bound under an iteration cap, so a capped run stays a
//! function of its settings). Where the crowd is thin enough for PIBT under the rule not to
//! jam, its plan re-decides every step from where the agents are, so a refused right-angle
//! following costs the follower a step but no place in a visiting order: on empty-32-32
//! with 500 agents (random-1) it costs 49 883 against the retimed 66 758, on random-2
//! 53 875 against 75 534. Where it jams (den312d from 500 agents, room-32-32-4 with 300,
//! maze-32-32-2 from 200) it gives up and the retimed plan is the only one. Its plan is kept
//! until the first retimed plan and then offered with it, the cheaper first, so a run that
//! ends at its first plan (a portfolio's first turn) returns the cheaper of the two; the
//! retimed plan can be the cheaper (random-32-32-10 with 400 agents, random-2: 59 029
//! against 65 502). `docs/reports/2026-12-22-rule08/` has the figures and what was tried and
//! dropped.
//!
//! **Then, classic with straight following.** Unless `straight_try=false`, a quick classic
//! search (rotations forbidden, one draw, no guide paths) whose PIBT also refuses
//! right-angle following (`pibt`, `follow_straight`) runs next, given up after 1000
//! expansions in a row without a configuration nearer the goal or after half of the time
//! left; its plan is retimed (PIBT fixes agents one at a time, so a follower fixed before
//! its leader may still enter at a right angle; retiming makes it wait) and offered with
//! the others. Its plans keep the crowd from turning in trains, so retiming has little to
//! add, and its PIBT lacks the clearing that PIBT under the rule does from √½ on: where
//! that search jams it often finishes. On den312d with 500 agents (random-1) it costs
//! 147 450 against the retimed classic plan's 477 113; with 750, 442 243 against 2 375 900;
//! on maze-32-32-2 with 200, 73 154 against 114 570. Where it is dearer (empty-32-32 with
//! 400: 29 847 against 24 249) the cheapest of the plans is offered first; where it stalls
//! (maze-32-32-2 with 300, room-32-32-4 with 300, random-32-32-20 with 400) it costs a few
//! hundred milliseconds. `docs/reports/2026-12-22-rule08/` ("Round 2") has the figures.
//! It gets half of the time left, not less, because at scale its plan is the one kept: on
//! the large Moving AI maps at 0.8 with 2000–10 000 agents it took 0.3–15.6 s and gave the
//! cheapest of the three plans from 4000 agents on, while the classic plan retimed was dearer
//! on every one (den520d with 8000: 15.5 million against 325 million, whose retiming alone
//! took 21.6 s; `docs/reports/2026-12-22-pibt-scale/`).
//!
//! It is a solver of its own rather than a `lacam` parameter because a portfolio chooses by
//! what solvers declare: it applies only in [√½, 1) (below √½ the classic plan needs no
//! retiming and `lacam` is the same search; from 1 on classic configurations break the rule
//! and it refuses to run), and its plans are not the search's own, so it proves nothing
//! about their cost. It is complete all the same from √½ on — every plan there is a classic
//! plan without rotations, which the search would find — and when it exhausts the
//! configurations without a plan the instance is infeasible. It takes `lacam`'s
//! parameters, but stops at its first plan unless `anytime=true`; a portfolio then runs it
//! no more and leaves the improving to others.
//!
//! In `auto` it comes first in the registry among the fast first plans, so at separations in
//! [√½, 1) with 11 agents or more it makes the first plan, and `lacam` (under the rule) gets
//! one slice after it for its own; once it has given its plan it runs no more (not anytime,
//! it has nothing more to give), and the members that plan under the rule — LNS from 32
//! agents on, pp, LaCAM\* — improve the plan. At 0.5 it is no member.
//!
//! **What falls short.** Where both quick searches stall, the retimed first plans are
//! costly where the classic plan is dense:
//! an agent that PIBT pushes round a corner behind another costs the follower a step, and in
//! a crowd those steps chain (den312d with 1000 agents: `lacam`'s plan under the classic rule
//! has makespan 443 and cost 205 382; `lacam-retime`'s, retimed, makespan 9 972 and cost
//! 6.5 million, 121× the lower bound; `docs/reports/2026-12-16-lacam-retime/`, "What falls
//! short"). Retiming cannot do better with the classic plan's visiting order fixed
//! ([`crate::search::retime`]); cheaper plans need a classic search that avoids right-angle
//! following where it has a choice. The obvious PIBT rule for that — a pushed agent
//! preferring, among cells equally near its goal, the one straight ahead of its pusher —
//! makes the classic search much slower (no plan in 10 s on den312d with 1000 agents, the
//! warehouse with 1000 and empty-32-32 with 500; room-32-32-4 with 300 retimed to 154 561
//! instead of 120 198; same report), so PIBT has no such preference; refusing right-angle
//! following outright, in the quick search above, is what pays.

use std::time::Instant;

use crate::model::{Objective, Plan, Problem, SeparationRule};
use crate::search::retime::{RetimeError, retime};
use crate::solver::stats::RetimeStats;
use crate::solver::{
    Algorithm, Capabilities, Declaration, FirstPlanAtScale, Param, ParamKind, Settings,
    SolveContext, SolveError,
};
use crate::units::millis;

use super::lacam::{Ended, SearchMode, search, with_anytime};

/// LaCAM\* under the classic rule, retimed to the instance's.
pub struct LacamRetimed;

/// Whether to go on after the first plan. Off by default: in a portfolio the first plan is
/// what it is for, and LNS under the rule improves a plan faster than retiming LaCAM\*'s
/// classic refinements does.
const ANYTIME: Param = Param {
    name: "anytime",
    default: "false",
    kind: ParamKind::Bool,
    help: "keep refining the classic plan after the first (LaCAM*), retiming and offering \
           each cheaper one",
};

/// Whether to try the rule itself first.
const NATIVE_TRY: Param = Param {
    name: "native_try",
    default: "true",
    kind: ParamKind::Bool,
    help: "first a quick search under the rule itself (one PIBT draw per expansion, no guide \
           paths, given up after 100 expansions without progress or a quarter of the time \
           left); its plan, if any, is offered with the first retimed one, the cheaper first",
};

/// Whether to try the classic search with right-angle following refused.
const STRAIGHT_TRY: Param = Param {
    name: "straight_try",
    default: "true",
    kind: ParamKind::Bool,
    help: "then a quick classic search in which PIBT refuses right-angle following (one draw \
           per expansion, no guide paths, given up after 1000 expansions without progress or \
           half of the time left), its plan retimed and offered with the others, the \
           cheapest first",
};

/// Whether the classic search runs only when the quick attempts found no plan.
const FALLBACK: Param = Param {
    name: "fallback",
    default: "false",
    kind: ParamKind::Bool,
    help: "run the classic search only when neither quick attempt found a plan, and offer an \
           attempt's plan at once (the straight-following attempt then gets three quarters of \
           the time left instead of half)",
};

/// `lacam-retime`'s parameters: the search's, with its own `anytime`, `native_try`,
/// `straight_try` and `fallback`.
const PARAMS: [Param; 10] = {
    let s = with_anytime(ANYTIME);
    [
        s[0],
        s[1],
        s[2],
        s[3],
        s[4],
        s[5],
        s[6],
        NATIVE_TRY,
        STRAIGHT_TRY,
        FALLBACK,
    ]
};

/// The separation the plans are made under: any below √½ is the classic vertex + swap rule.
const CLASSIC: f64 = 0.5;

/// Its cheap first plan at scale: `lacam`'s (its classic search pays for guide paths and ten
/// draws first, as `lacam`'s does), without the attempt under the rule itself. From 4000
/// agents on the three large Moving AI maps at 0.8 that attempt found no plan before its
/// quarter of a 90 s run (2–22 s), while the straight-following attempt found the cheapest
/// plan of the three in 2–10 s; at 2000 it found a plan 11–15 % cheaper on two of the maps
/// (`docs/reports/2026-12-22-pibt-scale/`). In `auto` the attempt under the rule stays on
/// offer all the same: `lacam`'s own cheap first plan, under the rule, follows this one.
const FIRST_PLAN_AT_SCALE: FirstPlanAtScale = FirstPlanAtScale {
    from_agents: super::lacam::FIRST_PLAN_AT_SCALE.from_agents,
    params: &[
        ("guide", "false"),
        ("draws", "1"),
        ("anytime", "false"),
        ("native_try", "false"),
        ("fallback", "true"),
    ],
};

impl Algorithm for LacamRetimed {
    /// What `lacam-retime` is.
    const DECLARATION: Declaration = Declaration {
        name: "lacam-retime",
        description: "LaCAM* under the classic rule without rotations, each plan retimed to the \
                      separation (cell visiting order kept); for thousands of agents at \
                      separations in [0.71, 1)",
        capabilities: Capabilities {
            fast_first_plan: true,
            meant_for: (11, usize::MAX),
            separations: (std::f64::consts::FRAC_1_SQRT_2, 1.0),
            first_plan_at_scale: Some(FIRST_PLAN_AT_SCALE),
            ..Capabilities::DEFAULT
        },
        params: &PARAMS,
        objectives: &[Objective::Cost, Objective::Soc],
    };

    fn solve(problem: &Problem, settings: &Settings, ctx: &SolveContext) -> Result<(), SolveError> {
        let rule = problem.rule();
        if rule.separation() >= 1.0 {
            return Err(SolveError::Unsupported(format!(
                "algorithm `{}` needs a separation below 1 (classic configurations break \
                 the rule from 1 on); this instance has {}",
                Self::DECLARATION.name,
                rule.separation()
            )));
        }
        let anytime: bool = ANYTIME.read(settings)?;
        let native_first: bool = NATIVE_TRY.read(settings)?;
        let straight_first: bool = STRAIGHT_TRY.read(settings)?;
        let fallback: bool = FALLBACK.read(settings)?;
        // The quick attempts' plans, offered with the first retimed one, the cheapest first
        // (a run ending at its first plan takes that one).
        let mut tried = Vec::new();
        // With `fallback` an attempt's plan is the result: offered at once, nothing more run.
        let settled = |tried: &mut Vec<Plan>| {
            let done = fallback && !tried.is_empty();
            if done {
                offer_cheapest_first(ctx, tried);
            }
            done
        };
        if native_first {
            let began = Instant::now();
            let until = share_of_time_left(settings, ctx, (1, 4));
            let mode = SearchMode {
                stall_after: Some(STALL_AFTER),
                until,
                ..SearchMode::under(rule)
            };
            let ended = search(problem, settings, ctx, &mode, |plan| {
                tried.push(plan);
                false
            })?;
            ctx.record(&RetimeStats {
                native_ms: Some(millis(began.elapsed())),
                native_cost: tried.first().map(|p| ctx.objective_of(p)),
                ..RetimeStats::default()
            });
            if let Ended::Exhausted { goal_cost: None } = ended {
                ctx.prove_infeasible();
                return Ok(());
            }
            if settled(&mut tried) {
                return Ok(());
            }
        }
        let classic = SeparationRule::new(CLASSIC);
        if straight_first && !ctx.should_stop() {
            let began = Instant::now();
            let before = tried.len();
            let until = share_of_time_left(settings, ctx, if fallback { (3, 4) } else { (1, 2) });
            let mode = SearchMode {
                no_rotations: true,
                follow_straight: true,
                stall_after: Some(STRAIGHT_STALL_AFTER),
                until,
                ..SearchMode::under(&classic)
            };
            // PIBT fixes moves one agent at a time, so an agent may still enter a cell at a
            // right angle behind one decided after it; retiming makes that follower wait.
            search(problem, settings, ctx, &mode, |plan| {
                tried.extend(retime(&plan, problem.grid(), rule, || ctx.should_stop()).ok());
                false
            })?;
            ctx.record(&RetimeStats {
                straight_ms: Some(millis(began.elapsed())),
                straight_cost: tried.get(before).map(|p| ctx.objective_of(p)),
                ..RetimeStats::default()
            });
        }
        if settled(&mut tried) {
            return Ok(());
        }
        let mode = SearchMode {
            no_rotations: true,
            ..SearchMode::under(&classic)
        };
        let goals = problem.instance().goals();
        let mut failures = 0u64;
        let outcome = search(problem, settings, ctx, &mode, |plan| {
            // What retiming costs: the classic plan's figures beside the result's.
            ctx.record(&RetimeStats {
                classic_cost: Some(plan.objective(settings.objective, &goals)),
                classic_makespan: Some(plan.horizon() as u64),
                ..RetimeStats::default()
            });
            let began = Instant::now();
            let retimed = retime(&plan, problem.grid(), rule, || ctx.should_stop());
            ctx.record(&RetimeStats {
                retime_ms: Some(millis(began.elapsed())),
                ..RetimeStats::default()
            });
            match retimed {
                Ok(p) => {
                    tried.push(p);
                    offer_cheapest_first(ctx, &mut tried);
                }
                Err(RetimeError::Stopped { .. }) => return false,
                // Rotations are forbidden, so only a broken classic plan lands here.
                Err(_) => failures += 1,
            }
            anytime
        })?;
        offer_cheapest_first(ctx, &mut tried);
        ctx.record(&RetimeStats {
            retime_failures: (failures > 0).then_some(failures),
            ..RetimeStats::default()
        });
        // Below √½ a plan may need a rotation, which this search never makes. Moves are
        // reversible, so a configuration reached from the start has a plan exactly when the
        // start has.
        if let Ended::Exhausted { goal_cost: None } = outcome
            && rule.separation() >= std::f64::consts::FRAC_1_SQRT_2
        {
            ctx.prove_infeasible();
        }
        Ok(())
    }
}

/// Expansions without a configuration nearer the goal after which the quick search under
/// the rule gives up.
const STALL_AFTER: u64 = 100;

/// Expansions without a configuration nearer the goal after which the quick classic search
/// refusing right-angle following gives up: on den312d with 500 agents it needs 532–688
/// expansions in all, and gives up at 100.
const STRAIGHT_STALL_AFTER: u64 = 1000;

/// When a quick attempt must end: after the fraction `share` (numerator, denominator) of
/// the time left, unless an iteration cap makes the run a function of its settings (then
/// only the cap and the run's deadline).
fn share_of_time_left(
    settings: &Settings,
    ctx: &SolveContext,
    share: (u32, u32),
) -> Option<Instant> {
    settings.max_iterations.is_none().then(|| {
        let now = Instant::now();
        now + ctx.deadline().saturating_duration_since(now) * share.0 / share.1
    })
}

/// Offers `plans` (emptying it), the cheapest first.
fn offer_cheapest_first(ctx: &SolveContext, plans: &mut Vec<Plan>) {
    plans.sort_by_cached_key(|p| ctx.objective_of(p));
    for p in plans.drain(..) {
        ctx.offer(p);
    }
}
