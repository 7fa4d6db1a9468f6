//! A cooperative pathfinding instance: a grid, the agents' starts and goals, the separation.
//!
//! An [`Instance`] that exists is well formed. Every check of the
//! [problem's definition](crate::model) and of the [instance format](crate::format::instance_json)
//! that does not need a search (cells on the map and free, starts and goals pairwise separated,
//! a positive separation of at most [`MAX_SEPARATION`], at least one agent) is done once, in
//! [`Instance::new`], and
//! fails with an [`InstanceError`] that names the agent and the field. Reachability is not
//! checked here: an unreachable goal makes a valid instance that is *infeasible*, which is an
//! answer, not an input error (see [`crate::model::Problem`]).

use std::sync::Arc;

use super::grid::{Cell, Grid};
use super::separation::{MAX_SEPARATION, conflicts_exact};

/// The separation when an instance names none (see
/// [the separation rule](crate::model#the-separation-rule-the-only-conflict-rule)).
pub const DEFAULT_SEPARATION: f64 = 0.8;

/// The classic MAPF rule's separation (vertex and swap conflicts only; any value below √½
/// gives it): what `--classic` sets, the Moving AI benchmark's convention.
pub const CLASSIC_SEPARATION: f64 = 0.5;

/// One agent's task: go from `start` to `goal`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Agent {
    /// Where the agent is at time 0.
    pub start: Cell,
    /// Where it must end and stay.
    pub goal: Cell,
}

/// A validated instance. Cheap to clone: the grid is shared.
#[derive(Clone, Debug)]
pub struct Instance {
    name: String,
    grid: Arc<Grid>,
    agents: Vec<Agent>,
    separation: f64,
}

/// What is wrong with an instance. Agent indices are 0-based, as in the instance's `agents`
/// array.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InstanceError {
    /// The agent list is empty.
    #[error("the instance has no agents")]
    NoAgents,
    /// The separation is zero, negative, infinite or NaN.
    #[error("separation must be a positive finite number, got {0}")]
    BadSeparation(f64),
    /// The separation is above [`MAX_SEPARATION`] (and no two starts or goals are too close
    /// for it, which is reported first).
    #[error("separation {0} is above the maximum of {MAX_SEPARATION} cells")]
    SeparationTooLarge(f64),
    /// A start or goal lies outside the map.
    #[error("agents[{agent}].{field}: [{x}, {y}] is outside the {width}×{height} map")]
    OutsideMap {
        /// The agent's index.
        agent: usize,
        /// `start` or `goal`.
        field: &'static str,
        /// The column given.
        x: i64,
        /// The row given.
        y: i64,
        /// The map's width.
        width: u32,
        /// The map's height.
        height: u32,
    },
    /// A start or goal is an obstacle.
    #[error("agents[{agent}].{field}: [{x}, {y}] is a blocked cell")]
    Blocked {
        /// The agent's index.
        agent: usize,
        /// `start` or `goal`.
        field: &'static str,
        /// The column.
        x: u32,
        /// The row.
        y: u32,
    },
    /// Two starts (or two goals) are not more than the separation apart.
    #[error(
        "agents[{first}].{field} and agents[{second}].{field} are not more than the separation {separation} apart"
    )]
    TooClose {
        /// The earlier agent.
        first: usize,
        /// The later agent.
        second: usize,
        /// `start` or `goal`.
        field: &'static str,
        /// The separation in force.
        separation: f64,
    },
}

impl Instance {
    /// Builds an instance from agents given as `(start, goal)` coordinates `[x, y]`,
    /// checking everything the problem's definition ([`crate::model`]) asks of an input.
    pub fn from_coords(
        name: impl Into<String>,
        grid: Arc<Grid>,
        agents: &[([i64; 2], [i64; 2])],
        separation: f64,
    ) -> Result<Instance, InstanceError> {
        let mut out = Vec::with_capacity(agents.len());
        for (i, &(s, g)) in agents.iter().enumerate() {
            let start = locate(&grid, i, "start", s)?;
            let goal = locate(&grid, i, "goal", g)?;
            out.push(Agent { start, goal });
        }
        Instance::new(name, grid, out, separation)
    }

    /// Builds an instance from agents given as cells. Cells must be on the grid.
    pub fn new(
        name: impl Into<String>,
        grid: Arc<Grid>,
        agents: Vec<Agent>,
        separation: f64,
    ) -> Result<Instance, InstanceError> {
        if !(separation.is_finite() && separation > 0.0) {
            return Err(InstanceError::BadSeparation(separation));
        }
        if agents.is_empty() {
            return Err(InstanceError::NoAgents);
        }
        for (i, a) in agents.iter().enumerate() {
            for (field, c) in [("start", a.start), ("goal", a.goal)] {
                assert!(c.index() < grid.len(), "cell {c:?} is not on the grid");
                if !grid.is_free(c) {
                    let (x, y) = grid.xy(c);
                    return Err(InstanceError::Blocked {
                        agent: i,
                        field,
                        x,
                        y,
                    });
                }
            }
        }
        // Standing still, the rule is the exact distance test, whatever the separation: a pair
        // too close is reported as such even when the separation is also too large.
        let sep_sq = separation * separation;
        for field in ["start", "goal"] {
            let cell = |a: &Agent| {
                let (x, y) = grid.xy(if field == "start" { a.start } else { a.goal });
                (x as i64, y as i64)
            };
            for j in 0..agents.len() {
                for i in 0..j {
                    let ((ax, ay), (bx, by)) = (cell(&agents[i]), cell(&agents[j]));
                    if conflicts_exact((ax - bx, ay - by), (0, 0), sep_sq) {
                        return Err(InstanceError::TooClose {
                            first: i,
                            second: j,
                            field,
                            separation,
                        });
                    }
                }
            }
        }
        if separation > MAX_SEPARATION {
            return Err(InstanceError::SeparationTooLarge(separation));
        }
        Ok(Instance {
            name: name.into(),
            grid,
            agents,
            separation,
        })
    }

    /// The instance's name (a result line's `name`).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The same instance under another name.
    pub fn with_name(mut self, name: impl Into<String>) -> Instance {
        self.name = name.into();
        self
    }

    /// The same agents on the same map with another separation, re-checked (goals that were
    /// far enough apart at 0.5 may not be at 1.0).
    pub fn with_separation(&self, separation: f64) -> Result<Instance, InstanceError> {
        Instance::new(
            self.name.clone(),
            self.grid.clone(),
            self.agents.clone(),
            separation,
        )
    }

    /// The map.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The map, shared.
    pub fn grid_arc(&self) -> &Arc<Grid> {
        &self.grid
    }

    /// The agents, in the instance file's order.
    pub fn agents(&self) -> &[Agent] {
        &self.agents
    }

    /// Number of agents.
    pub fn num_agents(&self) -> usize {
        self.agents.len()
    }

    /// The separation distance `d_sep`.
    pub fn separation(&self) -> f64 {
        self.separation
    }

    /// The starts, one per agent.
    pub fn starts(&self) -> Vec<Cell> {
        self.agents.iter().map(|a| a.start).collect()
    }

    /// The goals, one per agent.
    pub fn goals(&self) -> Vec<Cell> {
        self.agents.iter().map(|a| a.goal).collect()
    }
}

fn locate(
    grid: &Grid,
    agent: usize,
    field: &'static str,
    [x, y]: [i64; 2],
) -> Result<Cell, InstanceError> {
    grid.cell_at(x, y).ok_or(InstanceError::OutsideMap {
        agent,
        field,
        x,
        y,
        width: grid.width(),
        height: grid.height(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn open(w: u32, h: u32) -> Arc<Grid> {
        Arc::new(Grid::new(w, h, |x, y| !(x == 1 && y == 1)))
    }

    #[test]
    fn huge_separations_are_refused_not_tabulated() {
        let g = open(8, 1);
        let two = [([0, 0], [7, 0]), ([3, 0], [4, 0])];
        for sep in [2f64.powi(31), 2f64.powi(32), 2f64.powi(63), 1e9, 100_000.0] {
            assert!(matches!(
                Instance::from_coords("t", g.clone(), &two, sep).unwrap_err(),
                InstanceError::TooClose { field: "start", .. }
            ));
            assert_eq!(
                Instance::from_coords("t", g.clone(), &two[..1], sep).unwrap_err(),
                InstanceError::SeparationTooLarge(sep)
            );
        }
        assert!(Instance::from_coords("t", g, &two[..1], MAX_SEPARATION).is_ok());
    }

    #[test]
    fn rejects_what_is_forbidden() {
        let g = open(4, 4);
        let bad = |agents: &[([i64; 2], [i64; 2])], sep| {
            Instance::from_coords("t", g.clone(), agents, sep).unwrap_err()
        };
        assert_eq!(bad(&[], 0.8), InstanceError::NoAgents);
        assert!(matches!(
            bad(&[([0, 0], [3, 3])], 0.0),
            InstanceError::BadSeparation(_)
        ));
        assert!(matches!(
            bad(&[([0, 0], [3, 3])], f64::NAN),
            InstanceError::BadSeparation(_)
        ));
        assert!(matches!(
            bad(&[([0, 4], [3, 3])], 0.8),
            InstanceError::OutsideMap {
                agent: 0,
                field: "start",
                ..
            }
        ));
        assert!(matches!(
            bad(&[([0, 0], [1, 1])], 0.8),
            InstanceError::Blocked {
                agent: 0,
                field: "goal",
                ..
            }
        ));
        assert!(matches!(
            bad(&[([0, 0], [3, 3]), ([0, 0], [2, 3])], 0.8),
            InstanceError::TooClose {
                first: 0,
                second: 1,
                field: "start",
                ..
            }
        ));
        // Adjacent goals are fine at 0.8 but not at 1.0 (distance 1 is not greater than 1).
        let ok = [([0, 0], [3, 3]), ([2, 0], [2, 3])];
        assert!(Instance::from_coords("t", g.clone(), &ok, 0.8).is_ok());
        assert!(matches!(
            bad(&ok, 1.0),
            InstanceError::TooClose { field: "goal", .. }
        ));
    }

    #[test]
    fn a_start_may_equal_its_own_goal() {
        let g = open(3, 3);
        assert!(Instance::from_coords("t", g, &[([0, 0], [0, 0])], 0.8).is_ok());
    }
}
