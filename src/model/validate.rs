//! The validator: does a joint plan solve an instance under the motion and separation rules
//! of [`crate::model`], and what does it cost?
//!
//! It checks a plan from its raw coordinates, trusting nothing a solver computed.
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
    if paths.len() != instance.num_agents() {
        return Err(PlanError::AgentCount {
            got: paths.len(),
            expected: instance.num_agents(),
        });
    }
    let xy = |c: Cell| {
        let (x, y) = grid.xy(c);
        [x as i64, y as i64]
    };
    let mut cells = Vec::with_capacity(paths.len());
    for (i, (path, agent)) in paths.iter().zip(instance.agents()).enumerate() {
        let (Some(&first), Some(&last)) = (path.first(), path.last()) else {
            return Err(PlanError::EmptyPath { agent: i });
        };
        if first != xy(agent.start) {
            return Err(PlanError::WrongStart {
                agent: i,
                got: first,
                expected: xy(agent.start),
            });
        }
        if last != xy(agent.goal) {
            return Err(PlanError::WrongGoal {
                agent: i,
                got: last,
                expected: xy(agent.goal),
            });
        }
        let mut out = Vec::with_capacity(path.len());
        for (t, &p) in path.iter().enumerate() {
            let Some(c) = grid.cell_at(p[0], p[1]) else {
                return Err(PlanError::BadCell {
                    agent: i,
                    t,
                    cell: p,
                    what: "outside the map",
                });
            };
            if !grid.is_free(c) {
                return Err(PlanError::BadCell {
                    agent: i,
                    t,
                    cell: p,
                    what: "a blocked cell",
                });
            }
            if t > 0 {
                let q = path[t - 1];
                if (p[0] - q[0]).abs() + (p[1] - q[1]).abs() > 1 {
                    return Err(PlanError::BadStep {
                        agent: i,
                        t: t - 1,
                        from: q,
                        to: p,
                    });
                }
            }
            out.push(c);
        }
        cells.push(out);
    }
    let plan = Plan::new(cells);
    if let Some(e) = separation_violation(paths, instance.separation()) {
        return Err(e);
    }
    Ok(plan.metrics(instance))
}

/// Checks a plan of cells and returns its metrics.
pub fn validate(instance: &Instance, plan: &Plan) -> Result<Metrics, PlanError> {
    let grid = instance.grid();
    let coords: Vec<Vec<[i64; 2]>> = plan
        .paths
        .iter()
        .map(|p| {
            p.iter()
                .map(|&c| {
                    if c.index() < grid.len() {
                        let (x, y) = grid.xy(c);
                        [x as i64, y as i64]
                    } else {
                        [-1, -1]
                    }
                })
                .collect()
        })
        .collect();
    validate_coords(instance, &coords)
}

/// The first pair of agents and second at which raw paths (each non-empty, agents resting on
/// their last cell) come not more than `separation` apart, in order of time, then agents.
///
/// Two agents more than `⌊separation⌋ + 2` apart along x or y at the start of a second cannot
/// come within the separation during it (each moves at most 1), so beyond a few dozen agents
/// (and when the paths' bounding box is not vastly larger than the team) only pairs that
/// close are checked: linear work per second instead of quadratic, with the same answer.
pub fn separation_violation(paths: &[Vec<[i64; 2]>], separation: f64) -> Option<PlanError> {
    let sep_sq = separation * separation;
    let horizon = paths.iter().map(|p| p.len() - 1).max().unwrap_or(0);
    let at = |p: &Vec<[i64; 2]>, t: usize| p[t.min(p.len() - 1)];
    let conflict = |i: usize, j: usize, t: usize| {
        let (a0, a1) = (at(&paths[i], t), at(&paths[i], t + 1));
        let (b0, b1) = (at(&paths[j], t), at(&paths[j], t + 1));
        let r = (a0[0] - b0[0], a0[1] - b0[1]);
        let v = (
            (a1[0] - a0[0]) - (b1[0] - b0[0]),
            (a1[1] - a0[1]) - (b1[1] - b0[1]),
        );
        conflicts_exact(r, v, sep_sq)
    };
    let report = |i: usize, j: usize, t: usize| {
        let (a0, a1) = (at(&paths[i], t), at(&paths[i], t + 1));
        let (b0, b1) = (at(&paths[j], t), at(&paths[j], t + 1));
        let f = |p: [i64; 2]| [p[0] as f64, p[1] as f64];
        let distance = min_distance_sq(f(a0), f(a1), f(b0), f(b1)).sqrt();
        Some(PlanError::Conflict {
            first: i,
            second: j,
            t,
            distance,
            separation,
        })
    };
    let reach = separation.floor() as i64 + 2;
    // Agents bucketed by cell over the paths' bounding box, as linked lists in flat arrays
    // (head per cell, next per agent), rebuilt every second; each agent looks at the cells
    // within `reach` of its own.
    let (mut lo, mut hi) = ([i64::MAX; 2], [i64::MIN; 2]);
    for c in paths.iter().flatten() {
        for d in 0..2 {
            lo[d] = lo[d].min(c[d]);
            hi[d] = hi[d].max(c[d]);
        }
    }
    let (bw, bh) = ((hi[0] - lo[0] + 1) as usize, (hi[1] - lo[1] + 1) as usize);
    const END: u32 = u32::MAX;
    let bucketed = paths.len() > 64 && bw.saturating_mul(bh) <= (4 * paths.len() + 1) << 20;
    let mut head = vec![END; if bucketed { bw * bh } else { 0 }];
    let mut next = vec![END; paths.len()];
    let mut cell = vec![(0usize, 0usize); paths.len()];
    // A horizon of 0 still has one instant to check: everyone standing at the start.
    for t in 0..horizon.max(1) {
        if !bucketed {
            for j in 0..paths.len() {
                for i in 0..j {
                    if conflict(i, j, t) {
                        return report(i, j, t);
                    }
                }
            }
            continue;
        }
        for (k, p) in paths.iter().enumerate() {
            let c = at(p, t);
            cell[k] = ((c[0] - lo[0]) as usize, (c[1] - lo[1]) as usize);
            head[cell[k].1 * bw + cell[k].0] = END;
        }
        for (k, &(x, y)) in cell.iter().enumerate() {
            next[k] = head[y * bw + x];
            head[y * bw + x] = k as u32;
        }
        // An agent at rest on its last cell keeps its position, so a pair of resting agents
        // is checked once, when the later of them comes to rest: at each second only pairs
        // with an `active` agent (not yet past its last cell) are checked, from its side.
        let active = |k: usize| t < paths[k].len();
        let r = reach as usize;
        let mut first: Option<(usize, usize)> = None;
        for (j, &(x, y)) in cell.iter().enumerate() {
            if !active(j) {
                continue;
            }
            for yy in y.saturating_sub(r)..(y + r + 1).min(bh) {
                for xx in x.saturating_sub(r)..(x + r + 1).min(bw) {
                    let mut i = head[yy * bw + xx];
                    while i != END {
                        let iu = i as usize;
                        i = next[iu];
                        let pair = (j.max(iu), j.min(iu));
                        if iu != j
                            && (iu < j || !active(iu))
                            && first.is_none_or(|f| pair < f)
                            && conflict(pair.1, pair.0, t)
                        {
                            first = Some(pair);
                        }
                    }
                }
            }
        }
        if let Some((j, i)) = first {
            return report(i, j, t);
        }
    }
    None
}
