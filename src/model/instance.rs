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
    /// More agents than [`crate::limits::MAX_AGENTS`], or more than their distance tables'
    /// memory allows on this map ([`crate::limits::MAX_TABLE_BYTES`]).
    #[error("{0}")]
    Limit(crate::limits::LimitError),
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

/// Checks `agents` against [`crate::limits::MAX_AGENTS`] and, with the bytes each agent's
/// distance table reserves on `grid`, against [`crate::limits::MAX_TABLE_BYTES`].
fn check_agent_count(grid: &Grid, agents: usize) -> Result<(), InstanceError> {
    use crate::limits::{LimitError, MAX_AGENTS, MAX_TABLE_BYTES, bytes, check_count};
    check_count("MAX_AGENTS", agents as u64, MAX_AGENTS as u64, "agents")
        .map_err(InstanceError::Limit)?;
    let per_agent = super::distance::DistanceTable::reserved_bytes(grid);
    let total = per_agent.saturating_mul(agents as u64);
    if total > MAX_TABLE_BYTES {
        return Err(InstanceError::Limit(LimitError {
            name: "MAX_TABLE_BYTES",
            limit: bytes(MAX_TABLE_BYTES),
            what: format!(
                "the distance tables of {agents} agents on this {}×{} map ({} each, {} in all)",
                grid.width(),
                grid.height(),
                bytes(per_agent),
                bytes(total)
            ),
        }));
    }
    Ok(())
}

/// The first pair `(i, j)`, `i < j`, of `cells` not more than `separation` apart: the least
/// `j`, and for it the least `i`. Within [`MAX_SEPARATION`] each cell is looked up at every
/// offset the separation reaches, in a hash of the cells so far — linear in the agents, where
/// comparing every pair took 8.8 s at 50 000 agents. Beyond it (an instance refused anyway)
/// the pairs are compared: agents more than 100 cells apart are few on any map, and a
/// conflict ends the scan.
fn first_too_close(grid: &Grid, cells: &[Cell], separation: f64) -> Option<(usize, usize)> {
    let sep_sq = separation * separation;
    let xy = |c: Cell| {
        let (x, y) = grid.xy(c);
        (i64::from(x), i64::from(y))
    };
    if separation > MAX_SEPARATION {
        for j in 0..cells.len() {
            for i in 0..j {
                let ((ax, ay), (bx, by)) = (xy(cells[i]), xy(cells[j]));
                if conflicts_exact((ax - bx, ay - by), (0, 0), sep_sq) {
                    return Some((i, j));
                }
            }
        }
        return None;
    }
    let reach = separation.floor() as i64;
    let offsets: Vec<(i64, i64)> = (-reach..=reach)
        .flat_map(|dy| (-reach..=reach).map(move |dx| (dx, dy)))
        .filter(|&r| conflicts_exact(r, (0, 0), sep_sq))
        .collect();
    let mut seen: rustc_hash::FxHashMap<Cell, usize> = rustc_hash::FxHashMap::default();
    seen.reserve(cells.len());
    for (j, &c) in cells.iter().enumerate() {
        let (x, y) = xy(c);
        let first = offsets
            .iter()
            .filter_map(|&(dx, dy)| grid.cell_at(x + dx, y + dy))
            .filter_map(|n| seen.get(&n).copied())
            .min();
        if let Some(i) = first {
            return Some((i, j));
        }
        // The cells so far are pairwise apart, so no cell is seen twice.
        seen.insert(c, j);
    }
    None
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
        check_agent_count(&grid, agents.len())?;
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
        check_agent_count(&grid, agents.len())?;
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
        for field in ["start", "goal"] {
            let cells: Vec<Cell> = agents
                .iter()
                .map(|a| if field == "start" { a.start } else { a.goal })
                .collect();
            if let Some((first, second)) = first_too_close(&grid, &cells, separation) {
                return Err(InstanceError::TooClose {
                    first,
                    second,
                    field,
                    separation,
                });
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

    #[test]
    fn the_hashed_distinctness_check_finds_the_pair_comparing_every_pair_finds() {
        // Every pair compared, as the definition says: the least second agent, then the least
        // first.
        let brute = |grid: &Grid, cells: &[Cell], sep: f64| {
            (0..cells.len()).find_map(|j| {
                (0..j)
                    .find(|&i| {
                        let ((ax, ay), (bx, by)) = (grid.xy(cells[i]), grid.xy(cells[j]));
                        let r = (i64::from(ax) - i64::from(bx), i64::from(ay) - i64::from(by));
                        conflicts_exact(r, (0, 0), sep * sep)
                    })
                    .map(|i| (i, j))
            })
        };
        let grid = Grid::new(23, 17, |_, _| true);
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = |n: u64| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state % n
        };
        let mut found = 0;
        for round in 0..400 {
            let n = 1 + next(40) as usize;
            let cells: Vec<Cell> = (0..n)
                .map(|_| Cell(next(grid.len() as u64) as u32))
                .collect();
            for sep in [0.5, 0.8, 1.0, 1.5, 2.3, 4.0, 150.0] {
                let want = brute(&grid, &cells, sep);
                assert_eq!(first_too_close(&grid, &cells, sep), want, "{round} {sep}");
                found += usize::from(want.is_some());
            }
        }
        assert!(found > 1000, "{found}");
    }

    #[test]
    fn agent_counts_beyond_the_limits_are_refused_before_the_agents_are_read() {
        let g = open(4, 4);
        let too_many = vec![([0, 0], [0, 0]); crate::limits::MAX_AGENTS + 1];
        let e = Instance::from_coords("t", g, &too_many, 0.5).unwrap_err();
        assert!(e.to_string().contains("MAX_AGENTS"), "{e}");
        // On a tiled map each agent's table reserves its index of tiles up front.
        let big = Arc::new(Grid::new(1024, 1024, |_, _| true));
        let per = crate::model::DistanceTable::reserved_bytes(&big);
        let n = (crate::limits::MAX_TABLE_BYTES / per + 1) as usize;
        let agents: Vec<([i64; 2], [i64; 2])> = (0..n as i64)
            .map(|i| ([i % 1024, i / 1024], [i % 1024, i / 1024]))
            .collect();
        let e = Instance::from_coords("t", big.clone(), &agents, 0.5).unwrap_err();
        assert!(e.to_string().contains("MAX_TABLE_BYTES"), "{e}");
        assert!(Instance::from_coords("t", big, &agents[..n - 1], 0.5).is_ok());
    }
}
