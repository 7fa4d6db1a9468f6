//! The state sampler: where the tree is pulled next, and the bounds that say where a cheaper
//! plan can pass.
//!
//! A sample is only a target for greedy steering, never a vertex, so it need not be
//! collision-free or even consistent between agents — each agent's component is drawn on its
//! own. MA-RRT\* draws every component uniformly from the free cells; isMA-RRT\* draws a
//! common time `t` and puts each agent near where its own optimal single-agent path is at `t`
//! (Gaussian noise, snapped to the nearest free cell), which concentrates the samples where
//! good joint plans live; with probability `p_uniform` it draws a uniform sample instead, so
//! that every joint state keeps a chance of being sampled, which keeps the planner
//! probabilistically complete (`preset=original` sets it to 0, as the authors' code has it).
//! Both return the joint goal with probability `p_goal`.
//!
//! **Informed sampling** (Gammell et al.'s informed RRT\*, carried to the grid): once a plan of
//! cost `c` exists, a joint state can lie on a cheaper plan only if
//! `Σ_i from_start_i(x_i) + to_goal_i(x_i) < c` (BFS distances: each agent needs at least that
//! many moves to come and to go). With `informed`, uniform components are drawn from that set:
//! agent by agent (from a random first agent), each uniformly among the cells whose excess
//! over its own shortest path fits in the slack the agents before it left. The cells of every
//! agent are kept sorted by excess, so a draw is one binary search. These tables are built on
//! first use, once a plan exists: a solve that ends at its first plan never pays for them.

use std::collections::VecDeque;
use std::sync::OnceLock;

use crate::model::{Cell, DistanceTable, Problem, cell_at};
use crate::rng::{Rng, below, chance, gaussian_pair};

use super::config::{RrtConfig, Sampling};

/// Each agent's distances from its start and its cells by excess over its shortest path.
struct Bounds {
    /// Each agent's BFS distances from its start.
    from_start: Vec<DistanceTable>,
    /// Each agent's cells reachable from its start, by excess (then cell id).
    by_excess: Vec<Vec<u32>>,
    /// The excesses of `by_excess`, in the same order.
    excess: Vec<Vec<u32>>,
    /// The problem's lower bound ([`Problem::lower_bound`]).
    lower_bound: u64,
}

impl Bounds {
    fn new(problem: &Problem) -> Bounds {
        let grid = problem.grid();
        let n = problem.num_agents();
        let from_start: Vec<DistanceTable> = (0..n)
            .map(|i| DistanceTable::new(grid, problem.start(i)))
            .collect();
        let mut by_excess = Vec::with_capacity(n);
        let mut excess = Vec::with_capacity(n);
        for (i, from) in from_start.iter().enumerate() {
            let to = problem.distance(i);
            let shortest = to.get(problem.start(i));
            let mut cells: Vec<(u32, u32)> = grid
                .free_cells()
                .iter()
                .filter(|&&c| from.reaches(c) && to.reaches(c))
                .map(|&c| (from.get(c) + to.get(c) - shortest, c.0))
                .collect();
            cells.sort_unstable();
            excess.push(cells.iter().map(|e| e.0).collect());
            by_excess.push(cells.iter().map(|e| e.1).collect());
        }
        Bounds {
            from_start,
            by_excess,
            excess,
            lower_bound: problem.lower_bound().unwrap_or(0),
        }
    }
}

/// Draws joint states for one problem, and prices them with admissible bounds.
pub struct Sampler {
    sampling: Sampling,
    informed: bool,
    p_goal: f64,
    p_uniform: f64,
    sigma: f64,
    width: i64,
    height: i64,
    goals: Vec<u32>,
    free: Vec<u32>,
    /// The bounds of the informed set, built on first use.
    bounds: OnceLock<Bounds>,
    /// Each agent's optimal single-agent path (informed sampling only).
    paths: Vec<Vec<Cell>>,
    longest: u64,
    /// For every cell, the nearest free cell (itself when free): BFS from all free cells.
    snap: Vec<u32>,
}

impl Sampler {
    /// Builds the sampler of `problem`: its distance tables, and for isMA-RRT\* the paths.
    pub fn new(problem: &Problem, config: &RrtConfig) -> Sampler {
        let grid = problem.grid();
        let n = problem.num_agents();
        let isma = config.sampling == Sampling::Informed;
        let paths: Vec<Vec<Cell>> = if isma {
            (0..n)
                .map(|i| {
                    problem
                        .distance(i)
                        .shortest_path(grid, problem.start(i))
                        .unwrap_or_else(|| vec![problem.start(i)])
                })
                .collect()
        } else {
            Vec::new()
        };
        let longest = paths.iter().map(|p| p.len() as u64 - 1).max().unwrap_or(0);
        Sampler {
            sampling: config.sampling,
            informed: config.informed,
            p_goal: config.p_goal,
            p_uniform: config.p_uniform,
            sigma: config.sigma,
            width: grid.width() as i64,
            height: grid.height() as i64,
            goals: (0..n).map(|i| problem.goal(i).0).collect(),
            free: grid.free_cells().iter().map(|c| c.0).collect(),
            bounds: OnceLock::new(),
            paths,
            longest,
            snap: if isma {
                snap_table(problem)
            } else {
                Vec::new()
            },
        }
    }

    fn bounds(&self, problem: &Problem) -> &Bounds {
        self.bounds.get_or_init(|| Bounds::new(problem))
    }

    /// A lower bound of the cost of reaching `state` from the starts (BFS from each start).
    #[inline]
    pub fn cost_to_come(&self, problem: &Problem, state: &[u32]) -> u64 {
        state
            .iter()
            .zip(&self.bounds(problem).from_start)
            .map(|(&c, d)| u64::from(d.get(Cell(c))))
            .sum()
    }

    /// Writes one sample into `out` (one cell per agent). `bound` is the cost any useful plan
    /// must beat (`u64::MAX` before the first plan).
    pub fn sample(&self, problem: &Problem, rng: &mut Rng, bound: u64, out: &mut [u32]) {
        if chance(rng, self.p_goal) {
            out.copy_from_slice(&self.goals);
            return;
        }
        if self.sampling == Sampling::Uniform || chance(rng, self.p_uniform) {
            if self.informed && bound != u64::MAX {
                self.informed_uniform(self.bounds(problem), rng, bound, out);
                return;
            }
            let len = self.free.len() as u64;
            for o in out.iter_mut() {
                *o = self.free[below(rng, len) as usize];
            }
            return;
        }
        let t = below(rng, self.longest + 1) as usize;
        for (o, path) in out.iter_mut().zip(&self.paths) {
            let c = cell_at(path, t).0;
            let (x, y) = ((c as i64) % self.width, (c as i64) / self.width);
            let (nx, ny) = gaussian_pair(rng);
            let x = (x as f64 + nx * self.sigma).round() as i64;
            let y = (y as f64 + ny * self.sigma).round() as i64;
            let x = x.clamp(0, self.width - 1);
            let y = y.clamp(0, self.height - 1);
            *o = self.snap[(y * self.width + x) as usize];
        }
    }

    /// A uniform draw per agent from the cells whose excess fits the slack left (see the
    /// module docs); the joint state's bound is below `bound` by construction.
    fn informed_uniform(&self, b: &Bounds, rng: &mut Rng, bound: u64, out: &mut [u32]) {
        let n = out.len();
        let mut slack = bound.saturating_sub(1 + b.lower_bound);
        let first = below(rng, n as u64) as usize;
        for k in 0..n {
            let i = (first + k) % n;
            let cap = slack.min(u32::MAX as u64) as u32;
            let count = b.excess[i].partition_point(|&e| e <= cap);
            if count == 0 {
                // An agent whose start cannot reach its goal: nothing to draw from.
                out[i] = self.goals[i];
                continue;
            }
            let j = below(rng, count as u64) as usize;
            out[i] = b.by_excess[i][j];
            slack -= u64::from(b.excess[i][j]);
        }
    }
}

/// The nearest free cell of every cell, by a multi-source BFS over the whole rectangle (so
/// "nearest" is in 4-connected steps, ties to the free cell of lowest id, deterministically).
fn snap_table(problem: &Problem) -> Vec<u32> {
    let grid = problem.grid();
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let mut snap = vec![u32::MAX; grid.len()];
    let mut queue = VecDeque::new();
    for &c in grid.free_cells() {
        snap[c.index()] = c.0;
        queue.push_back(c.0);
    }
    while let Some(c) = queue.pop_front() {
        let (x, y) = (c as i64 % w, c as i64 / w);
        for (dx, dy) in [(0, -1), (0, 1), (-1, 0), (1, 0)] {
            let (nx, ny) = (x + dx, y + dy);
            if nx >= 0 && ny >= 0 && nx < w && ny < h {
                let nc = (ny * w + nx) as usize;
                if snap[nc] == u32::MAX {
                    snap[nc] = snap[c as usize];
                    queue.push_back(nc as u32);
                }
            }
        }
    }
    snap
}
