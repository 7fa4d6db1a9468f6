//! The solvers, one module each, all behind [`crate::Solver`], and the registry by name.
//!
//! The one idea: front ends never name a solver type. They look one up here by the name a
//! user typed (`--algorithm ja`) and hand it to [`crate::solve`]; adding a solver is adding a
//! module and one line to [`REGISTRY`].

pub mod astar;
pub mod auto;
pub mod cbs;
pub mod id;
pub mod ja;
pub mod lacam;
pub mod lns;
pub mod oa;
pub mod od;
pub mod pp;
pub mod rrt;
pub mod sequential;
pub mod spacetime;

use crate::solver::{SolveError, Solver};

/// Every solver, by name, in the order `--help` lists them.
pub static REGISTRY: &[&dyn Solver] = &[
    &ja::JointAStar,
    &od::OperatorDecomposition,
    &id::OdId,
    &oa::OptimalAnytime,
    &cbs::Cbs,
    &rrt::Marrt,
    &rrt::IsMarrt,
    &pp::Pp,
    &lacam::Lacam,
    &lns::Lns,
    &auto::Auto,
    &sequential::Sequential,
];

/// The solver called `name`.
pub fn find(name: &str) -> Result<&'static dyn Solver, SolveError> {
    REGISTRY
        .iter()
        .copied()
        .find(|s| s.name() == name)
        .ok_or_else(|| SolveError::UnknownAlgorithm(name.to_owned(), names().join(", ")))
}

/// The names of all solvers.
pub fn names() -> Vec<&'static str> {
    REGISTRY.iter().map(|s| s.name()).collect()
}
