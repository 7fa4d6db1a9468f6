//! JA: A\* in the joint state space of all agents, the paper's first baseline.
//!
//! One state is every agent's cell (with the paper's cost and static obstacles
//! no time is needed), and one expansion generates every combination of the agents' five
//! primitives that keeps the separation, depth-first agent by agent so that a partial joint
//! move is dropped at its first conflict. The machinery is [`crate::search::joint`]'s.

use crate::model::Problem;
use crate::solver::{Settings, SolveContext, SolveError, Solver};

use crate::search::joint::{self as joint, Expansion};

/// Joint-state A\* (`--algorithm ja`).
pub struct JointAStar;

impl Solver for JointAStar {
    fn name(&self) -> &'static str {
        "ja"
    }

    fn description(&self) -> &'static str {
        "joint-state A* over all agents' moves at once (optimal, complete)"
    }

    fn capabilities(&self) -> crate::solver::Capabilities {
        crate::solver::Capabilities {
            proves_optimality: true,
            meant_for: (1, 4),
            max_agents: Some(joint::MAX_GROUP),
            superseded_by: Some("od"),
            ..crate::solver::Capabilities::DEFAULT
        }
    }

    fn solve(
        &self,
        problem: &Problem,
        settings: &Settings,
        ctx: &SolveContext,
    ) -> Result<(), SolveError> {
        joint::solve_whole(problem, settings, ctx, Expansion::Joint)
    }
}
