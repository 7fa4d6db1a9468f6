//! The state sampler: where the tree is pulled next.
//!
//! The one idea: a sample is only a target for greedy steering, never a vertex, so it need
//! not be collision-free or even consistent between agents — each agent's component is drawn
//! on its own. MA-RRT\* draws every component uniformly from the free cells; isMA-RRT\*
//! draws a common time `t` and puts each agent near where its own optimal single-agent path
//! is at `t` (Gaussian noise, snapped to the nearest free cell), which concentrates the
//! samples where good joint plans live. Both return the joint goal with probability `p_goal`.

use std::collections::VecDeque;

use crate::model::{Cell, Problem};
use crate::rng::{Rng, below, chance, gaussian_pair};

use super::config::{Config, Sampling};

/// Draws joint states for one problem.
pub struct Sampler {
    sampling: Sampling,
    p_goal: f64,
    p_uniform: f64,
    sigma: f64,
    width: i64,
    height: i64,
    goals: Vec<u32>,
    free: Vec<u32>,
    /// Each agent's optimal single-agent path (informed sampling only).
    paths: Vec<Vec<Cell>>,
    longest: u64,
    /// For every cell, the nearest free cell (itself when free): BFS from all free cells.
    snap: Vec<u32>,
}

impl Sampler {
    /// Builds the sampler of `problem`; informed sampling computes the agents' paths once.
    pub fn new(problem: &Problem, config: &Config) -> Sampler {
        let grid = problem.grid();
        let n = problem.num_agents();
        let informed = config.sampling == Sampling::Informed;
        let paths: Vec<Vec<Cell>> = if informed {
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
            p_goal: config.p_goal,
            p_uniform: config.p_uniform,
            sigma: config.sigma,
            width: grid.width() as i64,
            height: grid.height() as i64,
            goals: (0..n).map(|i| problem.goal(i).0).collect(),
            free: grid.free_cells().iter().map(|c| c.0).collect(),
            paths,
            longest,
            snap: if informed {
                snap_table(problem)
            } else {
                Vec::new()
            },
        }
    }

    /// Writes one sample into `out` (one cell per agent).
    pub fn sample(&self, rng: &mut Rng, out: &mut [u32]) {
        if chance(rng, self.p_goal) {
            out.copy_from_slice(&self.goals);
            return;
        }
        if self.sampling == Sampling::Uniform || chance(rng, self.p_uniform) {
            let len = self.free.len() as u64;
            for o in out.iter_mut() {
                *o = self.free[below(rng, len) as usize];
            }
            return;
        }
        let t = below(rng, self.longest + 1) as usize;
        for (o, path) in out.iter_mut().zip(&self.paths) {
            let c = path[t.min(path.len() - 1)].0;
            let (x, y) = ((c as i64) % self.width, (c as i64) / self.width);
            let (nx, ny) = gaussian_pair(rng);
            let x = (x as f64 + nx * self.sigma).round() as i64;
            let y = (y as f64 + ny * self.sigma).round() as i64;
            let x = x.clamp(0, self.width - 1);
            let y = y.clamp(0, self.height - 1);
            *o = self.snap[(y * self.width + x) as usize];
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
