//! OA: Standley and Korf's optimal anytime algorithm (IJCAI 2011), the paper's second
//! baseline.
//!
//! Independence detection is optimal because it merges every pair of groups
//! that cannot be made independent — and merging is what makes it slow. Capping the group
//! size turns it into a fast suboptimal planner: a pair that may not merge is resolved by
//! replanning one group around the other's paths as hard constraints, at whatever cost, both
//! ways tried and the cheaper kept (then the one with fewer conflicts with the rest; see
//! [`crate::search::independence`]). OA runs that with the cap at 1, reports the plan,
//! then raises the cap to 2, 3, …: each phase first replans optimally every group whose cost
//! exceeds its proved optimum, then resolves conflicts again — pairs that conflicted before
//! now merge when the cap allows. The sum of the groups' proved optima is a lower bound of
//! the team's optimum, so as soon as a plan costs that sum it is optimal and OA stops; with
//! the cap at the team size a phase is plain ODID, so OA is complete and ends optimal. The cap
//! never rises past [`MAX_GROUP`](crate::search::joint::MAX_GROUP), the most agents one
//! joint-state search holds, which is also the largest team `oa` accepts.

use crate::model::Problem;
use crate::solver::stats::OaStats;
use crate::solver::{Algorithm, Capabilities, Declaration, Settings, SolveContext, SolveError};

use crate::search::independence::{Independence, Resolution};
use crate::search::joint::{self as joint, Budget};

/// The optimal anytime algorithm (`--algorithm oa`).
pub struct OptimalAnytime;

impl Algorithm for OptimalAnytime {
    /// What `oa` is.
    const DECLARATION: Declaration = joint::declaration(
        "oa",
        "Standley & Korf's optimal anytime: ID with a growing group-size cap \
         (anytime, optimal)",
        Capabilities {
            anytime: true,
            meant_for: (1, 64),
            ..joint::CAPABILITIES
        },
    );

    fn solve(problem: &Problem, settings: &Settings, ctx: &SolveContext) -> Result<(), SolveError> {
        let mut budget = Budget::new(ctx, settings.max_iterations);
        let mut id = Independence::new(problem, joint::node_cap(settings));
        let n = problem.num_agents();
        let mut cap = 1;
        let mut end = match id.init(&mut budget) {
            Ok(()) => Resolution::Solved,
            Err(e) => e,
        };
        while end == Resolution::Solved || end == Resolution::CapTooSmall {
            end = id.resolve(cap, &mut budget);
            ctx.record(&OaStats {
                group_cap: cap as u64,
            });
            if end == Resolution::Solved {
                ctx.offer(id.plan_now());
                if id.cost() == id.lower_bound() {
                    ctx.prove_optimal();
                    break;
                }
            }
            // Groups beyond what the joint-state search holds are never formed.
            if !matches!(end, Resolution::Solved | Resolution::CapTooSmall)
                || cap >= n.min(joint::MAX_GROUP)
            {
                break;
            }
            cap += 1;
            if let Err(e) = id.reoptimise(&mut budget) {
                end = e;
            }
        }
        id.conclude(end, &budget, ctx)
    }
}
