//! Greedy steering in the joint state space: the "local planner" of graph RRT\*.
//!
//! Two joint states are connected when a greedy search finds a separated path between them
//! (the authors' code's `greedySearch`). In each joint step every agent independently takes the
//! free neighbour that brings it strictly closer to its own component of the target (ties by
//! the seeded RNG), or waits once it is there; the step is kept only if every pair of agents
//! keeps the separation. With `steer_wait` (towards the joint goal, or always), a conflicting
//! pair is first resolved by making one of the two (by the RNG) wait this second, as long as
//! some agent still moves; the distance left still falls every step, so the walk ends. "Closer" is the true BFS distance when the component is the agent's
//! own goal (so goal-bound moves walk shortest paths around obstacles) and Manhattan
//! elsewhere, or Manhattan everywhere when configured. An *extension* stops at the first
//! conflict, at the target or after `max_steps`, and keeps what it reached; a *connection*
//! must reach its target exactly or fails. Both record the edge's moves and its cost under
//! [`Objective::Cost`] (see [`crate::model::Objective`]).

use crate::model::{Cell, DistanceTable, Grid, Move, Objective, Problem, SeparationRule};

use super::config::{SteerHeuristic, SteerWait};
use crate::rng::{Rng, below};

/// How a greedy search ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reach {
    /// The target itself.
    Target,
    /// Somewhere short of it (extension only).
    Partial,
    /// Nowhere: not even one step (extension), or the target was missed (connection).
    Failed,
}

/// A greedy edge: its moves (one byte per agent per step), end state and cost.
#[derive(Clone, Debug, Default)]
pub struct Edge {
    /// The moves, `n` bytes per joint step, [`Move::index`] values.
    pub moves: Vec<u8>,
    /// The state reached.
    pub end: Vec<u32>,
    /// The edge's cost.
    pub cost: u32,
}

/// The move byte of a wait.
const WAIT: u8 = Move::Wait as u8;

/// The greedy steering of one problem, with its scratch buffers.
pub struct Steer<'a> {
    grid: &'a Grid,
    rule: &'a SeparationRule,
    n: usize,
    goals: Vec<u32>,
    dist: Vec<&'a DistanceTable>,
    true_distance: bool,
    wait: SteerWait,
    use_table: Vec<bool>,
    next: Vec<u32>,
    mv: Vec<u8>,
    xy: Vec<(i32, i32)>,
}

impl<'a> Steer<'a> {
    /// The steering of `problem`.
    /// The steering of `problem`; `wait` says when an agent whose step breaks the separation
    /// waits instead (see the module docs).
    pub fn new(problem: &'a Problem, heuristic: SteerHeuristic, wait: SteerWait) -> Steer<'a> {
        let n = problem.num_agents();
        Steer {
            grid: problem.grid(),
            rule: problem.rule(),
            n,
            goals: (0..n).map(|i| problem.goal(i).0).collect(),
            dist: problem.distances(),
            true_distance: heuristic == SteerHeuristic::Bfs,
            wait,
            use_table: vec![false; n],
            next: vec![0; n],
            mv: vec![0; n],
            xy: vec![(0, 0); n],
        }
    }

    /// Greedy extension from `from` towards `target`, at most `max_steps` joint steps.
    pub fn extend(
        &mut self,
        from: &[u32],
        target: &[u32],
        max_steps: u32,
        rng: &mut Rng,
        edge: &mut Edge,
    ) -> Reach {
        self.greedy(from, target, max_steps, None, rng, edge)
    }

    /// Greedy connection from `from` to exactly `to`, abandoned as soon as its cost so far
    /// plus the agents' remaining distances reaches `budget` (it could not be cheaper).
    pub fn connect(
        &mut self,
        from: &[u32],
        to: &[u32],
        budget: u32,
        rng: &mut Rng,
        edge: &mut Edge,
    ) -> bool {
        self.greedy(from, to, u32::MAX, Some(budget), rng, edge) == Reach::Target
    }

    fn greedy(
        &mut self,
        from: &[u32],
        target: &[u32],
        max_steps: u32,
        budget: Option<u32>,
        rng: &mut Rng,
        edge: &mut Edge,
    ) -> Reach {
        let n = self.n;
        let exact = budget.is_some();
        let budget = budget.unwrap_or(u32::MAX);
        edge.moves.clear();
        edge.end.clear();
        edge.end.extend_from_slice(from);
        edge.cost = 0;
        for ((u, &t), &g) in self.use_table.iter_mut().zip(target).zip(&self.goals) {
            *u = self.true_distance && t == g;
        }
        let wait = match self.wait {
            SteerWait::Never => false,
            SteerWait::Goal => target == self.goals.as_slice(),
            SteerWait::Always => true,
        };
        let mut steps = 0;
        loop {
            if edge.end == target {
                return Reach::Target;
            }
            if steps == max_steps {
                return Reach::Partial;
            }
            let mut moved = false;
            // Every agent-move costs 1: cost so far + remaining distances bounds the edge.
            let mut bound = edge.cost;
            for i in 0..n {
                let c = edge.end[i];
                let t = target[i];
                self.mv[i] = WAIT;
                self.next[i] = c;
                if c == t {
                    continue;
                }
                let table = self.dist[i];
                let use_table = self.use_table[i];
                let d = if use_table {
                    table.get(Cell(c))
                } else {
                    self.grid.manhattan(Cell(c), Cell(t))
                };
                bound += d;
                let targets = self.grid.steps(Cell(c));
                let mut best = d;
                let mut ties = 0u64;
                for (m, &nc) in targets.iter().enumerate().skip(1) {
                    if nc == Cell::NONE {
                        continue;
                    }
                    let dd = if use_table {
                        table.get(nc)
                    } else {
                        self.grid.manhattan(nc, Cell(t))
                    };
                    if dd < best {
                        best = dd;
                        ties = 1;
                        self.mv[i] = m as u8;
                    } else if dd == best && ties > 0 {
                        ties += 1;
                        if below(rng, ties) == 0 {
                            self.mv[i] = m as u8;
                        }
                    }
                }
                if ties == 0 {
                    // Stuck behind an obstacle (Manhattan only): no exact connection.
                    if exact {
                        return Reach::Failed;
                    }
                    continue;
                }
                self.next[i] = targets[self.mv[i] as usize].0;
                moved = true;
            }
            if bound >= budget {
                return Reach::Failed;
            }
            if moved && wait {
                moved = self.hold_conflicting(&edge.end, rng);
            }
            if !moved || self.conflict(&edge.end).is_some() {
                return if exact || steps == 0 {
                    Reach::Failed
                } else {
                    Reach::Partial
                };
            }
            for i in 0..n {
                edge.cost += Objective::Cost.step_cost(
                    Cell(self.goals[i]),
                    Cell(edge.end[i]),
                    Cell(self.next[i]),
                );
            }
            edge.moves.extend_from_slice(&self.mv);
            edge.end.copy_from_slice(&self.next);
            steps += 1;
        }
    }

    /// Resolves the conflicts of the joint step `cur → self.next` by making agents wait: of
    /// each conflicting pair, one (by the seeded RNG) that still moves. True while some agent
    /// still moves; the step may still conflict (two waiting agents, say).
    fn hold_conflicting(&mut self, cur: &[u32], rng: &mut Rng) -> bool {
        for _ in 0..self.n {
            let Some((i, j)) = self.conflict(cur) else {
                return true;
            };
            let k = match (self.mv[i] == WAIT, self.mv[j] == WAIT) {
                (false, false) => [i, j][below(rng, 2) as usize],
                (false, true) => i,
                (true, false) => j,
                (true, true) => return false,
            };
            self.mv[k] = WAIT;
            self.next[k] = cur[k];
            if self.mv.iter().all(|&m| m == WAIT) {
                return false;
            }
        }
        true
    }

    /// The first pair of agents whose moves in the joint step `cur → self.next` (moves
    /// `self.mv`) break the separation.
    fn conflict(&mut self, cur: &[u32]) -> Option<(usize, usize)> {
        let n = self.n;
        for (i, &c) in cur.iter().enumerate() {
            let (x, y) = self.grid.xy(Cell(c));
            self.xy[i] = (x as i32, y as i32);
        }
        for i in 0..n {
            let (xi, yi) = self.xy[i];
            let mi = Move::ALL[self.mv[i] as usize];
            for j in i + 1..n {
                let (xj, yj) = self.xy[j];
                let mj = Move::ALL[self.mv[j] as usize];
                if self.rule.conflict_moves(xi - xj, yi - yj, mi, mj) {
                    return Some((i, j));
                }
            }
        }
        None
    }
}
