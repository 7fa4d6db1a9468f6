//! `ismarrt`: isMA-RRT\* (Čáp et al., AAMAS 2013), MA-RRT\* whose samples are drawn around
//! each agent's own optimal single-agent path instead of uniformly.
//!
//! The tree, steering, rewiring and restarts are MA-RRT\*'s ([`super::marrt`]); only the
//! sampler differs ([`super::marrt::sampler`], `Sampling::Informed`), and with it the
//! parameters that shape the samples (`sigma`, `p_uniform`).

use super::marrt::{CAPABILITIES, Sampling, config, solve_from};
use crate::model::{Objective, Problem};
use crate::solver::{Capabilities, Declaration, Settings, SolveContext, SolveError, Solver};

/// isMA-RRT\*: informed sampling around the agents' own optimal paths.
pub struct IsMarrt;

/// What `ismarrt` is.
pub const DECLARATION: Declaration = Declaration {
    name: "ismarrt",
    description: "isMA-RRT*: MA-RRT* sampling around each agent's optimal single-agent path",
    capabilities: Capabilities {
        meant_for: (1, 16),
        ..CAPABILITIES
    },
    params: &config::ISMARRT_PARAMS,
    objectives: &[Objective::Cost],
};

impl Solver for IsMarrt {
    fn declaration(&self) -> &Declaration {
        &DECLARATION
    }

    fn solve(
        &self,
        problem: &Problem,
        settings: &Settings,
        ctx: &SolveContext,
    ) -> Result<(), SolveError> {
        solve_from(problem, settings, ctx, Sampling::Informed, None)
    }
}
