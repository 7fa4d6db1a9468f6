//! `ismarrt`: isMA-RRT\* (Čáp et al., AAMAS 2013), MA-RRT\* whose samples are drawn around
//! each agent's own optimal single-agent path instead of uniformly.
//!
//! The tree, steering, rewiring and restarts are MA-RRT\*'s ([`super::marrt`]); only the
//! sampler differs ([`super::marrt::sampler`], `Sampling::Informed`), and with it the
//! parameters that shape the samples (`sigma`, `p_uniform`). Two defaults differ too:
//! `goal_connect=false` and `steer_wait=never`, since samples that follow the agents' own
//! paths already lead the tree to the goal (see [`super::marrt::planner`]).

use super::marrt::{self, Sampling, config, solve_from};
use crate::model::Problem;
use crate::solver::{Algorithm, Capabilities, Declaration, Settings, SolveContext, SolveError};

/// isMA-RRT\*: informed sampling around the agents' own optimal paths.
pub struct IsMarrt;

impl Algorithm for IsMarrt {
    /// What `ismarrt` is: `marrt`'s declaration, with its own name, parameters (two more, two
    /// defaults changed) and agent counts, superseded by none.
    const DECLARATION: Declaration = Declaration {
        name: "ismarrt",
        description: "isMA-RRT*: MA-RRT* sampling around each agent's optimal single-agent path",
        capabilities: Capabilities {
            meant_for: (1, 16),
            superseded_by: None,
            ..marrt::Marrt::DECLARATION.capabilities
        },
        params: &config::ISMARRT_PARAMS,
        ..marrt::Marrt::DECLARATION
    };

    fn solve(problem: &Problem, settings: &Settings, ctx: &SolveContext) -> Result<(), SolveError> {
        solve_from(problem, settings, ctx, Sampling::Informed, None)
    }
}
