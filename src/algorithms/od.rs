//! OD: A\* with operator decomposition (Standley 2010) over all agents.
//!
//! Instead of expanding a joint state into up to 5ⁿ successors, one expansion
//! assigns the move of one agent, so the branching factor is 5; the intermediate states
//! between two time steps remember the moves already made, so the separation of later agents
//! against earlier ones is checked exactly, and they are never duplicates of standard states.
//! Only successors with a low `f` are ever generated, which is the whole gain.

use crate::model::Problem;
use crate::solver::{Algorithm, Capabilities, Declaration, Settings, SolveContext, SolveError};

use crate::search::joint::{self as joint, Expansion};

/// A\* with operator decomposition (`--algorithm od`).
pub struct OperatorDecomposition;

impl Algorithm for OperatorDecomposition {
    /// What `od` is.
    const DECLARATION: Declaration = joint::declaration(
        "od",
        "A* with operator decomposition, one agent's move per expansion (optimal, \
         complete)",
        Capabilities {
            meant_for: (1, 8),
            superseded_by: Some("odid"),
            ..joint::CAPABILITIES
        },
    );

    fn solve(problem: &Problem, settings: &Settings, ctx: &SolveContext) -> Result<(), SolveError> {
        joint::solve_whole(problem, settings, ctx, Expansion::Decomposed)
    }
}
