//! `odid`: Standley's independence detection over operator decomposition (AAAI 2010), optimal.
//!
//! The detection itself — groups, their paths, merges and replans — is
//! [`crate::search::independence`], shared with OA; here it runs without a cap on the group
//! size, so every conflict that cannot be planned around merges and the result is optimal.

use crate::model::Problem;
use crate::search::independence::{Independence, Resolution};
use crate::search::joint::{self as joint, Budget};
use crate::solver::{Algorithm, Capabilities, Declaration, Settings, SolveContext, SolveError};

/// Independence detection over OD (`--algorithm odid`).
pub struct OdId;

impl Algorithm for OdId {
    /// What `odid` is.
    const DECLARATION: Declaration = joint::declaration(
        "odid",
        "independence detection: plan agents apart, merge conflicting groups, OD \
         inside (optimal)",
        Capabilities {
            meant_for: (1, 64),
            superseded_by: Some("oa"),
            ..joint::CAPABILITIES
        },
    );

    fn solve(problem: &Problem, settings: &Settings, ctx: &SolveContext) -> Result<(), SolveError> {
        let mut budget = Budget::new(ctx, settings.max_iterations);
        let mut id = Independence::new(problem, joint::node_cap(settings));
        let end = match id.init(&mut budget) {
            Ok(()) => id.resolve(usize::MAX, &mut budget),
            Err(e) => e,
        };
        if end == Resolution::Solved {
            debug_assert_eq!(id.cost(), id.lower_bound());
            ctx.offer(id.plan_now());
            ctx.prove_optimal();
        }
        id.conclude(end, &budget, ctx)
    }
}
