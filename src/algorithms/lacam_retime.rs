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
//! **What falls short.** The retimed first plans are costly where the classic plan is dense:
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
//! instead of 120 198; same report), so PIBT has no such rule.

use crate::model::{Objective, Problem, SeparationRule};
use crate::search::retime::retime;
use crate::solver::stats::RetimeStats;
use crate::solver::{
    Algorithm, Capabilities, Declaration, Param, ParamKind, Settings, SolveContext, SolveError,
};

use super::lacam::{Exhausted, search, with_anytime};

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

/// `lacam-retime`'s parameters: the search's, with its own `anytime`.
const PARAMS: [Param; 7] = with_anytime(ANYTIME);

/// The separation the plans are made under: any below √½ is the classic vertex + swap rule.
const CLASSIC: f64 = 0.5;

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
            // Its classic search pays for guide paths and ten draws first, as `lacam`'s does.
            first_plan_at_scale: Some(super::lacam::FIRST_PLAN_AT_SCALE),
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
        let classic = SeparationRule::new(CLASSIC);
        let goals = problem.instance().goals();
        let mut failures = 0u64;
        let outcome = search(problem, settings, ctx, &classic, true, |plan| {
            // What retiming costs: the classic plan's figures beside the result's.
            ctx.record(&RetimeStats {
                classic_cost: Some(plan.objective(settings.objective, &goals)),
                classic_makespan: Some(plan.horizon() as u64),
                retime_failures: None,
            });
            match retime(&plan, problem.grid(), rule) {
                Ok(p) => {
                    ctx.offer(p);
                }
                // Rotations are forbidden, so only a broken classic plan lands here.
                Err(_) => failures += 1,
            }
            anytime
        })?;
        ctx.record(&RetimeStats {
            retime_failures: (failures > 0).then_some(failures),
            ..RetimeStats::default()
        });
        // Below √½ a plan may need a rotation, which this search never makes.
        if let Some(Exhausted { goal_cost: None }) = outcome
            && rule.separation() >= std::f64::consts::FRAC_1_SQRT_2
        {
            ctx.prove_infeasible();
        }
        Ok(())
    }
}
