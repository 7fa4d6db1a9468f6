//! LaCAM*'s search over configurations: depth-first over the configuration graph with PIBT
//! as the successor generator, low-level constraints for completeness, and Dijkstra-style
//! rewiring for eventual optimality.
//!
//! Each search node is one configuration (its id in the [`ConfigTable`]). Expanding a node
//! pops one *constraint* from its own breadth-first tree of constraints — a constraint fixes
//! the next cells of the first `d` agents in the node's priority order — grows that tree by
//! the next agent's five choices, and asks PIBT for a successor that obeys the constraint. A
//! node stays on the stack until its constraint tree is exhausted, so every legal successor
//! of every reached configuration is eventually generated: when the stack empties without
//! reaching the goal configuration there is no plan (Okumura, AAAI 2023).
//!
//! One PIBT step is greedy agent by agent, so an expansion draws `draws` steps with fresh
//! tie-breaks and keeps the one of least edge cost plus summed distances to go (lacam3's
//! Monte-Carlo configuration generation). Before the first plan a new configuration still
//! beats a known one, and drawing goes on, up to `attempts` draws, while every draw is known:
//! in jams PIBT's first answer often cycles.
//!
//! After the first plan the search goes on (LaCAM*, IJCAI 2023). Every generated edge is
//! kept with its cost (the agents' summed step costs, a wait on one's own goal free); when a
//! known configuration is reached again, costs-so-far are relaxed through the edge graph and
//! the parents rewired, so the goal's cost falls whenever a cheaper way to it appears. Nodes
//! whose cost-so-far plus the summed distances to go cannot beat the goal are dropped from
//! the stack (and pushed back if rewiring makes them cheaper). When the stack empties with
//! the goal reached, no configuration path is cheaper: the plan is optimal.

use std::collections::VecDeque;

use crate::model::{Cell, DistanceTable, Grid, Objective, Plan, Problem};
use crate::rng::{Rng, chance};
use crate::solver::StopCheck;

use super::pibt::Pibt;
use super::table::{ConfigTable, Rows};

const NONE: u32 = u32::MAX;

/// Configurations copied into a plan between two questions whether to give up: at a
/// thousand agents, about a millisecond of work.
pub(super) const PLAN_CHECK_EVERY: usize = 256;

/// The heap a node's edge list and constraint queue take beyond their headers, on average
/// (a few edges of 8 bytes and a queue of up to five ids, rounded up by the allocator).
const NODE_HEAP_BYTES: usize = 96;

/// One configuration's search state.
struct ConfigNode {
    parent: u32,
    g: u64,
    h: u64,
    /// Successors generated from this node, with the edge's cost.
    edges: Vec<(u32, u32)>,
    /// The constraints still to try, breadth first: ids into the constraint arena.
    tree: VecDeque<u32>,
}

/// A constraint: the agent at `depth - 1` of the node's order goes to `at`, plus its
/// parent's constraints. LowConstraint 0 (depth 0, no agent) is every tree's root.
#[derive(Clone, Copy)]
struct LowConstraint {
    parent: u32,
    who: u32,
    at: Cell,
    depth: u32,
}

/// How a search ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum SearchOutcome {
    /// Every reachable configuration that could lead to a cheaper plan was expanded.
    Exhausted,
    /// The termination condition (deadline, cancel, caps) stopped it.
    Stopped,
    /// Before any plan, the summed distance to go had not fallen for the expansions
    /// [`ConfigSearch::stalling_after`] allows.
    Stalled,
}

/// LacamCounters for the result's `stats`.
#[derive(Default, Debug)]
pub(super) struct LacamCounters {
    pub expansions: u64,
    pub pibt_failures: u64,
    pub rewired: u64,
    pub min_h: u64,
}

/// The state of one LaCAM* search.
pub(super) struct ConfigSearch<'a> {
    grid: &'a Grid,
    n: usize,
    goals: Vec<Cell>,
    table: ConfigTable,
    nodes: Vec<ConfigNode>,
    /// PIBT's dynamic priority of agent `i` in a node is `waited + frac[i]`: the steps
    /// since it was last on its goal (`n` per node, saturating) plus a fixed fraction.
    waited: Rows,
    /// Scratch: a node's `waited` row being built.
    wait_row: Vec<u16>,
    frac: Vec<f32>,
    constraints: Vec<LowConstraint>,
    pibt: Pibt<'a>,
    rng: Rng,
    restart_rate: f64,
    /// PIBT draws per expansion while they only reach known configurations.
    attempts: u32,
    /// PIBT draws per expansion, the best kept.
    draws: u32,
    open: Vec<u32>,
    goal: Option<u32>,
    /// Scratch: the order of the node `order_of` was last computed for.
    order: Vec<u32>,
    order_of: u32,
    /// Scratch for [`ConfigSearch::compute_order`]: each agent's priority and index, packed.
    keys: Vec<u64>,
    /// Scratch: the configuration of node `current_of`.
    current: Vec<Cell>,
    current_of: u32,
    fixed: Vec<(u32, Cell)>,
    succ: Vec<Cell>,
    /// Scratch: a drawn successor not (yet) the best.
    drawn: Vec<Cell>,
    queue: VecDeque<u32>,
    /// LacamCounters.
    pub counters: LacamCounters,
    /// Whether the memory budget ended the search.
    pub memory_capped: bool,
    /// Expansions since the least summed distance to go so far was reached.
    since_best: u64,
    /// Expansions without a new least summed distance after which a search without a plan
    /// gives up ([`SearchOutcome::Stalled`]); `u64::MAX`: never.
    stall_after: u64,
}

impl<'a> ConfigSearch<'a> {
    /// A search from the problem's starts; `dist` holds every agent's table, `pibt` makes
    /// the successors under its own rule (the problem's, or the classic one for a plan to be
    /// retimed).
    pub fn new(
        problem: &'a Problem,
        dist: Vec<&'a DistanceTable>,
        pibt: Pibt<'a>,
        rng: Rng,
        restart_rate: f64,
        attempts: u32,
        draws: u32,
    ) -> Self {
        let n = problem.num_agents();
        let goals: Vec<Cell> = (0..n).map(|i| problem.goal(i)).collect();
        let starts: Vec<Cell> = (0..n).map(|i| problem.start(i)).collect();
        let cells = problem.grid().free_cells().len() as f32 + 1.0;
        let mut s = ConfigSearch {
            grid: problem.grid(),
            n,
            pibt,
            table: ConfigTable::new(n, problem.grid().len()),
            current: Vec::with_capacity(n),
            current_of: NONE,
            nodes: Vec::new(),
            waited: Rows::new(n),
            wait_row: vec![0; n],
            frac: starts
                .iter()
                .zip(&dist)
                .map(|(&c, d)| d.get(c) as f32 / cells)
                .collect(),
            constraints: vec![LowConstraint {
                parent: NONE,
                who: NONE,
                at: Cell::NONE,
                depth: 0,
            }],
            rng,
            restart_rate,
            attempts,
            draws,
            open: vec![0],
            goal: None,
            order: Vec::with_capacity(n),
            order_of: NONE,
            keys: Vec::with_capacity(n),
            fixed: Vec::new(),
            succ: Vec::with_capacity(n),
            drawn: Vec::with_capacity(n),
            queue: VecDeque::new(),
            counters: LacamCounters::default(),
            memory_capped: false,
            since_best: 0,
            stall_after: u64::MAX,
            goals,
        };
        s.table.find_or_insert(&starts);
        s.waited.push(&s.wait_row);
        let h = s.h(&starts);
        s.nodes.push(ConfigNode {
            parent: NONE,
            g: 0,
            h,
            edges: Vec::new(),
            tree: VecDeque::from([0]),
        });
        if starts == s.goals {
            s.goal = Some(0);
        }
        s
    }

    /// This search, giving up before a plan once `expansions` in a row have not lowered the
    /// least summed distance to go ([`SearchOutcome::Stalled`]).
    pub fn stalling_after(mut self, expansions: u64) -> Self {
        self.stall_after = expansions;
        self
    }

    /// The summed distance to go of `config`, read through PIBT's copies of the agents'
    /// distances around the cells they last decided on: a successor's agents all stand on or
    /// next to those cells.
    fn h(&self, config: &[Cell]) -> u64 {
        (0..self.n)
            .map(|i| u64::from(self.pibt.dist_to_go(i, config[i])))
            .sum()
    }

    fn edge_cost(&self, from: &[Cell], to: &[Cell]) -> u32 {
        let mut c = 0;
        for i in 0..self.n {
            c += Objective::Cost.step_cost(self.goals[i], from[i], to[i]);
        }
        c
    }

    /// Number of configurations reached.
    pub fn configurations(&self) -> usize {
        self.table.len()
    }

    /// Failed PIBT steps by cause (see [`Pibt::fails`]).
    pub fn pibt_fails(&self) -> [u64; 3] {
        self.pibt.fails
    }

    /// Number of constraints created.
    pub fn constraint_count(&self) -> usize {
        self.constraints.len()
    }

    /// The goal's cost-so-far (its summed step costs), once it has been reached.
    pub fn goal_cost(&self) -> Option<u64> {
        self.goal.map(|g| self.nodes[g as usize].g)
    }

    /// The plan to the goal configuration along the current parents, unless `give_up` says
    /// so while it is built (it is asked once per [`PLAN_CHECK_EVERY`] configurations).
    ///
    /// A plan found after a long descent is tens of thousands of configurations deep, so
    /// each agent's path is filled straight from the table, in one allocation per agent,
    /// without an intermediate list of joint configurations.
    pub fn plan(&self, mut give_up: impl FnMut() -> bool) -> Option<Plan> {
        let mut ids = Vec::new();
        let mut k = self.goal?;
        while k != NONE {
            ids.push(k);
            k = self.nodes[k as usize].parent;
        }
        ids.reverse();
        let mut paths: Vec<Vec<Cell>> =
            (0..self.n).map(|_| Vec::with_capacity(ids.len())).collect();
        for (t, &id) in ids.iter().enumerate() {
            if t % PLAN_CHECK_EVERY == PLAN_CHECK_EVERY - 1 && give_up() {
                return None;
            }
            self.table.for_each_cell(id, |i, c| paths[i].push(c));
        }
        Some(Plan::new(paths))
    }

    /// Bytes the search holds, estimated in constant time from its counts: per node its
    /// configuration in the table, its priorities, its record, edges and hash slot, and the
    /// constraints (on 1000 agents at 256×256, 32 MB more of it raised the peak resident
    /// memory by 29 MB).
    pub fn bytes(&self) -> usize {
        let per_node = self.table.bytes_per_config()
            + std::mem::size_of::<u16>() * self.n
            + std::mem::size_of::<ConfigNode>()
            + NODE_HEAP_BYTES;
        self.nodes.len() * per_node + self.constraints.len() * std::mem::size_of::<LowConstraint>()
    }

    /// Searches until exhausted or `stop` says stop, calling `on_plan` whenever the goal's
    /// cost falls (the first time it is reached, then after each rewiring that lowers it);
    /// `on_plan` returning false stops the search. It also stops at `max_nodes`
    /// configurations, and, once it has a plan, when it holds `memory` bytes
    /// ([`ConfigSearch::bytes`]; `memory_capped` then says so): refining a plan is worth less than
    /// the memory it takes, a first plan is worth more.
    pub fn run(
        &mut self,
        stop: &mut StopCheck,
        max_nodes: usize,
        memory: usize,
        mut on_plan: impl FnMut(&Self) -> bool,
    ) -> SearchOutcome {
        if self.goal.is_some() && !on_plan(self) {
            return SearchOutcome::Stopped;
        }
        // Large configurations make each expansion long: read the clock every time then.
        let clock_every_time = self.n >= 64;
        loop {
            if stop.iteration() || (clock_every_time && stop.now()) {
                return SearchOutcome::Stopped;
            }
            if self.table.len() >= max_nodes {
                return SearchOutcome::Stopped;
            }
            if self.goal.is_some() && self.bytes() >= memory {
                self.memory_capped = true;
                return SearchOutcome::Stopped;
            }
            let Some(&k) = self.open.last() else {
                return SearchOutcome::Exhausted;
            };
            let node = &self.nodes[k as usize];
            if let Some(g) = self.goal
                && node.g + node.h >= self.nodes[g as usize].g
            {
                self.open.pop();
                continue;
            }
            let Some(l) = self.nodes[k as usize].tree.pop_front() else {
                self.open.pop();
                continue;
            };
            self.counters.expansions += 1;
            self.since_best += 1;
            if self.goal.is_none() && self.since_best > self.stall_after {
                return SearchOutcome::Stalled;
            }
            self.compute_order(k);
            if self.current_of != k {
                self.table.read(k, &mut self.current);
                self.current_of = k;
            }
            let c = self.constraints[l as usize];
            if (c.depth as usize) < self.n {
                let i = self.order[c.depth as usize];
                let at = self.current[i as usize];
                let mut choices = *self.grid.steps(at);
                // Shuffled so that no direction is always tried first.
                for a in (1..5).rev() {
                    let b = crate::rng::below(&mut self.rng, a as u64 + 1) as usize;
                    choices.swap(a, b);
                }
                for u in choices {
                    if u != Cell::NONE {
                        let id = self.constraints.len() as u32;
                        self.constraints.push(LowConstraint {
                            parent: l,
                            who: i,
                            at: u,
                            depth: c.depth + 1,
                        });
                        self.nodes[k as usize].tree.push_back(id);
                    }
                }
            }
            self.fixed.clear();
            let mut q = l;
            while q != 0 {
                let c = self.constraints[q as usize];
                self.fixed.push((c.who, c.at));
                q = c.parent;
            }
            self.fixed.reverse();
            if !self.draw(stop) {
                continue;
            }
            let cost = self.edge_cost(&self.current, &self.succ);
            let succ = std::mem::take(&mut self.succ);
            let (id, new) = self.table.find_or_insert(&succ);
            if new {
                self.insert(k, id, cost, &succ);
                if succ == self.goals {
                    self.goal = Some(id);
                    if !on_plan(self) {
                        self.succ = succ;
                        return SearchOutcome::Stopped;
                    }
                }
            } else {
                if !self.nodes[k as usize].edges.iter().any(|&(t, _)| t == id) {
                    let back = self.edge_cost(&succ, &self.current);
                    self.nodes[k as usize].edges.push((id, cost));
                    self.nodes[id as usize].edges.push((k, back));
                }
                let before = self.goal_cost();
                self.rewire(k);
                if self.goal_cost() < before && !on_plan(self) {
                    self.succ = succ;
                    return SearchOutcome::Stopped;
                }
                let back = if chance(&mut self.rng, self.restart_rate) {
                    0
                } else {
                    id
                };
                if self.beats_goal(back) {
                    self.open.push(back);
                }
            }
            self.succ = succ;
        }
    }

    /// Draws PIBT successors of the current configuration under the constraint `fixed`,
    /// keeping the best in `succ`; false when no draw was legal. `draws` are drawn and the
    /// one of least edge cost plus summed distances kept (lacam3's Monte-Carlo successors:
    /// one PIBT step is greedy per agent, the best of several is better for all). Until the
    /// first plan, a successor that only returns to a known configuration loses to any new
    /// one, and drawing goes on, up to `attempts` in all, while every draw is known: in jams
    /// PIBT's first answer often cycles. Refinement wants the known edges, so there it only
    /// draws `draws`. The clock is read before every draw after the first: a draw is a whole
    /// PIBT step, and `draws` may be large.
    fn draw(&mut self, stop: &mut StopCheck) -> bool {
        let refining = self.goal.is_some();
        let most = if refining {
            self.draws
        } else {
            self.draws.max(self.attempts)
        };
        let mut best: Option<(bool, u64)> = None;
        for tries in 1..=most {
            if tries > 1 && stop.now() {
                break;
            }
            if !self.pibt.step(
                &self.current,
                &self.order,
                &self.fixed,
                &mut self.rng,
                &mut self.drawn,
            ) {
                self.counters.pibt_failures += 1;
                continue;
            }
            let known = !refining && self.table.find(&self.drawn).is_some();
            let f = if self.draws > 1 {
                u64::from(self.edge_cost(&self.current, &self.drawn)) + self.h(&self.drawn)
            } else {
                0
            };
            if best.is_none_or(|b| (known, f) < b) {
                best = Some((known, f));
                std::mem::swap(&mut self.succ, &mut self.drawn);
            }
            if tries >= self.draws && best.is_some_and(|(known, _)| !known) {
                break;
            }
        }
        best.is_some()
    }

    fn beats_goal(&self, k: u32) -> bool {
        let n = &self.nodes[k as usize];
        self.goal
            .is_none_or(|g| n.g + n.h < self.nodes[g as usize].g)
    }

    /// Adds node `id` (configuration `config`, just stored) reached from `parent`.
    fn insert(&mut self, parent: u32, id: u32, cost: u32, config: &[Cell]) {
        debug_assert_eq!(id as usize, self.nodes.len());
        let from = self.waited.row(parent as usize);
        for (i, &c) in config.iter().enumerate() {
            self.wait_row[i] = if c == self.goals[i] {
                0
            } else {
                from[i].saturating_add(1)
            };
        }
        self.waited.push(&self.wait_row);
        let g = self.nodes[parent as usize].g + u64::from(cost);
        let h = self.h(config);
        if self.counters.min_h == 0 || h < self.counters.min_h {
            self.counters.min_h = h;
            self.since_best = 0;
        }
        self.nodes.push(ConfigNode {
            parent,
            g,
            h,
            edges: Vec::new(),
            tree: VecDeque::from([0]),
        });
        // Joint moves are reversible (the separation of two straight motions is the same
        // run backwards), so the edge is kept both ways, priced in each direction.
        debug_assert_eq!(parent, self.current_of);
        let back = self.edge_cost(config, &self.current);
        self.nodes[parent as usize].edges.push((id, cost));
        self.nodes[id as usize].edges.push((parent, back));
        if self.beats_goal(id) {
            self.open.push(id);
        }
    }

    /// Relaxes costs-so-far from node `from` through the edge graph (label correcting: a
    /// node whose cost falls is relaxed again), rewiring parents, and puts back on the stack
    /// every node that becomes able to beat the goal.
    fn rewire(&mut self, from: u32) {
        self.queue.clear();
        self.queue.push_back(from);
        while let Some(f) = self.queue.pop_front() {
            let gf = self.nodes[f as usize].g;
            for e in 0..self.nodes[f as usize].edges.len() {
                let (t, c) = self.nodes[f as usize].edges[e];
                let g = gf + u64::from(c);
                if g < self.nodes[t as usize].g {
                    let nt = &mut self.nodes[t as usize];
                    nt.g = g;
                    nt.parent = f;
                    self.counters.rewired += 1;
                    self.queue.push_back(t);
                    if self.goal.is_some() && self.beats_goal(t) {
                        self.open.push(t);
                    }
                }
            }
        }
    }

    /// Sorts the agents by node `k`'s priorities, highest first (ties by index).
    ///
    /// Each agent's priority and index are packed into one integer whose order is theirs,
    /// so the sort compares integers instead of looking both priorities up per comparison
    /// (at 10 000 agents the comparator's lookups made the sort a tenth of the search).
    fn compute_order(&mut self, k: u32) {
        if self.order_of == k {
            return;
        }
        let w = self.waited.row(k as usize);
        self.keys.clear();
        self.keys.extend((0..self.n).map(|i| {
            let p = f32::from(w[i]) + self.frac[i];
            (u64::from(!total_order_bits(p)) << 32) | i as u64
        }));
        self.keys.sort_unstable();
        self.order.clear();
        self.order.extend(self.keys.iter().map(|&key| key as u32));
        self.order_of = k;
    }
}

/// `x`'s bits mapped so that unsigned comparison is [`f32::total_cmp`]'s order.
fn total_order_bits(x: f32) -> u32 {
    let b = x.to_bits();
    if b >> 31 == 1 { !b } else { b | 1 << 31 }
}

#[cfg(test)]
mod order_tests {
    use super::total_order_bits;

    /// The packed keys sort as `total_cmp` does, across signs, zeros and the extremes.
    #[test]
    fn total_order_bits_sorts_as_total_cmp() {
        let xs = [
            f32::NEG_INFINITY,
            -3.5,
            -1.0,
            -0.0,
            0.0,
            1e-30,
            0.25,
            1.0,
            2.0,
            65535.9,
            f32::INFINITY,
        ];
        for a in xs {
            for b in xs {
                assert_eq!(
                    total_order_bits(a).cmp(&total_order_bits(b)),
                    a.total_cmp(&b),
                    "{a} against {b}"
                );
            }
        }
    }
}
