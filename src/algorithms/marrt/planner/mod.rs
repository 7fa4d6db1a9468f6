//! One restart of MA-RRT\*: graph RRT\* in the joint state space, run in batches of iterations.
//!
//! Each iteration is sample → nearest → extend → choose-parent → rewire, over a tree whose
//! vertices are joint states and whose edges are greedy connections. A joint state is in the
//! tree at most once, so an extension that ends on a state already there *improves* that
//! vertex: choose-parent runs again for it (a cheaper exact connection from a near vertex
//! re-hangs it, its subtree's costs follow) and the rewiring runs from it. No cycle can form:
//! every edge costs at least 1, so a vertex's descendants all cost more than it and never win
//! as its parent. Everything the loop touches lives in buffers owned by [`RrtStar`] and reused
//! across iterations and fresh trees, so an iteration allocates nothing.
//!
//! Cheap bounds keep the work small: the joint distance `D(u, x)` never exceeds the cost of
//! any edge between them (every agent-move costs 1), so a candidate parent or rewiring whose
//! `cost + D` cannot win is skipped without steering. Parent candidates are tried in order of
//! `cost + D`, so choose-parent ends at the first that cannot win; a greedy connection is
//! abandoned as soon as its cost so far plus the agents' remaining distances reaches the cost
//! it must beat. A vertex whose cost (or BFS cost-to-come bound) plus the sum of the agents'
//! BFS distances to their goals cannot beat the bound of the [`Sharing`] is never added.
//!
//! **Greedy goal connection** (`goal_connect`, RRT-Connect's greedy step). Until the first
//! plan, every new vertex is also extended greedily towards the joint goal. Goal samples
//! alone (`p_goal`) extend the joint goal's nearest vertex, which is the same one for most of
//! them and keeps stopping at the same conflict; the new vertices are many and varied, so
//! from some of them the agents' own shortest paths do not collide. It only adds vertices and
//! edges, so the RRT\* iterations and their argument stand. `marrt` has it on: on the paper's
//! 200 instances at 1 s it solves 200 instead of 192
//! (`docs/reports/2026-12-16-marrt-ismarrt/`, "The last 8 instances of MA-RRT\*"). `ismarrt`
//! has it off, and `steer_wait=never`: its samples follow the agents' own paths, and it solves
//! all 200 without either.
//!
//! **Reseeding** (`reseed_after`, not in the paper). First-solution times are heavy-tailed: a
//! tree can grow into a corner where greedy steps keep conflicting. A restart that has found
//! nothing after `reseed_after` iterations plants a fresh tree with a fresh random stream
//! (`rng_for(seed, &[restart, attempt])`), the budget doubling each time; it is counted in
//! iterations, not time, so runs stay reproducible. Without `goal_connect`, it raises the
//! share of the paper's 200 instances MA-RRT\* solves within 1 s from 85 % to 96.5 %
//! (`docs/reports/2026-12-16-marrt-ismarrt/`, "Two choices beyond the paper").
//!
//! **Stopping.** A restart ends at the run's deadline or stop, after `max_iterations`
//! sampling iterations or at `max_nodes` tree vertices (both per restart, see [`super`]), or
//! when a plan's cost reaches the problem's lower bound: the run's
//! [`SolveContext::offer`] then knows the plan is optimal and cancels every restart. A root
//! that already is the joint goal is a plan of cost 0, handed over at its first batch. The
//! termination is polled through one [`StopCheck`] per restart, which reads the clock once
//! every [`CHECK_EVERY`](crate::solver::CHECK_EVERY) units of work, a unit being
//! a sampling iteration or a greedy connection tried by choose-parent or rewiring; only the
//! sampling iterations count against `max_iterations`.

use crate::model::{Cell, Plan, Problem};
use crate::rng::{Rng, rng_for};
use crate::solver::stats::RrtStats;
use crate::solver::{SolveContext, StopCheck};

use super::config::{Neighbours, Rewire, RrtConfig};
use super::index::Index;
use super::sampler::Sampler;
use super::steer::{Edge, Reach, Steer};
use super::tree::{NONE, Tree};

mod handover;

/// How a restart learns the bound it prunes against and hands over its plans.
pub enum Sharing<'r> {
    /// Straight to the run: every plan offered at once, the run's best cost read every
    /// iteration (restarts on other threads see each other's plans at once).
    Live(&'r SolveContext),
    /// Through the batch boundaries: the bound is fixed for the batch (the best cost when it
    /// began), and the cheapest plan of the batch waits in `found` for the boundary. Results
    /// then depend only on the seed, not on how restarts are spread over threads.
    Batch {
        /// The cost to beat, fixed for the batch.
        bound: u64,
        /// The cheapest plan of this restart in this batch.
        found: Option<Plan>,
    },
}

/// One restart: its tree, index, steering, random stream and scratch buffers.
pub struct RrtStar<'a> {
    problem: &'a Problem,
    cfg: &'a RrtConfig,
    sampler: &'a Sampler,
    n: usize,
    restart: u64,
    seed: u64,
    tree: Tree,
    index: Index,
    steer: Steer<'a>,
    rng: Rng,
    stop: StopCheck<'a>,
    max_nodes: u64,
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
    /// The cheapest cost this restart has handed over.
    offered: u64,
    budget: u64,
    since: u64,
    attempt: u64,
    done: bool,
    /// The counters of this restart.
    pub counters: RrtStats,
}

impl<'a> RrtStar<'a> {
    /// Restart number `restart` of `problem`, its tree planted (with `initial` as the first
    /// branch) and its random stream seeded from `seed` and `restart`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        problem: &'a Problem,
        cfg: &'a RrtConfig,
        sampler: &'a Sampler,
        ctx: &'a SolveContext,
        seed: u64,
        restart: u64,
        max_iterations: Option<u64>,
        max_nodes: Option<u64>,
        initial: Option<&Plan>,
    ) -> RrtStar<'a> {
        let n = problem.num_agents();
        let mut p = RrtStar {
            problem,
            cfg,
            sampler,
            n,
            restart,
            seed,
            tree: Tree::new(n),
            index: Index::new(problem.grid(), n, cfg.hashed_index(n)),
            steer: Steer::new(problem, cfg.heuristic, cfg.steer_wait),
            rng: rng_for(seed, &[restart]),
            stop: StopCheck::new(ctx, max_iterations),
            max_nodes: max_nodes.unwrap_or(u64::MAX),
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
            // Reseeding before the first solution: first-solution times are heavy-tailed (a
            // tree can grow into a corner where greedy steps keep conflicting), and a fresh
            // tree after a doubling budget of iterations cuts the tail. Counted in
            // iterations, not time, so that runs stay reproducible.
            budget: match cfg.reseed_after {
                0 => u64::MAX,
                b => b,
            },
            since: 0,
            attempt: 0,
            done: false,
            counters: RrtStats::new(cfg.shortcut),
        };
        p.plant(initial);
        p
    }

    /// Whether this restart has ended (a cap, the deadline, or the run's stop).
    pub fn done(&self) -> bool {
        self.done
    }

    /// Runs up to `iterations` iterations; hands plans over through `share`.
    pub fn batch(&mut self, iterations: u64, share: &mut Sharing<'_>) {
        self.offer_goal(share);
        for _ in 0..iterations {
            if self.stop.iteration() {
                self.done = true;
                break;
            }
            if self.tree.len() as u64 >= self.max_nodes {
                self.counters.node_cap_reached = true;
                self.done = true;
                break;
            }
            if self.since >= self.budget && self.goal_vertex == NONE {
                self.attempt += 1;
                self.rng = rng_for(self.seed, &[self.restart, self.attempt]);
                self.plant(None);
                self.counters.reseeds += 1;
                self.budget = self.budget.saturating_mul(2);
                self.since = 0;
            }
            self.counters.iterations += 1;
            self.since += 1;
            self.iterate(share);
        }
        self.counters.tree_vertices = self.tree.len() as u64;
        self.counters.tree_bytes = self.tree.memory_bytes() as u64;
    }

    /// Empties the tree and plants the root, and `initial` as its first branch.
    fn plant(&mut self, initial: Option<&Plan>) {
        self.tree.reset();
        self.index.reset();
        self.goal_vertex = NONE;
        self.tree.add(&self.root, NONE, 0, &[]);
        self.index.insert(self.problem.grid(), &self.root);
        if self.root == self.goal {
            self.goal_vertex = 0;
        } else if let Some(plan) = initial {
            self.graft(plan);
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

    /// The cost a useful vertex must beat: the share's bound, or this restart's own best.
    fn bound(&self, share: &Sharing<'_>) -> u64 {
        let own = self.offered;
        match share {
            Sharing::Live(ctx) => ctx.best_cost().unwrap_or(u64::MAX).min(own),
            Sharing::Batch { bound, .. } => (*bound).min(own),
        }
    }

    fn iterate(&mut self, share: &mut Sharing<'_>) {
        let grid = self.problem.grid();
        let bound = self.bound(share);
        self.sampler
            .sample(self.problem, &mut self.rng, bound, &mut self.sample);
        let nearest = self.index.nearest(grid, &self.sample, &mut self.nn);
        let added = self.grow(nearest, bound, share);
        // RRT-Connect's greedy step: a new vertex also heads for the joint goal. Before the
        // first plan, the nearest vertex to the goal is the same one for most goal samples
        // and its extension keeps stopping at the same conflict; the new vertices are many
        // and varied, so from some of them the agents' shortest paths do not collide. It
        // only adds vertices and edges, so RRT\*'s iterations and their argument stand.
        if let Some(v) = added
            && self.cfg.goal_connect
            && self.goal_vertex == NONE
        {
            self.sample.copy_from_slice(&self.goal);
            self.grow(v, bound, share);
        }
    }

    /// Extends the tree from `nearest` towards `self.sample`, then choose-parent and rewire;
    /// the new vertex, if the extension added one.
    fn grow(&mut self, nearest: u32, bound: u64, share: &mut Sharing<'_>) -> Option<u32> {
        let grid = self.problem.grid();
        let reach = self.steer.extend(
            self.tree.state(nearest),
            &self.sample,
            self.cfg.max_steps,
            &mut self.rng,
            &mut self.ext,
        );
        if reach == Reach::Failed {
            self.counters.failed_extensions += 1;
            return None;
        }
        self.x_new.copy_from_slice(&self.ext.end);
        let cost = self.tree.cost(nearest) + self.ext.cost;
        // Before the first plan, parents and rewiring change only costs, never which states
        // the tree holds (extensions start from the nearest vertex, whatever its cost): with
        // `rewire=after_first` the tree grows as plain RRT until then.
        let star = self.cfg.rewire == Rewire::Always || bound != u64::MAX;
        if !star {
            std::mem::swap(&mut self.best_edge, &mut self.ext);
            let added = match self.tree.find(&self.x_new) {
                Some(v) => {
                    self.counters.duplicates += 1;
                    if cost < self.tree.cost(v) {
                        self.tree.rewire(v, nearest, cost, &self.best_edge.moves);
                        self.counters.rewires += 1;
                    }
                    None
                }
                None => {
                    let v = self
                        .tree
                        .add(&self.x_new, nearest, cost, &self.best_edge.moves);
                    self.index.insert(grid, &self.x_new);
                    if self.x_new == self.goal {
                        self.goal_vertex = v;
                    }
                    Some(v)
                }
            };
            self.offer_goal(share);
            return added;
        }
        let (v, added) = if let Some(v) = self.tree.find(&self.x_new) {
            self.counters.duplicates += 1;
            self.near_set(true);
            let (parent, c) = self.choose_parent(v, nearest, cost);
            if c < self.tree.cost(v) {
                self.tree.rewire(v, parent, c, &self.best_edge.moves);
                self.counters.rewires += 1;
            }
            (v, None)
        } else {
            // A lower bound of any plan through x_new: BFS from the starts plus BFS to the
            // goals. Below the incumbent or the vertex is not worth the near-set work.
            let h = self.cost_to_go(&self.x_new);
            if self.cfg.prune
                && bound != u64::MAX
                && self.sampler.cost_to_come(self.problem, &self.x_new) + h >= bound
            {
                self.counters.pruned += 1;
                return None;
            }
            self.near_set(false);
            let (parent, c) = self.choose_parent(NONE, nearest, cost);
            if self.cfg.prune && c as u64 + h >= bound {
                self.counters.pruned += 1;
                return None;
            }
            let v = self.tree.add(&self.x_new, parent, c, &self.best_edge.moves);
            self.index.insert(grid, &self.x_new);
            if self.x_new == self.goal {
                self.goal_vertex = v;
            }
            (v, Some(v))
        };
        self.rewire_from(v);
        if self.cfg.goal_rewire {
            self.rewire_goal(v);
        }
        self.offer_goal(share);
        added
    }

    /// The near set of `x_new` under the configured rule, into `self.near`. For a state
    /// already in the tree (`again`), the k-nearest set takes every vertex tied with the k-th
    /// too: once the tree holds a region's states, its size (and so k) stops growing, and a
    /// fixed tie rule would keep leaving out the same neighbours — with the ties, every
    /// one-step predecessor is a candidate as soon as the k-th distance reaches N.
    fn near_set(&mut self, again: bool) {
        let grid = self.problem.grid();
        let size = self.tree.len();
        match self.cfg.neighbours {
            Neighbours::Knn => {
                let k = (2.0 * std::f64::consts::E * (size as f64).ln()).ceil() as usize;
                self.index.knn(grid, &self.x_new, k.max(1), &mut self.near);
                if again && self.near.len() == k {
                    let r = self.near[k - 1].0;
                    self.index.radius(grid, &self.x_new, r, &mut self.near);
                }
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
    }

    /// The cheapest parent of `x_new` (vertex `v`, or [`NONE`] when it is not in the tree
    /// yet): the extension from `nearest` at `cost`, or a cheaper exact connection from a near
    /// vertex. Its edge is left in `self.best_edge`. Candidates go in order of their lower
    /// bound `cost(u) + D(u, x_new)`, so the first bound that cannot win ends the search.
    fn choose_parent(&mut self, v: u32, nearest: u32, cost: u32) -> (u32, u32) {
        let mut parent = nearest;
        let mut cost = cost;
        std::mem::swap(&mut self.best_edge, &mut self.ext);
        if v != NONE && self.tree.cost(v) <= cost {
            parent = self.tree.parent(v);
            cost = self.tree.cost(v);
        }
        self.order.clear();
        for &(d, u) in &self.near {
            if u != nearest && u != v {
                self.order.push((self.tree.cost(u) + d, u));
            }
        }
        self.order.sort_unstable();
        for k in 0..self.order.len() {
            let (lb, u) = self.order[k];
            if lb >= cost {
                break;
            }
            self.counters.connections += 1;
            if self.stop.tick() {
                break;
            }
            let budget = cost - self.tree.cost(u);
            let from = self.tree.state(u);
            if self
                .steer
                .connect(from, &self.x_new, budget, &mut self.rng, &mut self.cand)
            {
                let c = self.tree.cost(u) + self.cand.cost;
                if c < cost {
                    cost = c;
                    parent = u;
                    std::mem::swap(&mut self.best_edge, &mut self.cand);
                }
            }
        }
        (parent, cost)
    }

    /// Rewires the near vertices through `v` where that is cheaper.
    fn rewire_from(&mut self, v: u32) {
        for k in 0..self.near.len() {
            let (d, u) = self.near[k];
            let cost = self.tree.cost(v);
            if u == v || u == self.tree.parent(v) || cost + d >= self.tree.cost(u) {
                continue;
            }
            if self.stop.tick() {
                break;
            }
            self.try_rewire(v, u);
        }
    }

    /// Tries `v` as the joint goal's parent: a greedy connection within the cost to beat.
    fn rewire_goal(&mut self, v: u32) {
        let g = self.goal_vertex;
        if g == NONE || g == v || self.tree.parent(g) == v {
            return;
        }
        let lb = self.tree.cost(v) as u64 + self.cost_to_go(self.tree.state(v));
        if lb < self.tree.cost(g) as u64 {
            self.try_rewire(v, g);
        }
    }

    /// Re-hangs `u` under `v` if a greedy connection `v → u` is cheaper than `u`'s cost.
    fn try_rewire(&mut self, v: u32, u: u32) {
        self.counters.connections += 1;
        let cost = self.tree.cost(v);
        let budget = self.tree.cost(u) - cost;
        let (from, to) = (self.tree.state(v), self.tree.state(u));
        if self
            .steer
            .connect(from, to, budget, &mut self.rng, &mut self.cand)
        {
            let c = cost + self.cand.cost;
            if c < self.tree.cost(u) {
                self.tree.rewire(u, v, c, &self.cand.moves);
                self.counters.rewires += 1;
            }
        }
    }
}
