//! A\* over the joint states of one group of agents, by full joint expansion or by operator
//! decomposition, optionally around other groups' fixed paths.
//!
//! A state is `n + 1` `u32` words, and for operator decomposition `⌈3n / 32⌉` more: one
//! cell per agent; a meta word holding, in its low 8 bits, the index `k` of the next agent to
//! move (operator decomposition) and above them the time `τ` (only when there are hard paths
//! to respect, and clamped to the time they come to rest, so the space stays finite); and,
//! for operator decomposition, 3 bits per agent for the moves of agents `0..k` already made
//! this step. The moves are needed because the separation rule is about *moves*, not cells: agent
//! `k`'s move is checked against the earlier agents' moves of the same step, which are their
//! pre-move cells (post-move cell minus the move) and post-move cells. Two intermediate
//! states are duplicates only when all of this agrees; standard states (`k = 0`) carry no
//! moves. JA is the same check done depth-first over all agents inside one expansion, pruning
//! a partial joint move at its first conflict.
//!
//! Order of the open list: `f`, then fewest conflicts with the soft paths (ID's
//! conflict-avoidance table; `(g, conflicts)` is minimised lexicographically, which the
//! heuristic `(h, 0)` keeps consistent), then larger `g`, then insertion order — fully
//! deterministic.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::budget::Budget;
use super::table::{JointNode, StateTable};
use crate::model::{Cell, DistanceTable, Grid, Problem, SeparationRule, trim_final_waits};
use crate::search::spacetime::{HardConstraints, PathTable, SoftConstraints};

/// How a state is expanded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Expansion {
    /// Every valid combination of the agents' moves at once (JA).
    Joint,
    /// One agent's move per expansion (OD, Standley 2010).
    Decomposed,
}

/// One search: which agents, how, and within what.
#[derive(Clone, Copy, Debug)]
pub struct GroupQuery<'a> {
    /// The group's agents, as indices into the problem's agents.
    pub agents: &'a [usize],
    /// How states are expanded.
    pub expansion: Expansion,
    /// Prune every state whose `f` exceeds this (ID's "replan at the same cost").
    pub cost_cap: Option<u64>,
    /// Give up (as [`GroupOutcome::NodeLimit`]) when this many states are stored.
    pub node_cap: usize,
}

/// An optimal plan of the group (under the query's constraints).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Found {
    /// One path per group agent, in the query's order, without trailing goal waits.
    pub paths: Vec<Vec<Cell>>,
    /// Its cost (the paper's, [`crate::model::Objective::Cost`]).
    pub cost: u64,
    /// Its conflicts with the soft paths, as counted along the search.
    pub conflicts: u64,
}

/// How a search ended.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GroupOutcome {
    /// An optimal plan.
    Found(Found),
    /// No plan exists within the constraints and the cost cap: the space is exhausted.
    Exhausted,
    /// The deadline, a cancel or the expansion budget stopped it.
    Stopped,
    /// The node cap was reached.
    NodeLimit,
    /// The group has more than [`MAX_GROUP`] agents, or the hard paths are longer than a
    /// state's time field holds: beyond this search's limits.
    TooLarge,
}

/// The most agents one group may have: a state's meta word holds the next agent's index in
/// 8 bits.
pub const MAX_GROUP: usize = (1 << K_BITS) - 1;

/// Bits of the meta word that hold `k`; `τ` is above them.
const K_BITS: u32 = 8;
/// The largest time that fits beside `k` in the meta word.
const MAX_TAU: usize = (1 << (32 - K_BITS)) - 1;

/// The reusable search: its closed set, open list and scratch buffers live as long as the
/// solve, so later searches allocate nothing new.
pub struct GroupSearch<'p> {
    problem: &'p Problem,
    table: StateTable,
    open: BinaryHeap<Reverse<u128>>,
    /// Cell-id offset of each move, indexed by [`Move::index`].
    offset: [i64; 5],
    // Scratch, one entry per group agent.
    goals: Vec<Cell>,
    pre: Vec<Cell>,
    post: Vec<Cell>,
    moves: Vec<u8>,
    child: Vec<u32>,
}

/// Closed sets larger than this are freed on a helper thread: returning a few hundred MB to
/// the OS takes several milliseconds, which a run at its deadline cannot spare.
const FREE_IN_BACKGROUND_BYTES: usize = 32 << 20;

impl Drop for GroupSearch<'_> {
    fn drop(&mut self) {
        if self.table.bytes() + self.open.capacity() * 16 > FREE_IN_BACKGROUND_BYTES {
            let table = std::mem::take(&mut self.table);
            let open = std::mem::take(&mut self.open);
            // If no thread can be started, free here after all.
            let _ = std::thread::Builder::new()
                .name("marrt-free".into())
                .spawn(move || drop((table, open)));
        }
    }
}

/// The read-only data of one search.
struct Env<'a> {
    grid: &'a Grid,
    rule: &'a SeparationRule,
    dist: Vec<&'a DistanceTable>,
    hard: &'a PathTable<'a>,
    soft: &'a PathTable<'a>,
    cap: u64,
    horizon: usize,
    n: usize,
    move_words: usize,
    node_cap: usize,
}

/// What is known about the state being expanded.
#[derive(Clone, Copy)]
struct Parent {
    id: u32,
    g: u32,
    h: u32,
    conflicts: u32,
    t: u32,
    tau: usize,
}

#[inline(always)]
fn open_key(f: u32, conflicts: u32, g: u32, id: u32) -> Reverse<u128> {
    Reverse(
        (f as u128) << 96 | (conflicts as u128) << 64 | ((u32::MAX - g) as u128) << 32 | id as u128,
    )
}

impl<'p> GroupSearch<'p> {
    /// A search over `problem`'s agents.
    pub fn new(problem: &'p Problem) -> GroupSearch<'p> {
        let w = problem.grid().width() as i64;
        GroupSearch {
            problem,
            table: StateTable::default(),
            open: BinaryHeap::new(),
            offset: [0, -w, w, -1, 1],
            goals: Vec::new(),
            pre: Vec::new(),
            post: Vec::new(),
            moves: Vec::new(),
            child: Vec::new(),
        }
    }

    /// Finds an optimal plan of `query.agents` from their starts that never conflicts with
    /// the `hard` paths, minimising cost and then conflicts with the `soft` paths.
    pub fn search<'t>(
        &mut self,
        query: &GroupQuery,
        hard: &'t PathTable<'t>,
        soft: &'t PathTable<'t>,
        budget: &mut Budget,
    ) -> GroupOutcome {
        let problem = self.problem;
        let n = query.agents.len();
        if n == 0 || n > MAX_GROUP {
            return GroupOutcome::TooLarge;
        }
        let horizon = HardConstraints::horizon(hard) as usize;
        if horizon > MAX_TAU {
            return GroupOutcome::TooLarge;
        }
        let move_words = match query.expansion {
            Expansion::Joint => 0,
            Expansion::Decomposed => (3 * n).div_ceil(32),
        };
        let env = Env {
            grid: problem.grid(),
            rule: problem.rule(),
            dist: query.agents.iter().map(|&a| problem.distance(a)).collect(),
            hard,
            soft,
            cap: query.cost_cap.unwrap_or(u64::MAX).min(u32::MAX as u64 - 1) as u32 as u64,
            horizon,
            n,
            move_words,
            node_cap: query.node_cap,
        };
        self.goals.clear();
        self.goals
            .extend(query.agents.iter().map(|&a| problem.goal(a)));
        self.pre.resize(n, Cell(0));
        self.post.resize(n, Cell(0));
        self.moves.resize(n, 0);
        self.child.resize(n + 1 + move_words, 0);
        self.table.reset(n + 1 + move_words);
        self.open.clear();
        budget.stats.searches += 1;

        let mut h0 = 0u64;
        for (j, &a) in query.agents.iter().enumerate() {
            let s = problem.start(a);
            self.child[j] = s.0;
            h0 += env.dist[j].get(s) as u64;
        }
        self.child[n..].fill(0);
        if h0 > env.cap {
            return GroupOutcome::Exhausted;
        }
        let root = JointNode {
            g: 0,
            h: h0 as u32,
            conflicts: 0,
            t: 0,
            parent: u32::MAX,
            closed: false,
        };
        let (root_id, _) = self.table.find_or_insert(&self.child, root);
        self.open.push(open_key(h0 as u32, 0, 0, root_id));

        let outcome = self.run_loop(&env, query, budget);
        let s = &mut budget.stats;
        s.max_stored = s.max_stored.max(self.table.len() as u64);
        s.max_bytes = s.max_bytes.max(self.table.bytes() as u64);
        outcome
    }

    fn run_loop(&mut self, env: &Env, query: &GroupQuery, budget: &mut Budget) -> GroupOutcome {
        let n = env.n;
        while let Some(Reverse(key)) = self.open.pop() {
            let id = key as u32;
            let g = u32::MAX - (key >> 32) as u32;
            let conflicts = (key >> 64) as u32;
            let node = *self.table.node(id);
            if node.closed || node.g != g || node.conflicts != conflicts {
                continue; // a stale entry: the state was reached more cheaply since
            }
            self.table.node_mut(id).closed = true;
            // Decode the state into pre-move and post-move cells.
            let (k, tau) = {
                let s = self.table.state(id);
                let meta = s[n];
                let k = (meta & ((1 << K_BITS) - 1)) as usize;
                for j in 0..n {
                    let c = Cell(s[j]);
                    if j < k {
                        let m = (s[n + 1 + (3 * j) / 32] >> ((3 * j) % 32)) & 7;
                        self.moves[j] = m as u8;
                        self.post[j] = c;
                        self.pre[j] = Cell((c.0 as i64 - self.offset[m as usize]) as u32);
                    } else {
                        self.pre[j] = c;
                    }
                }
                (k, (meta >> K_BITS) as usize)
            };
            if k == 0 && tau == env.horizon && self.pre == self.goals {
                return GroupOutcome::Found(self.reconstruct(id, n));
            }
            if budget.expand() {
                return GroupOutcome::Stopped;
            }
            let parent = Parent {
                id,
                g: node.g,
                h: node.h,
                conflicts: node.conflicts,
                t: node.t,
                tau,
            };
            match query.expansion {
                Expansion::Decomposed => {
                    for m in 0..5u8 {
                        if let Some((to, c, dc, dh)) = self.try_move(env, k, m, parent) {
                            self.post[k] = to;
                            self.moves[k] = m;
                            budget.stats.generated += 1;
                            self.emit_decomposed(env, k, parent, c, dc, dh);
                        }
                    }
                }
                Expansion::Joint => {
                    if self.joint(env, 0, parent, 0, 0, 0, budget) {
                        return if self.table.len() >= env.node_cap {
                            GroupOutcome::NodeLimit
                        } else {
                            GroupOutcome::Stopped
                        };
                    }
                }
            }
            if self.table.len() >= query.node_cap {
                return GroupOutcome::NodeLimit;
            }
            if self.table.wants_growth() && !self.grow(budget) {
                return GroupOutcome::Stopped;
            }
        }
        GroupOutcome::Exhausted
    }

    /// Grows the closed set unless that would overrun the deadline (a rehash of millions of
    /// states takes tens of milliseconds): estimated from the dearest growth so far per slot,
    /// four times over, since fresh memory, cache misses and a busy neighbour core make each
    /// doubling dearer per slot (at twice over, runs overshot by up to 90 ms on a loaded box).
    fn grow(&mut self, budget: &mut Budget) -> bool {
        let now = std::time::Instant::now();
        let estimate = self.table.slot_count() as f64 * 8.0 * budget.grow_ns_per_slot;
        // An estimate beyond what an `Instant` can hold overruns any deadline.
        let done = now.checked_add(std::time::Duration::from_nanos(estimate as u64));
        if done.is_none_or(|t| t >= budget.stop.deadline()) {
            budget.stop.stop();
            return false;
        }
        self.table.grow();
        // The open list doubles at the same powers of two: make room, here where the deadline
        // was accounted for, for more entries than the grown table will hold states (stale
        // entries included; untouched capacity costs no memory).
        let want = self.table.slot_count() / 4 * 3;
        if self.open.capacity() < want {
            self.open.reserve(want - self.open.len());
        }
        // Small growths are dominated by fixed costs (an allocator call, a page fault) that do
        // not scale with the table: learning from them made a 1 s JA run give up after 0.1 s,
        // predicting seconds for its next doubling. Learn only from tables large enough for
        // the per-slot cost to be the cost.
        if self.table.slot_count() >= 1 << 16 {
            let ns = now.elapsed().as_nanos() as f64 / self.table.slot_count() as f64;
            budget.grow_ns_per_slot = budget.grow_ns_per_slot.max(ns);
        }
        true
    }

    /// Whether agent `k` may make move `m` from its pre-move cell, given the moves of agents
    /// `0..k` this step (in `pre`/`post`) and the hard paths. Returns its target, the step's
    /// cost, its soft conflicts and the change of the heuristic.
    #[inline(always)]
    fn try_move(&self, env: &Env, k: usize, m: u8, p: Parent) -> Option<(Cell, u32, u32, i64)> {
        let from = self.pre[k];
        let to = env.grid.steps(from)[m as usize];
        if to == Cell::NONE {
            return None;
        }
        let d_to = env.dist[k].get(to);
        if d_to == DistanceTable::UNREACHABLE {
            return None; // the goal can never be reached from there
        }
        let grid = env.grid;
        for j in 0..k {
            if env.rule.conflict(grid, from, to, self.pre[j], self.post[j]) {
                return None;
            }
        }
        if !env.hard.allows(from, to, p.tau as u32) {
            return None;
        }
        let dc = env.soft.count(from, to, p.t);
        let cost = crate::model::Objective::Cost.step_cost(self.goals[k], from, to);
        let dh = d_to as i64 - env.dist[k].get(from) as i64;
        Some((to, cost, dc, dh))
    }

    /// Depth-first over agents `j..n` of a joint move; returns true when the run must stop.
    #[allow(clippy::too_many_arguments)]
    fn joint(
        &mut self,
        env: &Env,
        j: usize,
        p: Parent,
        cost: u32,
        conflicts: u32,
        dh: i64,
        budget: &mut Budget,
    ) -> bool {
        // Every partial joint move is work, pruned or not: a JA expansion of many agents can
        // take longer than the deadline allows.
        if budget.tick() {
            return true;
        }
        if j == env.n {
            budget.stats.generated += 1;
            for i in 0..env.n {
                self.child[i] = self.post[i].0;
            }
            let tau = (p.tau + 1).min(env.horizon);
            self.child[env.n] = (tau as u32) << K_BITS;
            self.push(env, p, cost, conflicts, dh, p.t + 1);
            // One JA expansion may have 5ⁿ successors: the node cap and the deadline-aware
            // growth hold inside it too.
            return self.table.len() >= env.node_cap
                || (self.table.wants_growth() && !self.grow(budget));
        }
        for m in 0..5u8 {
            if let Some((to, c, dc, d)) = self.try_move(env, j, m, p) {
                self.post[j] = to;
                if self.joint(env, j + 1, p, cost + c, conflicts + dc, dh + d, budget) {
                    return true;
                }
            }
        }
        false
    }

    /// Stores the successor of an OD expansion in which agent `k` made `moves[k]` to
    /// `post[k]`.
    fn emit_decomposed(&mut self, env: &Env, k: usize, p: Parent, c: u32, dc: u32, dh: i64) {
        let n = env.n;
        for i in 0..n {
            self.child[i] = if i <= k {
                self.post[i].0
            } else {
                self.pre[i].0
            };
        }
        let t = if k + 1 == n {
            // The step is complete: a standard state, one time step later.
            let tau = (p.tau + 1).min(env.horizon);
            self.child[n] = (tau as u32) << K_BITS;
            self.child[n + 1..].fill(0);
            p.t + 1
        } else {
            self.child[n] = (p.tau as u32) << K_BITS | (k + 1) as u32;
            self.child[n + 1..].fill(0);
            for i in 0..=k {
                self.child[n + 1 + (3 * i) / 32] |= (self.moves[i] as u32) << ((3 * i) % 32);
            }
            p.t
        };
        debug_assert!(env.move_words > 0 || k + 1 == n);
        self.push(env, p, c, dc, dh, t);
    }

    /// Inserts `child` reached from `p` by a step of cost `c` or improves its record.
    #[inline]
    fn push(&mut self, env: &Env, p: Parent, c: u32, dc: u32, dh: i64, t: u32) {
        let g = p.g + c;
        let h = (p.h as i64 + dh) as u32;
        let f = g + h;
        if f as u64 > env.cap {
            return;
        }
        let conflicts = p.conflicts + dc;
        let node = JointNode {
            g,
            h,
            conflicts,
            t,
            parent: p.id,
            closed: false,
        };
        let (id, new) = self.table.find_or_insert(&self.child, node);
        if !new {
            let old = self.table.node_mut(id);
            if old.closed || (old.g, old.conflicts) <= (g, conflicts) {
                return;
            }
            *old = node;
        }
        self.open.push(open_key(f, conflicts, g, id));
    }

    /// The group's paths to the goal state `id`: its standard ancestors, in time order.
    fn reconstruct(&self, id: u32, n: usize) -> Found {
        let mut states = Vec::new();
        let mut at = id;
        while at != u32::MAX {
            let s = self.table.state(at);
            if s[n] & ((1 << K_BITS) - 1) == 0 {
                states.push(at);
            }
            at = self.table.node(at).parent;
        }
        states.reverse();
        let mut paths: Vec<Vec<Cell>> = (0..n)
            .map(|j| {
                states
                    .iter()
                    .map(|&s| Cell(self.table.state(s)[j]))
                    .collect()
            })
            .collect();
        for p in &mut paths {
            trim_final_waits(p);
        }
        let node = self.table.node(id);
        Found {
            paths,
            cost: node.g as u64,
            conflicts: node.conflicts as u64,
        }
    }
}
