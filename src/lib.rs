//! # marrt — cooperative pathfinding with Multi-agent RRT\* and its baselines
//!
//! `marrt` finds collision-free, separated paths for a team of agents on a grid, each from
//! its start to its destination, at the lowest total cost. Its core is MA-RRT\* (Čáp, Novák,
//! Vokřínek, Pěchouček, AAMAS 2013) — RRT\* run in the joint state space of all agents — with
//! its informed-sampling variant and the paper's baselines, built to solve thousands of
//! instances fast, reproducibly and in parallel.
//!
//! ## The design, in the order a reader needs it
//!
//! - [`model`] — the problem's own concepts and their exact definitions (world and motion,
//!   the separation rule, the costs, the lower bound): a [`Grid`] of compact [`Cell`] ids, an [`Instance`] (agents' starts and goals, the separation), a
//!   [`Plan`] and its [`Metrics`], the one [`SeparationRule`], the per-agent
//!   [`DistanceTable`]s, the [`validate()`] function that checks any plan from scratch, and the
//!   [`Problem`] that bundles an instance with every table derived from it once.
//! - [`format`](mod@format) — the file formats and their definitions: instance JSON, Moving AI
//!   `.map`/`.scen` files, and result lines; every error names the file, the line or field,
//!   and what is wrong.
//! - [`solver`] — the [`Solver`] trait and the [`Capabilities`](solver::Capabilities) a solver
//!   declares, its [`Settings`] (built by the one [`SettingsBuilder`](solver::SettingsBuilder)),
//!   the termination condition, and the [`SolveContext`] a solver reports into; [`solve`] turns any
//!   solver's search into a checked result line.
//! - [`search`] — the search machinery algorithms share and no user selects: single-agent
//!   space-time planning, joint-state A\*, retiming.
//! - [`algorithms`] — the algorithms `--algorithm` names, one module each, and the registry.
//! - [`generate`] — the seeded instance generators: the paper's set, random scenarios on a map.
//! - [`engine`] — the batch engine behind `batch`, `ctx`, `stream` and `experiment`: tasks
//!   across cores, sharding, resumable result files, progress.
//! - [`report`] — the experiment report from result lines: summary statistics, the paper's two
//!   figures (SVG), and an animated picture of any solution.
//! - [`experiment`] — the paper's experiment and the scale experiment as library calls: a
//!   typed configuration in, results, report and drawing written, the outcome returned.
//!
//! ## Example
//!
//! Load an instance, run a solver by name, and get a checked result line:
//!
//! ```
//! use std::time::Duration;
//! use marrt::{Problem, Settings, Status};
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/examples/swap.json");
//! let instance = marrt::load_instance(path.as_ref(), None)?;
//! let problem = Problem::new(instance); // BFS tables, lower bound, separation table: once
//! let settings = Settings { time_limit: Duration::from_secs(1), ..Settings::default() };
//!
//! let result = marrt::solve_by_name(&problem, "cbs", &settings)?;
//! assert_eq!(result.status, Status::Solved);
//! assert!(result.optimal);
//! // Every solver's plan has passed the validator before it is returned.
//! let capped = Settings { max_iterations: Some(2000), ..settings };
//! let anytime = marrt::solve_by_name(&problem, "ismarrt", &capped)?;
//! assert!(anytime.cost >= result.cost);
//! println!("{}", result.to_json_line());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The model can be used on its own — here, checking a hand-made plan:
//!
//! ```
//! use std::sync::Arc;
//! use marrt::{Grid, Instance, Plan, Problem, validate};
//!
//! let grid = Arc::new(Grid::new(3, 2, |_, _| true));
//! // Two agents swap ends of a 3×2 room.
//! let instance = Instance::from_coords("swap", grid, &[([0, 0], [2, 0]), ([2, 0], [0, 0])], 0.8)?;
//! let problem = Problem::new(instance);
//! assert_eq!(problem.lower_bound(), Some(4));
//!
//! let cell = |x, y| problem.grid().cell_at(x, y).unwrap();
//! // Agent 1 steps down to the lower row to let agent 0 pass.
//! let plan = Plan::new(vec![
//!     vec![cell(0, 0), cell(1, 0), cell(2, 0), cell(2, 0)],
//!     vec![cell(2, 0), cell(2, 1), cell(1, 1), cell(0, 1), cell(0, 0)],
//! ]);
//! let m = validate(problem.instance(), &plan)?;
//! assert_eq!((m.cost, m.soc, m.makespan), (6, 6, 4));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![deny(missing_docs)]

pub mod algorithms;
pub mod choice;
pub mod engine;
pub mod experiment;
pub mod format;
pub mod generate;
pub mod limits;
pub mod model;
pub mod report;
pub mod rng;
pub mod search;
pub mod solver;
pub mod units;

/// The crate's version, as its `Cargo.toml` says (the Python package reports the same).
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

pub use algorithms::solve_by_name;
pub use format::{FormatError, SolveResult, Status, load_instance, load_scenario};
pub use model::{
    Agent, Cell, DistanceTable, Grid, Instance, InstanceError, Metrics, Move, Plan, PlanError,
    Problem, SeparationRule, validate, validate_coords,
};
pub use solver::{Objective, Param, Proof, Settings, SolveContext, SolveError, Solver, solve};

/// README's code examples, compiled and run by `cargo test --doc` so that they stay true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeExamples;

/// docs/guide.md's code examples, compiled and run by `cargo test --doc` so that they stay true.
#[cfg(doctest)]
#[doc = include_str!("../docs/guide.md")]
pub struct GuideExamples;
