//! The validator: does a joint plan solve an instance under the motion and separation rules
//! of [`crate::model`], and what does it cost?
//!
//! It checks a plan by its cells' coordinates (a result line's raw coordinates are turned into
//! cells first), trusting nothing a solver computed.
//! Every path is checked for its start, its goal, free cells and primitive steps, and every
//! pair of agents at every second is checked with the separation formula itself
//! ([`conflicts_exact`] on the segment coordinates), not with the solvers' tabulated rule, so
//! a fault in the table cannot hide a fault in a plan. The metrics are then recomputed.

use super::grid::Cell;
use super::instance::Instance;
use super::plan::{Metrics, Plan};
use super::separation::{conflicts_exact, min_distance_sq};

/// The first thing wrong with a plan. Agents are 0-based; `t` is the time in seconds.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// Not one path per agent.
    #[error("the plan has {got} paths for {expected} agents")]
    AgentCount {
        /// Paths in the plan.
        got: usize,
        /// Agents in the instance.
        expected: usize,
    },
    /// A path with no cells.
    #[error("agent {agent}: the path is empty")]
    EmptyPath {
        /// The agent.
        agent: usize,
    },
    /// A path does not begin at the agent's start.
    #[error("agent {agent}: the path starts at {got:?}, not at the start {expected:?}")]
    WrongStart {
        /// The agent.
        agent: usize,
        /// The first cell of the path.
        got: [i64; 2],
        /// The agent's start.
        expected: [i64; 2],
    },
    /// A path does not end at the agent's goal.
    #[error("agent {agent}: the path ends at {got:?}, not at the goal {expected:?}")]
    WrongGoal {
        /// The agent.
        agent: usize,
        /// The last cell of the path.
        got: [i64; 2],
        /// The agent's goal.
        expected: [i64; 2],
    },
    /// A cell outside the map or on an obstacle.
    #[error("agent {agent}, t={t}: {cell:?} is {what}")]
    BadCell {
        /// The agent.
        agent: usize,
        /// The time.
        t: usize,
        /// The cell.
        cell: [i64; 2],
        /// `outside the map` or `a blocked cell`.
        what: &'static str,
    },
    /// Two consecutive cells that are neither equal nor 4-adjacent.
    #[error("agent {agent}, t={t}: {from:?} -> {to:?} is not a wait or a unit step")]
    BadStep {
        /// The agent.
        agent: usize,
        /// The time of the step's start.
        t: usize,
        /// The cell at `t`.
        from: [i64; 2],
        /// The cell at `t + 1`.
        to: [i64; 2],
    },
    /// Two agents break the separation during the step from `t` to `t + 1`.
    #[error(
        "agents {first} and {second} come {distance:.3} apart between t={t} and t={} (separation {separation})",
        t + 1
    )]
    Conflict {
        /// The lower-numbered agent.
        first: usize,
        /// The higher-numbered agent.
        second: usize,
        /// The step's start time.
        t: usize,
        /// Their smallest distance in the step.
        distance: f64,
        /// The separation required.
        separation: f64,
    },
}

/// Checks a plan given as raw `[x, y]` coordinates (as read from a result line) and returns
/// its metrics.
pub fn validate_coords(instance: &Instance, paths: &[Vec<[i64; 2]>]) -> Result<Metrics, PlanError> {
    let grid = instance.grid();
    // A point off the map becomes `Cell::NONE`, which the route check reports as such, with
    // the point as given.
    let cells = paths
        .iter()
        .map(|p| {
            p.iter()
                .map(|q| grid.cell_at(q[0], q[1]).unwrap_or(Cell::NONE))
                .collect()
        })
        .collect();
    let plan = Plan::new(cells);
    check_routes(instance, &plan, |i, t| paths[i][t])?;
    separation_and_metrics(instance, &plan)
}

/// Checks a plan of cells and returns its metrics: linear in the plan's cells (each agent at
/// each second is compared only with the agents within the rule's reach), without converting
/// the plan to coordinates, so a plan of tens of millions of cells is checked in well under a
/// second.
pub fn validate(instance: &Instance, plan: &Plan) -> Result<Metrics, PlanError> {
    let grid = instance.grid();
    check_routes(instance, plan, |i, t| {
        let c = plan.paths[i][t];
        if c.index() < grid.len() {
            let (x, y) = grid.xy(c);
            [i64::from(x), i64::from(y)]
        } else {
            [-1, -1]
        }
    })?;
    separation_and_metrics(instance, plan)
}

/// Checks that `plan` has a path per agent, each from its start to its goal through free
/// cells of the map in unit steps; errors name the points by `point(agent, t)`.
fn check_routes(
    instance: &Instance,
    plan: &Plan,
    point: impl Fn(usize, usize) -> [i64; 2],
) -> Result<(), PlanError> {
    let grid = instance.grid();
    if plan.paths.len() != instance.num_agents() {
        return Err(PlanError::AgentCount {
            got: plan.paths.len(),
            expected: instance.num_agents(),
        });
    }
    let xy = |c: Cell| {
        let (x, y) = grid.xy(c);
        [i64::from(x), i64::from(y)]
    };
    for (i, (path, agent)) in plan.paths.iter().zip(instance.agents()).enumerate() {
        let (Some(&first), Some(&last)) = (path.first(), path.last()) else {
            return Err(PlanError::EmptyPath { agent: i });
        };
        if first != agent.start {
            return Err(PlanError::WrongStart {
                agent: i,
                got: point(i, 0),
                expected: xy(agent.start),
            });
        }
        if last != agent.goal {
            return Err(PlanError::WrongGoal {
                agent: i,
                got: point(i, path.len() - 1),
                expected: xy(agent.goal),
            });
        }
        for (t, &c) in path.iter().enumerate() {
            if c.index() >= grid.len() || !grid.is_free(c) {
                return Err(PlanError::BadCell {
                    agent: i,
                    t,
                    cell: point(i, t),
                    what: if c.index() >= grid.len() {
                        "outside the map"
                    } else {
                        "a blocked cell"
                    },
                });
            }
            if t > 0 && path[t - 1] != c && grid.manhattan(path[t - 1], c) != 1 {
                return Err(PlanError::BadStep {
                    agent: i,
                    t: t - 1,
                    from: point(i, t - 1),
                    to: point(i, t),
                });
            }
        }
    }
    Ok(())
}

/// The separation check and the metrics of a plan whose paths are known to be well formed.
fn separation_and_metrics(instance: &Instance, plan: &Plan) -> Result<Metrics, PlanError> {
    let grid = instance.grid();
    let lens: Vec<usize> = plan.paths.iter().map(Vec::len).collect();
    let at = |i: usize, t: usize| {
        let (x, y) = grid.xy(super::plan::cell_at(&plan.paths[i], t));
        [i64::from(x), i64::from(y)]
    };
    if let Some(e) = first_conflict(&lens, at, instance.separation()) {
        return Err(e);
    }
    Ok(plan.metrics(instance))
}

/// The first pair of agents and second at which raw paths (each non-empty, agents resting on
/// their last cell) come not more than `separation` apart, in order of time, then agents.
pub fn separation_violation(paths: &[Vec<[i64; 2]>], separation: f64) -> Option<PlanError> {
    let lens: Vec<usize> = paths.iter().map(Vec::len).collect();
    first_conflict(
        &lens,
        |i, t| paths[i][t.min(paths[i].len() - 1)],
        separation,
    )
}

/// [`separation_violation`] of paths of lengths `lens`, agent `i` being at `at(i, t)` at time
/// `t` (the caller clamps `t` to the path's end).
///
/// Two agents more than `⌊separation⌋ + 2` apart along x or y at the start of a second cannot
/// come within the separation during it (each moves at most 1), so beyond a few dozen agents
/// (and when the paths' bounding box is not vastly larger than the team) only pairs that
/// close are checked: linear work per second instead of quadratic, with the same answer.
fn first_conflict(
    lens: &[usize],
    at: impl Fn(usize, usize) -> [i64; 2],
    separation: f64,
) -> Option<PlanError> {
    let n = lens.len();
    let sep_sq = separation * separation;
    let horizon = lens.iter().map(|l| l - 1).max().unwrap_or(0);
    // Every agent's position at the start and the end of the current second, read once.
    let mut from: Vec<[i64; 2]> = (0..n).map(|i| at(i, 0)).collect();
    let mut to: Vec<[i64; 2]> = from.clone();
    let conflict = |from: &[[i64; 2]], to: &[[i64; 2]], i: usize, j: usize| {
        let (a0, a1, b0, b1) = (from[i], to[i], from[j], to[j]);
        let r = (a0[0] - b0[0], a0[1] - b0[1]);
        let v = (
            (a1[0] - a0[0]) - (b1[0] - b0[0]),
            (a1[1] - a0[1]) - (b1[1] - b0[1]),
        );
        conflicts_exact(r, v, sep_sq)
    };
    let report = |from: &[[i64; 2]], to: &[[i64; 2]], i: usize, j: usize, t: usize| {
        let f = |p: [i64; 2]| [p[0] as f64, p[1] as f64];
        let distance = min_distance_sq(f(from[i]), f(to[i]), f(from[j]), f(to[j])).sqrt();
        Some(PlanError::Conflict {
            first: i,
            second: j,
            t,
            distance,
            separation,
        })
    };
    let reach = separation.floor() as i64 + 2;
    // For each move of an agent, the offsets within `reach` at which another agent making
    // some move could conflict with it: the only cells its scan must look at (at 0.5 or 0.8
    // about a third of the square).
    let near: [Vec<(i64, i64)>; 5] = std::array::from_fn(|a| {
        let ma = MOVES[a];
        let mut v = Vec::new();
        for dy in -reach..=reach {
            for dx in -reach..=reach {
                if MOVES.iter().any(|mb| {
                    let r = (-dx, -dy);
                    conflicts_exact(r, (ma.0 - mb.0, ma.1 - mb.1), sep_sq)
                }) {
                    v.push((dx, dy));
                }
            }
        }
        v
    });
    // Agents bucketed by cell over the paths' bounding box, as linked lists in flat arrays
    // (head per cell, next per agent), rebuilt every second; each agent looks at the cells
    // within `reach` of its own.
    let (mut lo, mut hi) = ([i64::MAX; 2], [i64::MIN; 2]);
    for (i, &len) in lens.iter().enumerate() {
        for t in 0..len {
            let c = at(i, t);
            for d in 0..2 {
                lo[d] = lo[d].min(c[d]);
                hi[d] = hi[d].max(c[d]);
            }
        }
    }
    let (bw, bh) = ((hi[0] - lo[0] + 1) as usize, (hi[1] - lo[1] + 1) as usize);
    const END: u32 = u32::MAX;
    let bucketed = n > 64 && bw.saturating_mul(bh) <= (4 * n + 1) << 20;
    let mut head = vec![END; if bucketed { bw * bh } else { 0 }];
    let mut next = vec![END; n];
    let mut cell = vec![(0usize, 0usize); n];
    // A horizon of 0 still has one instant to check: everyone standing at the start.
    for t in 0..horizon.max(1) {
        for k in 0..n {
            if t > 0 {
                from[k] = to[k];
            }
            if t < lens[k] {
                to[k] = at(k, t + 1);
            }
        }
        // Two agents that both wait keep their distance through the second, and it was
        // checked at the end of the one before: after the first second only pairs with a
        // `moving` agent are checked, from its side. Such a pair's conflict would have been
        // found a second earlier, so the first conflict found is the same.
        let moving = |k: usize| t == 0 || from[k] != to[k];
        if !bucketed {
            for j in 0..n {
                for i in 0..j {
                    if conflict(&from, &to, i, j) {
                        return report(&from, &to, i, j, t);
                    }
                }
            }
            continue;
        }
        for (k, c) in from.iter().enumerate() {
            cell[k] = ((c[0] - lo[0]) as usize, (c[1] - lo[1]) as usize);
            head[cell[k].1 * bw + cell[k].0] = END;
        }
        for (k, &(x, y)) in cell.iter().enumerate() {
            next[k] = head[y * bw + x];
            head[y * bw + x] = k as u32;
        }
        let mut first: Option<(usize, usize)> = None;
        for (j, &(x, y)) in cell.iter().enumerate() {
            if !moving(j) {
                continue;
            }
            let m = (to[j][0] - from[j][0], to[j][1] - from[j][1]);
            for &(dx, dy) in &near[move_index(m)] {
                let (xx, yy) = (x as i64 + dx, y as i64 + dy);
                if xx < 0 || yy < 0 || xx >= bw as i64 || yy >= bh as i64 {
                    continue;
                }
                let mut i = head[yy as usize * bw + xx as usize];
                while i != END {
                    let iu = i as usize;
                    i = next[iu];
                    let pair = (j.max(iu), j.min(iu));
                    if iu != j
                        && (iu < j || !moving(iu))
                        && first.is_none_or(|f| pair < f)
                        && conflict(&from, &to, pair.1, pair.0)
                    {
                        first = Some(pair);
                    }
                }
            }
        }
        if let Some((j, i)) = first {
            return report(&from, &to, i, j, t);
        }
    }
    None
}

/// The five primitive moves as `(dx, dy)`, in [`move_index`] order.
const MOVES: [(i64, i64); 5] = [(0, 0), (1, 0), (-1, 0), (0, 1), (0, -1)];

/// The index in [`MOVES`] of a primitive move.
fn move_index(m: (i64, i64)) -> usize {
    match m {
        (1, 0) => 1,
        (-1, 0) => 2,
        (0, 1) => 3,
        (0, -1) => 4,
        _ => 0,
    }
}
