//! Retiming: a plan made under the classic rule executed again under a finer separation rule
//! below 1, keeping its routes and the order in which agents visit every cell, and waiting
//! where the finer rule demands it.
//!
//! This is the action-dependency-graph execution of Hönig et al. (*Persistent and Robust
//! Execution of MAPF Schedules in Warehouses*, RA-L 2019). Each agent's path is reduced to its
//! sequence of cells (waits dropped), and every cell's visitors are ranked by when they enter
//! it in the given plan. The execution then advances in unit steps: an agent enters its next
//! cell only in its turn, once every earlier visitor has entered and left it; otherwise it
//! waits. Entering a cell that is empty at the start of the step is legal below a separation
//! of 1 (two moves there conflict only through a cell one of them starts on or both enter;
//! a test of [`crate::model::separation`] checks this against the rule, and turns keep two
//! agents from entering one cell). An agent may also enter a cell its earlier visitor leaves
//! in the same step — a train moving at full speed — when the rule allows the pair of moves,
//! which is asked of [`crate::model::separation`] (at 0.8 it allows straight following and
//! refuses following at a right angle, which then costs the follower one step).
//!
//! The result keeps the rule by construction and is never slower than the given plan's
//! timing where every following is allowed. It cannot do better with the visiting order
//! fixed: each agent already moves as early as that order allows, so a cheaper plan needs a
//! different classic plan, one with less right-angle following. The execution can stall
//! only where agents follow each other round a cycle of cells within one step (a rotation:
//! each waits for the one ahead to leave): that is reported as [`RetimeError::Rotation`].
//! From a separation of 1 on, agents on neighbouring cells conflict, so the classic plan's
//! configurations are themselves illegal and retiming does not apply
//! ([`RetimeError::Separation`]).

use thiserror::Error;

use crate::model::{Cell, Grid, Plan, SeparationRule, trim_final_waits};

/// Why a plan could not be retimed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum RetimeError {
    /// The rule's separation is 1 or more.
    #[error("retiming applies to separations below 1, not {0}")]
    Separation(f64),
    /// These agents follow each other round a cycle of cells in one step of the given plan,
    /// so each waits for the next to leave, forever.
    #[error("agents {0:?} rotate round a cycle of cells in one step; retiming cannot order them")]
    Rotation(Vec<usize>),
    /// No agent could move although some have not arrived (a plan that breaks the classic
    /// rule can order the visits of a cell inconsistently).
    #[error("retiming stalled at step {step}: no agent can enter its next cell")]
    Stalled {
        /// The step at which no agent could move.
        step: usize,
    },
    /// The caller's stop held before every agent had arrived.
    #[error("retiming stopped at step {step}")]
    Stopped {
        /// The steps made before the stop.
        step: usize,
    },
}

const NONE: u32 = u32::MAX;

/// One agent's decision in the current step.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Verdict {
    Undecided,
    /// Waiting for the verdict of the agent ahead (on the cell it enters next).
    Deciding,
    Moves,
    Waits,
}

/// `plan`'s routes on `grid`, retimed to `rule` (see the module docs). Every path must be a
/// non-empty sequence of waits and unit moves on `grid`, and the plan valid under the
/// classic rule (the result of any other may stall, or share a start).
///
/// `stop` is asked once before every step: where right-angle followings chain in a crowd the
/// retimed plan can be tens of thousands of steps long (den520d with 8000 agents at 0.8:
/// 55 083 steps, 20 s of retiming), so a run's deadline must be able to end it.
pub fn retime(
    plan: &Plan,
    grid: &Grid,
    rule: &SeparationRule,
    mut stop: impl FnMut() -> bool,
) -> Result<Plan, RetimeError> {
    if rule.separation() >= 1.0 {
        return Err(RetimeError::Separation(rule.separation()));
    }
    let n = plan.num_agents();
    // Each agent's route, flat: agent i's cells are seq[off[i]..off[i + 1]], and rank[v] is
    // visit v's place among the visitors of its cell.
    let mut seq: Vec<Cell> = Vec::new();
    let mut off = Vec::with_capacity(n + 1);
    let mut visits: Vec<(Cell, u32, u32)> = Vec::new();
    for p in &plan.paths {
        off.push(seq.len());
        for (t, &c) in p.iter().enumerate() {
            if seq.len() == off[off.len() - 1] || seq[seq.len() - 1] != c {
                visits.push((c, t as u32, seq.len() as u32));
                seq.push(c);
            }
        }
    }
    off.push(seq.len());
    visits.sort_unstable();
    let mut rank = vec![0u32; seq.len()];
    for (k, &(c, _, v)) in visits.iter().enumerate() {
        rank[v as usize] = if k > 0 && visits[k - 1].0 == c {
            rank[visits[k - 1].2 as usize] + 1
        } else {
            0
        };
    }
    drop(visits);

    // Per cell: visits that have entered it, visits that have left it, who is on it now.
    let mut entered = vec![0u32; grid.len()];
    let mut left = vec![0u32; grid.len()];
    let mut occupant = vec![NONE; grid.len()];
    // Per agent: the index into `seq` of its current cell.
    let mut at: Vec<usize> = off[..n].to_vec();
    let mut paths: Vec<Vec<Cell>> = Vec::with_capacity(n);
    for i in 0..n {
        let c = seq[at[i]];
        entered[c.index()] += 1;
        occupant[c.index()] = i as u32;
        paths.push(vec![c]);
    }
    let mut active: Vec<u32> = (0..n as u32)
        .filter(|&i| at[i as usize] + 1 < off[i as usize + 1])
        .collect();
    let mut verdict = vec![Verdict::Waits; n];
    let mut chain: Vec<u32> = Vec::new();
    let mut moving: Vec<u32> = Vec::new();
    let mut step = 0;
    while !active.is_empty() {
        if stop() {
            return Err(RetimeError::Stopped { step });
        }
        for &i in &active {
            verdict[i as usize] = Verdict::Undecided;
        }
        for &i in &active {
            // Walk ahead through the agents on the cells to enter, to one whose verdict
            // needs no other, then settle the chain back to front.
            chain.clear();
            let mut j = i as usize;
            loop {
                match verdict[j] {
                    Verdict::Moves | Verdict::Waits => break,
                    Verdict::Deciding => {
                        let from = chain.iter().position(|&k| k as usize == j).unwrap_or(0);
                        let mut cycle: Vec<usize> =
                            chain[from..].iter().map(|&k| k as usize).collect();
                        cycle.sort_unstable();
                        return Err(RetimeError::Rotation(cycle));
                    }
                    Verdict::Undecided => {}
                }
                let v = at[j] + 1;
                let c = seq[v].index();
                verdict[j] = if entered[c] != rank[v] {
                    Verdict::Waits
                } else if left[c] == rank[v] {
                    Verdict::Moves
                } else {
                    chain.push(j as u32);
                    verdict[j] = Verdict::Deciding;
                    j = occupant[c] as usize;
                    continue;
                };
                break;
            }
            while let Some(f) = chain.pop() {
                let f = f as usize;
                let (a, u) = (seq[at[f]], seq[at[f] + 1]);
                let l = occupant[u.index()] as usize;
                let follows =
                    verdict[l] == Verdict::Moves && !rule.conflict(grid, a, u, u, seq[at[l] + 1]);
                verdict[f] = if follows {
                    Verdict::Moves
                } else {
                    Verdict::Waits
                };
            }
        }
        moving.clear();
        moving.extend(
            active
                .iter()
                .copied()
                .filter(|&i| verdict[i as usize] == Verdict::Moves),
        );
        if moving.is_empty() {
            return Err(RetimeError::Stalled { step });
        }
        // Leave first, then enter: a follower takes the cell its leader vacates.
        for &i in &moving {
            let c = seq[at[i as usize]].index();
            left[c] += 1;
            if occupant[c] == i {
                occupant[c] = NONE;
            }
        }
        for &i in &moving {
            let i = i as usize;
            at[i] += 1;
            let c = seq[at[i]].index();
            entered[c] += 1;
            occupant[c] = i as u32;
        }
        for &i in &active {
            let i = i as usize;
            paths[i].push(seq[at[i]]);
        }
        active.retain(|&i| at[i as usize] + 1 < off[i as usize + 1]);
        step += 1;
    }
    for p in &mut paths {
        trim_final_waits(p);
    }
    Ok(Plan::new(paths))
}
