//! The planner loop of one restart: graph RRT\* in the joint state space.
//!
//! The one idea: RRT\* is five small steps per iteration — sample, nearest, extend,
//! choose-parent, rewire — over a tree whose vertices are joint states and whose edges are
//! greedy connections. Everything the loop touches lives in buffers owned by [`Planner`]
//! and reused across iterations and restarts, so an iteration allocates nothing. Two cheap
//! bounds keep the work small: the joint distance `D(u, x)` never exceeds the cost of any
//! edge between them (every agent-move costs 1), so a candidate parent or rewiring whose
//! `cost + D` cannot win is skipped without steering; and a vertex whose cost plus the sum
//! of the agents' remaining BFS distances cannot beat the best plan of the whole solve (an
//! atomic shared by all restarts) is never added.

use std::time::Instant;

use crate::model::{Cell, Plan, Problem};
use crate::rng::{Rng, rng_for};
use crate::solver::{Run, Settings};

use super::config::{Config, Neighbours};
use super::index::Index;
use super::sampler::Sampler;
use super::steer::{Edge, Reach, Steer};
use super::tree::{NONE, Tree, step_moves};

/// The counters of one restart, summed into `stats`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counters {
    /// Iterations run.
    pub iterations: u64,
    /// Vertices in the final tree.
    pub tree_vertices: u64,
    /// Extensions that did not make even one step.
    pub failed_extensions: u64,
    /// New states already in the tree.
    pub duplicates: u64,
    /// New states skipped because they could not beat the best plan.
    pub pruned: u64,
    /// Greedy connections attempted (choose-parent and rewire).
    pub connections: u64,
    /// Successful rewirings.
    pub rewires: u64,
    /// Bytes held by the tree's arrays at the end (the largest over restarts when summed).
    pub tree_bytes: u64,
    /// Fresh trees started because no solution had been found (see `reseed_after`).
    pub reseeds: u64,
    /// Whether the node cap ended the restart.
    pub node_cap: bool,
}

/// The reusable state of a planner: tree, index, steering and scratch buffers.
pub struct Planner<'a> {
    problem: &'a Problem,
    cfg: &'a Config,
    sampler: &'a Sampler,
    n: usize,
    tree: Tree,
    index: Index,
    steer: Steer<'a>,
    goal: Vec<u32>,
    sample: Vec<u32>,
    x_new: Vec<u32>,
    ext: Edge,
    cand: Edge,
    best_edge: Edge,
    near: Vec<(u32, u32)>,
    order: Vec<(u32, u32)>,
    root: Vec<u32>,
    nn: Vec<(u32, u32)>,
    path: Vec<Cell>,
    goal_vertex: u32,
    offered: u64,
    counters: Counters,
}

impl<'a> Planner<'a> {
    /// A planner for `problem`; its buffers serve every restart given to it.
    pub fn new(problem: &'a Problem, cfg: &'a Config, sampler: &'a Sampler) -> Planner<'a> {
        let n = problem.num_agents();
        Planner {
            problem,
            cfg,
            sampler,
            n,
            tree: Tree::new(n),
            index: Index::new(problem.grid(), n, cfg.hashed_index(n)),
            steer: Steer::new(problem, cfg.true_distance),
            goal: (0..n).map(|i| problem.goal(i).0).collect(),
            sample: vec![0; n],
            x_new: vec![0; n],
            ext: Edge::default(),
            cand: Edge::default(),
            best_edge: Edge::default(),
            near: Vec::new(),
            order: Vec::new(),
            root: (0..n).map(|i| problem.start(i).0).collect(),
            nn: Vec::new(),
            path: Vec::new(),
            goal_vertex: NONE,
            offered: u64::MAX,
            counters: Counters::default(),
        }
    }

    /// Runs restart number `restart` until `deadline`, the run stops, or a cap is hit.
    pub fn run(
        &mut self,
        settings: &Settings,
        run: &Run,
        restart: u64,
        deadline: Instant,
        initial: Option<&Plan>,
    ) -> Counters {
        self.counters = Counters::default();
        let mut rng = self.begin(restart, 0, settings, initial);
        self.offer_goal(run);
        let max_iterations = settings.max_iterations.unwrap_or(u64::MAX);
        let max_nodes = settings.max_nodes.unwrap_or(u64::MAX);
        // Reseeding before the first solution: first-solution times are heavy-tailed (a tree
        // can grow into a corner where greedy steps keep conflicting), and a fresh tree
        // after a doubling budget of iterations cuts the tail. Counted in iterations, not
        // time, so that runs stay reproducible.
        let mut budget = match self.cfg.reseed_after {
            0 => u64::MAX,
            b => b,
        };
        let mut since = 0u64;
        let mut attempt = 0u64;
        let mut checked = 0u64;
        while self.counters.iterations < max_iterations {
            // A clock read every 16 iterations, or sooner when they are slow: the work of an
            // iteration is mostly its greedy connections (a large radius near set makes
            // hundreds), so 64 of them also trigger a read.
            if self.counters.iterations.is_multiple_of(16)
                || self.counters.connections >= checked + 64
            {
                checked = self.counters.connections;
                if run.should_stop() || Instant::now() >= deadline {
                    break;
                }
            }
            if self.tree.len() as u64 >= max_nodes {
                self.counters.node_cap = true;
                break;
            }
            if since >= budget && self.goal_vertex == NONE {
                attempt += 1;
                rng = self.begin(restart, attempt, settings, initial);
                self.counters.reseeds += 1;
                budget = budget.saturating_mul(2);
                since = 0;
            }
            self.counters.iterations += 1;
            since += 1;
            self.iterate(&mut rng, run);
        }
        self.counters.tree_vertices = self.tree.len() as u64;
        self.counters.tree_bytes = self.tree.memory_bytes() as u64;
        self.counters
    }

    /// Empties the tree and plants the root (and the warm-start branch): attempt `attempt` of
    /// restart `restart`, with its own random stream.
    fn begin(
        &mut self,
        restart: u64,
        attempt: u64,
        settings: &Settings,
        initial: Option<&Plan>,
    ) -> Rng {
        self.tree.reset();
        self.index.reset();
        self.goal_vertex = NONE;
        self.offered = u64::MAX;
        let grid = self.problem.grid();
        self.tree.add(&self.root, NONE, 0, &[]);
        self.index.insert(grid, &self.root);
        if self.root == self.goal {
            self.goal_vertex = 0;
        } else if let Some(plan) = initial {
            self.warm_start(plan);
        }
        if attempt == 0 {
            rng_for(settings.seed, &[restart])
        } else {
            rng_for(settings.seed, &[restart, attempt])
        }
    }

    /// The sum of the agents' BFS distances to their goals: a lower bound of the cost to go.
    fn cost_to_go(&self, state: &[u32]) -> u64 {
        state
            .iter()
            .enumerate()
            .map(|(i, &c)| self.problem.distance(i).get(Cell(c)) as u64)
            .sum()
    }

    /// The sum of the agents' Manhattan distances from their starts: a lower bound of the
    /// cost to come.
    fn cost_to_come_lb(&self, state: &[u32]) -> u64 {
        let grid = self.problem.grid();
        state
            .iter()
            .zip(&self.root)
            .map(|(&c, &s)| grid.manhattan(Cell(c), Cell(s)) as u64)
            .sum()
    }

    fn iterate(&mut self, rng: &mut Rng, run: &Run) {
        let grid = self.problem.grid();
        self.sampler.sample(rng, &mut self.sample);
        let nearest = self.index.nearest(grid, &self.sample, &mut self.nn);
        let reach = self.steer.extend(
            self.tree.state(nearest),
            &self.sample,
            self.cfg.max_steps,
            rng,
            &mut self.ext,
        );
        if reach == Reach::Failed {
            self.counters.failed_extensions += 1;
            return;
        }
        self.x_new.copy_from_slice(&self.ext.end);
        if self.tree.find(&self.x_new).is_some() {
            self.counters.duplicates += 1;
            return;
        }
        // A lower bound of any plan through x_new: Manhattan from the starts plus BFS to the
        // goals. Below the incumbent or the vertex is not worth the near-set work.
        let best = run.best_cost().unwrap_or(u64::MAX);
        if self.cfg.prune
            && self.cost_to_come_lb(&self.x_new) + self.cost_to_go(&self.x_new) >= best
        {
            self.counters.pruned += 1;
            return;
        }
        // The near set, before x_new is in the tree.
        let size = self.tree.len();
        match self.cfg.neighbours {
            Neighbours::Knn => {
                let k = (2.0 * std::f64::consts::E * (size as f64).ln()).ceil() as usize;
                self.index.knn(grid, &self.x_new, k.max(1), &mut self.near);
            }
            Neighbours::Radius => {
                let n = size as f64;
                let dim = 2.0 * self.n as f64;
                let r = if size > 1 {
                    (self.cfg.gamma * (n.ln() / n).powf(1.0 / dim)).min(self.cfg.eta)
                } else {
                    self.cfg.eta
                };
                self.index
                    .radius(grid, &self.x_new, r.floor() as u32, &mut self.near);
            }
        }
        // Choose the parent: the extension itself, or a cheaper exact connection. Candidates
        // in order of their lower bound cost(u) + D(u, x_new), so the first bound that cannot
        // win ends the search.
        let mut parent = nearest;
        let mut cost = self.tree.cost(nearest) + self.ext.cost;
        std::mem::swap(&mut self.best_edge, &mut self.ext);
        self.order.clear();
        for &(d, u) in &self.near {
            if u != nearest {
                self.order.push((self.tree.cost(u) + d, u));
            }
        }
        self.order.sort_unstable();
        for &(lb, u) in &self.order {
            if lb >= cost {
                break;
            }
            self.counters.connections += 1;
            let budget = cost - self.tree.cost(u);
            if self
                .steer
                .connect(self.tree.state(u), &self.x_new, budget, rng, &mut self.cand)
            {
                let c = self.tree.cost(u) + self.cand.cost;
                if c < cost {
                    cost = c;
                    parent = u;
                    std::mem::swap(&mut self.best_edge, &mut self.cand);
                }
            }
        }
        if self.cfg.prune && cost as u64 + self.cost_to_go(&self.x_new) >= best {
            self.counters.pruned += 1;
            return;
        }
        let v = self
            .tree
            .add(&self.x_new, parent, cost, &self.best_edge.moves);
        self.index.insert(grid, &self.x_new);
        if self.x_new == self.goal {
            self.goal_vertex = v;
        }
        // Rewire the near vertices through x_new where that is cheaper.
        for &(d, u) in &self.near {
            if u == parent || cost + d >= self.tree.cost(u) {
                continue;
            }
            self.counters.connections += 1;
            let budget = self.tree.cost(u) - cost;
            if self
                .steer
                .connect(&self.x_new, self.tree.state(u), budget, rng, &mut self.cand)
            {
                let c = cost + self.cand.cost;
                if c < self.tree.cost(u) {
                    self.tree.rewire(u, v, c, &self.cand.moves);
                    self.counters.rewires += 1;
                }
            }
        }
        self.offer_goal(run);
    }

    /// Offers the plan to the goal vertex when it is cheaper than anything offered so far.
    fn offer_goal(&mut self, run: &Run) {
        if self.goal_vertex == NONE {
            return;
        }
        let c = self.tree.cost(self.goal_vertex) as u64;
        if c >= self.offered || c >= run.best_cost().unwrap_or(u64::MAX) {
            return;
        }
        self.offered = c;
        self.path.clear();
        self.tree
            .path_to(self.problem.grid(), self.goal_vertex, &mut self.path);
        let states: Vec<&[Cell]> = self.path.chunks(self.n).collect();
        let plan = Plan::from_joint_states(&states);
        debug_assert_eq!(plan.cost(&self.problem.instance().goals()), c);
        run.offer(plan);
        if self.cfg.stop_at_first {
            run.cancel();
        }
    }

    /// Inserts `plan`'s joint states, in order, as a branch from the root: each the child of
    /// the previous. Joint waits are dropped and cycles cut (neither can raise the cost, and
    /// every remaining step is one of the plan's, so the branch stays valid).
    fn warm_start(&mut self, plan: &Plan) {
        let grid = self.problem.grid();
        let n = self.n;
        let mut cur = 0u32;
        let mut state = vec![Cell(0); n];
        let mut prev: Vec<Cell> = self.tree.state(0).iter().map(|&c| Cell(c)).collect();
        let mut moves = Vec::with_capacity(n);
        let mut packed = vec![0u32; n];
        for t in 1..=plan.horizon() {
            for (i, s) in state.iter_mut().enumerate() {
                *s = plan.at(i, t);
            }
            if state == prev {
                continue;
            }
            for (p, s) in packed.iter_mut().zip(&state) {
                *p = s.0;
            }
            if let Some(v) = self.tree.find(&packed) {
                cur = v;
            } else {
                moves.clear();
                if step_moves(grid, &prev, &state, &mut moves).is_none() {
                    return;
                }
                let step: u32 = (0..n)
                    .map(|i| u32::from(!(prev[i] == state[i] && state[i].0 == self.goal[i])))
                    .sum();
                cur = self
                    .tree
                    .add(&packed, cur, self.tree.cost(cur) + step, &moves);
                self.index.insert(grid, &packed);
            }
            prev.copy_from_slice(&state);
        }
        if self.tree.state(cur) == self.goal.as_slice() {
            self.goal_vertex = cur;
        }
    }
}
