//! The problem's own concepts: grid, instance, plan, the separation rule, costs, distances.
//!
//! Everything here follows `SPEC.md` and nothing here searches: these are the types every
//! solver, front end and test share. [`Problem`] bundles an [`Instance`] with the tables that
//! every solver derives from it, computed once.

pub mod distance;
pub mod grid;
pub mod instance;
pub mod objective;
pub mod plan;
pub mod problem;
pub mod separation;
pub mod validate;

pub use distance::DistanceTable;
pub use grid::{Cell, Grid, Move};
pub use instance::{Agent, DEFAULT_SEPARATION, Instance, InstanceError};
pub use objective::Objective;
pub use plan::{Metrics, Plan, cell_at, trim_final_waits};
pub use problem::Problem;
pub use separation::SeparationRule;
pub use validate::{PlanError, separation_violation, validate, validate_coords};
