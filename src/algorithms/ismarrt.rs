//! `ismarrt`: isMA-RRT\* (Čáp et al., AAMAS 2013), MA-RRT\* whose samples are drawn around
//! each agent's own optimal single-agent path instead of uniformly.
//!
//! The tree, steering, rewiring and restarts are MA-RRT\*'s ([`super::marrt`]); only the
//! sampler differs ([`super::marrt::sampler`], `Sampling::Informed`), and with it the
//! parameters that shape the samples (`sigma`, `p_uniform`). Two defaults differ too:
//! `goal_connect=false` and `steer_wait=never`, since samples that follow the agents' own
//! paths already lead the tree to the goal (see [`super::marrt::planner`]).

use super::marrt::{Sampling, config, solve_from};
use crate::model::Problem;
use crate::solver::{Param, Settings, SolveContext, SolveError, Solver};

/// isMA-RRT\*: informed sampling around the agents' own optimal paths.
pub struct IsMarrt;

impl Solver for IsMarrt {
    fn name(&self) -> &'static str {
        "ismarrt"
    }

    fn description(&self) -> &'static str {
        "isMA-RRT*: MA-RRT* sampling around each agent's optimal single-agent path"
    }

    fn capabilities(&self) -> crate::solver::Capabilities {
        crate::solver::Capabilities {
            anytime: true,
            incumbent: crate::solver::Incumbent::WarmStarts(&[("warm_start", "incumbent")]),
            meant_for: (1, 16),
            ..crate::solver::Capabilities::DEFAULT
        }
    }

    fn params(&self) -> &'static [Param] {
        config::ISMARRT_PARAMS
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
