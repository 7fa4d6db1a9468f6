//! JA: A\* in the joint state space of all agents, the paper's first baseline.
//!
//! One state is every agent's cell (with the paper's cost and static obstacles
//! no time is needed), and one expansion generates every combination of the agents' five
//! primitives that keeps the separation, depth-first agent by agent so that a partial joint
//! move is dropped at its first conflict. The machinery is [`crate::search::joint`]'s.

use crate::model::Problem;
use crate::solver::{Algorithm, Capabilities, Declaration, Settings, SolveContext, SolveError};

use crate::search::joint::{self as joint, Expansion};

/// Joint-state A\* (`--algorithm ja`).
pub struct JointAStar;

impl Algorithm for JointAStar {
    /// What `ja` is.
    const DECLARATION: Declaration = joint::declaration(
        "ja",
        "joint-state A* over all agents' moves at once (optimal, complete)",
        Capabilities {
            meant_for: (1, 4),
            superseded_by: Some("od"),
            ..joint::CAPABILITIES
        },
    );

    fn solve(problem: &Problem, settings: &Settings, ctx: &SolveContext) -> Result<(), SolveError> {
        joint::solve_whole(problem, settings, ctx, Expansion::Joint)
    }
}
