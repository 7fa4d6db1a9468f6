//! CBS's high level: best-first search over the constraint tree.
//!
//! After Sharon et al. 2015: plan every agent alone, then repeatedly take the
//! cheapest node of the tree, pick one conflict of its plan and split it into two children
//! that each forbid one agent's part of it and replan only that agent. The first
//! conflict-free node taken is optimal, since every valid plan survives in some leaf (the
//! split is complete) and a child never costs less than its parent. On top of that (ICBS,
//! Boyarski et al. 2015): conflicts whose both children must cost more (cardinal, found with
//! MDDs) are split first; a child that costs no more and has fewer conflicts lends its path to
//! the parent instead of being added (bypass); and, optionally, the node's cost is raised by a
//! minimum vertex cover of its cardinal-conflict graph (the CG heuristic, Felner et al. 2018).
//!
//! Nodes are stored in one arena; each keeps its one new constraint and a parent link, and its
//! agents' paths as ids into a shared path store, so a child costs one path and one vector of
//! ids. Ties between equally cheap nodes go to fewer conflicts, then to the newest node.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use crate::model::{Cell, Objective, Plan, Problem};
use crate::search::spacetime::{Free, Mode, PathOutcome, PathPlanner, PathQuery, PathTable};
use crate::solver::stats::CbsStats;
use crate::solver::{SolveContext, SolveError, StopCheck};

use super::conflict::{Cardinality, Conflict, first_conflict};
use super::constraint::{Constraint, ConstraintTable};
use super::heuristic::min_vertex_cover;
use super::mdd::{Mdd, MddBuilder};

/// The switches of the search, each a [`crate::solver::Param`] of `cbs`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Options {
    /// Split cardinal, then semi-cardinal conflicts first (classified with MDDs).
    pub prioritize: bool,
    /// Adopt a child's path when it costs no more and has fewer conflicts.
    pub bypass: bool,
    /// Raise node costs by the CG heuristic (needs MDDs).
    pub cg: bool,
    /// Break low-level ties by the conflict-avoidance table.
    pub cat: bool,
}

struct PathRec {
    cells: Vec<Cell>,
    cost: u32,
    mdd: Option<Mdd>,
}

struct CtNode {
    parent: u32,
    /// The agent the new constraint is on (`u32::MAX` at the root).
    agent: u32,
    constraint: Constraint,
    paths: Vec<u32>,
    cost: u64,
    /// The admissible heuristic already added to `cost` for ordering (0 until computed).
    h: u64,
    h_done: bool,
    conflicts: Vec<Conflict>,
}

/// The counters reported in `stats`, as [`CbsStats`].
#[derive(Default, Debug)]
struct CbsCounters {
    /// The root's cost, once it is planned.
    root_cost: Option<u64>,
    generated: u64,
    expanded: u64,
    low_level_calls: u64,
    bypasses: u64,
    mdds: u64,
    cardinal: u64,
    semi_cardinal: u64,
    non_cardinal: u64,
    h_raised: u64,
}

/// The search state of one solve.
pub struct CbsSearch<'a> {
    problem: &'a Problem,
    objective: Objective,
    opts: Options,
    nodes: Vec<CtNode>,
    paths: Vec<PathRec>,
    open: BinaryHeap<Reverse<(u64, usize, u32)>>,
    low: PathPlanner,
    mdd: MddBuilder,
    /// The other agents' paths for the low level's tie-break (the conflict-avoidance table),
    /// and which stored path of each agent it holds (`u32::MAX`: none).
    cat: PathTable<'a>,
    cat_paths: Vec<u32>,
    n: CbsCounters,
}

/// How one low-level search ended.
enum LowLevel {
    /// The cheapest path under the agent's constraints, stored under this id.
    Path(u32),
    /// The constraints leave the agent no path.
    NoPath,
    /// The run must stop.
    Stopped,
}

/// How a search ended.
pub enum TreeOutcome {
    /// The optimum was found, offered and proved.
    Optimal,
    /// The constraint tree ran out: no plan exists.
    Exhausted,
    /// Deadline, node cap or iteration cap.
    Stopped,
}

impl<'a> CbsSearch<'a> {
    /// A search of `problem` under `objective`.
    pub fn new(problem: &'a Problem, objective: Objective, opts: Options) -> CbsSearch<'a> {
        CbsSearch {
            problem,
            objective,
            opts,
            nodes: Vec::new(),
            paths: Vec::new(),
            open: BinaryHeap::new(),
            low: PathPlanner::new(),
            mdd: MddBuilder::default(),
            cat: PathTable::new(problem.grid(), problem.rule()),
            cat_paths: vec![u32::MAX; problem.num_agents()],
            n: CbsCounters::default(),
        }
    }

    /// Runs the search until it proves the optimum, exhausts the tree or must stop.
    pub fn run(
        &mut self,
        ctx: &SolveContext,
        max_nodes: Option<u64>,
        max_expansions: Option<u64>,
    ) -> Result<TreeOutcome, SolveError> {
        let end = self.search(ctx, max_nodes, max_expansions);
        self.report(ctx);
        end
    }

    fn search(
        &mut self,
        ctx: &SolveContext,
        max_nodes: Option<u64>,
        max_expansions: Option<u64>,
    ) -> Result<TreeOutcome, SolveError> {
        let k = self.problem.num_agents();
        let mut stop = StopCheck::new(ctx, max_expansions);
        let stop = &mut stop;
        // The root: every agent alone, later ones avoiding earlier ones' paths.
        let mut root_paths = Vec::with_capacity(k);
        for i in 0..k {
            let table = ConstraintTable::default();
            let pid = match self.plan(i, &table, &root_paths, stop) {
                LowLevel::Path(pid) => pid,
                LowLevel::NoPath => {
                    return Err(SolveError::Internal(format!(
                        "agent {i} has no path alone though its goal is reachable"
                    )));
                }
                LowLevel::Stopped => return Ok(TreeOutcome::Stopped),
            };
            root_paths.push(pid);
        }
        let cost = root_paths
            .iter()
            .map(|&p| u64::from(self.paths[p as usize].cost))
            .sum();
        let mut conflicts = Vec::new();
        for i in 0..k {
            // All pairs of hundreds of long paths take milliseconds: keep the deadline.
            if stop.now() {
                return Ok(TreeOutcome::Stopped);
            }
            for j in i + 1..k {
                if let Some(c) = self.conflict_between(i, j, &root_paths) {
                    conflicts.push(c);
                }
            }
        }
        self.n.root_cost = Some(cost);
        self.add_node(
            CtNode {
                parent: u32::MAX,
                agent: u32::MAX,
                constraint: Constraint::Vertex {
                    cell: Cell(0),
                    t: 0,
                },
                paths: root_paths,
                cost,
                h: 0,
                h_done: false,
                conflicts,
            },
            ctx,
        );
        while let Some(Reverse((f, _, key))) = self.open.pop() {
            if stop.now() {
                return Ok(TreeOutcome::Stopped);
            }
            let id = (u32::MAX - key) as usize;
            if self.nodes[id].conflicts.is_empty() {
                // The cheapest node has a valid plan: it is optimal.
                self.offer(id, ctx);
                ctx.prove_optimal();
                return Ok(TreeOutcome::Optimal);
            }
            if self.opts.cg && !self.nodes[id].h_done {
                let h = self.cg_heuristic(id);
                let node = &mut self.nodes[id];
                node.h_done = true;
                if h > node.h {
                    node.h = h;
                    self.n.h_raised += 1;
                    if node.cost + h > f {
                        self.push_open(id);
                        continue;
                    }
                }
            }
            if stop.iteration() {
                return Ok(TreeOutcome::Stopped);
            }
            self.n.expanded += 1;
            if !self.expand(id, ctx, stop)? {
                return Ok(TreeOutcome::Stopped);
            }
            if max_nodes.is_some_and(|m| self.nodes.len() as u64 >= m) {
                return Ok(TreeOutcome::Stopped);
            }
        }
        Ok(TreeOutcome::Exhausted)
    }

    /// Splits one conflict of node `id` (after any bypasses). False when the run must stop.
    fn expand(
        &mut self,
        id: usize,
        ctx: &SolveContext,
        stop: &mut StopCheck<'_>,
    ) -> Result<bool, SolveError> {
        loop {
            let (conflict, kind) = self.choose(id);
            match kind {
                Cardinality::Cardinal => self.n.cardinal += 1,
                Cardinality::SemiCardinal => self.n.semi_cardinal += 1,
                Cardinality::NonCardinal => self.n.non_cardinal += 1,
                Cardinality::Unknown => {}
            }
            let (ci, cj) = conflict.split(self.problem.grid(), self.problem.rule());
            let mut children = Vec::with_capacity(2);
            let mut bypassed = false;
            for (agent, c) in [(conflict.i, ci), (conflict.j, cj)] {
                let Some(child) = self.child(id, agent as usize, c, stop) else {
                    if stop.stopped() {
                        return Ok(false);
                    }
                    continue; // no path for the agent: the child is pruned
                };
                let parent = &self.nodes[id];
                if self.opts.bypass
                    && kind != Cardinality::Cardinal
                    && child.cost == parent.cost
                    && child.conflicts.len() < parent.conflicts.len()
                {
                    // Bypass: the same cost with fewer conflicts; take the path, keep the node.
                    let pid = child.paths[agent as usize];
                    let rec = &self.paths[pid as usize];
                    let (cells, cost) = (rec.cells.clone(), rec.cost);
                    let own = self.store(cells, cost);
                    let node = &mut self.nodes[id];
                    node.paths[agent as usize] = own;
                    node.conflicts = child.conflicts;
                    node.h_done = false;
                    self.n.bypasses += 1;
                    bypassed = true;
                    break;
                }
                children.push(child);
            }
            if bypassed {
                if self.nodes[id].conflicts.is_empty() {
                    // The bypass removed the last conflict: the node is a valid plan of its
                    // (minimal) cost; put it back so that it is proved when it is the cheapest.
                    self.offer(id, ctx);
                    self.push_open(id);
                    return Ok(true);
                }
                continue;
            }
            for child in children {
                self.add_node(child, ctx);
            }
            return Ok(true);
        }
    }

    /// The child of node `id` with constraint `c` on `agent`, or `None` when the agent has no
    /// path under its constraints (or the run stopped).
    fn child(
        &mut self,
        id: usize,
        agent: usize,
        c: Constraint,
        stop: &mut StopCheck<'_>,
    ) -> Option<CtNode> {
        let mut list = vec![c];
        self.constraints_of(id, agent, &mut list);
        let table = ConstraintTable::new(self.problem.goal(agent), &list);
        let paths = self.nodes[id].paths.clone();
        let pid = match self.plan(agent, &table, &paths, stop) {
            LowLevel::Path(pid) => pid,
            LowLevel::NoPath | LowLevel::Stopped => return None,
        };
        let parent = &self.nodes[id];
        let old = u64::from(self.paths[parent.paths[agent] as usize].cost);
        let new = u64::from(self.paths[pid as usize].cost);
        let mut paths = parent.paths.clone();
        paths[agent] = pid;
        let mut conflicts: Vec<Conflict> = parent
            .conflicts
            .iter()
            .filter(|k| k.i as usize != agent && k.j as usize != agent)
            .copied()
            .collect();
        for other in 0..paths.len() {
            if other != agent {
                let (a, b) = (agent.min(other), agent.max(other));
                if let Some(k) = self.conflict_between(a, b, &paths) {
                    conflicts.push(k);
                }
            }
        }
        let cost = parent.cost - old + new;
        Some(CtNode {
            parent: id as u32,
            agent: agent as u32,
            constraint: c,
            paths,
            cost,
            // Path-max: the subtree's optimum is no less than the parent's bound.
            h: (parent.cost + parent.h).saturating_sub(cost),
            h_done: false,
            conflicts,
        })
    }

    /// Pushes a node; a conflict-free one is a valid plan and is offered at once.
    fn add_node(&mut self, node: CtNode, ctx: &SolveContext) {
        let id = self.nodes.len();
        let valid = node.conflicts.is_empty();
        self.nodes.push(node);
        self.n.generated += 1;
        self.push_open(id);
        if valid {
            self.offer(id, ctx);
        }
    }

    /// Queues node `id` on (f, conflicts, newest first); `u32::MAX - id` is undone on pop.
    fn push_open(&mut self, id: usize) {
        let node = &self.nodes[id];
        let key = (
            node.cost + node.h,
            node.conflicts.len(),
            u32::MAX - id as u32,
        );
        self.open.push(Reverse(key));
    }

    fn offer(&self, id: usize, ctx: &SolveContext) {
        let paths = self.nodes[id]
            .paths
            .iter()
            .map(|&p| self.paths[p as usize].cells.clone())
            .collect();
        ctx.offer(Plan::new(paths));
    }

    /// Agent `agent`'s constraints on the path from node `id` to the root.
    fn constraints_of(&self, mut id: usize, agent: usize, out: &mut Vec<Constraint>) {
        while id != u32::MAX as usize {
            let n = &self.nodes[id];
            if n.agent as usize == agent {
                out.push(n.constraint);
            }
            id = n.parent as usize;
        }
    }

    fn query(&self, agent: usize) -> PathQuery<'a> {
        let p = self.problem;
        PathQuery {
            grid: p.grid(),
            rule: p.rule(),
            dist: p.distance(agent),
            start: p.start(agent),
            goal: p.goal(agent),
            objective: self.objective,
            finish_min: 0,
            bound: u32::MAX,
            max_nodes: usize::MAX,
        }
    }

    /// One low-level search for `agent` under `table`, ties broken towards the fewest
    /// conflicts with the other agents' paths `paths` (ids; agents past its end have none).
    fn plan(
        &mut self,
        agent: usize,
        table: &ConstraintTable,
        paths: &[u32],
        stop: &mut StopCheck<'_>,
    ) -> LowLevel {
        self.n.low_level_calls += 1;
        let q = self.query(agent);
        let out = if self.opts.cat {
            // Only the agents whose path differs from the table's are swapped.
            for k in 0..self.cat_paths.len() {
                let want = if k == agent {
                    u32::MAX
                } else {
                    paths.get(k).copied().unwrap_or(u32::MAX)
                };
                if self.cat_paths[k] != want {
                    match want {
                        u32::MAX => self.cat.remove(k),
                        pid => self.cat.insert(k, &self.paths[pid as usize].cells),
                    }
                    self.cat_paths[k] = want;
                }
            }
            self.low.search(Mode::AStar, &q, table, &self.cat, stop)
        } else {
            self.low.search(Mode::AStar, &q, table, &Free, stop)
        };
        match out {
            PathOutcome::Found { cost, .. } => {
                let cells = self.low.path.clone();
                LowLevel::Path(self.store(cells, cost))
            }
            PathOutcome::NoPath | PathOutcome::Pruned => LowLevel::NoPath,
            PathOutcome::Stopped | PathOutcome::NodeLimit => LowLevel::Stopped,
        }
    }

    fn store(&mut self, cells: Vec<Cell>, cost: u32) -> u32 {
        self.paths.push(PathRec {
            cells,
            cost,
            mdd: None,
        });
        self.paths.len() as u32 - 1
    }

    fn conflict_between(&self, i: usize, j: usize, paths: &[u32]) -> Option<Conflict> {
        first_conflict(
            self.problem.grid(),
            self.problem.rule(),
            i as u32,
            &self.paths[paths[i] as usize].cells,
            j as u32,
            &self.paths[paths[j] as usize].cells,
        )
    }

    /// Builds (once per path) the MDD of `agent`'s path in node `id`.
    fn ensure_mdd(&mut self, id: usize, agent: usize) {
        let pid = self.nodes[id].paths[agent] as usize;
        if self.paths[pid].mdd.is_some() {
            return;
        }
        let mut list = Vec::new();
        self.constraints_of(id, agent, &mut list);
        let table = ConstraintTable::new(self.problem.goal(agent), &list);
        let cost = self.paths[pid].cost;
        let mdd = self.mdd.build(&self.query(agent), &table, cost);
        self.n.mdds += 1;
        self.paths[pid].mdd = Some(mdd);
    }

    /// Whether splitting `c` must raise agent i's (`first`) or j's cost.
    fn forced(&self, id: usize, c: &Conflict, first: bool) -> bool {
        let node = &self.nodes[id];
        let agent = if first { c.i } else { c.j };
        let mdd = self.paths[node.paths[agent as usize] as usize]
            .mdd
            .as_ref()
            .expect("MDD built before classification");
        let t = c.t as usize;
        let vertex = self
            .problem
            .rule()
            .conflict_static(self.problem.grid(), c.a.1, c.b.1);
        mdd.singleton(t + 1) && (vertex || mdd.singleton(t))
    }

    fn classify(&mut self, id: usize, c: &Conflict) -> Cardinality {
        self.ensure_mdd(id, c.i as usize);
        self.ensure_mdd(id, c.j as usize);
        match (self.forced(id, c, true), self.forced(id, c, false)) {
            (true, true) => Cardinality::Cardinal,
            (false, false) => Cardinality::NonCardinal,
            _ => Cardinality::SemiCardinal,
        }
    }

    /// The conflict to split: the best class first, then the earliest, then by agents.
    fn choose(&mut self, id: usize) -> (Conflict, Cardinality) {
        let conflicts = self.nodes[id].conflicts.clone();
        let mut best: Option<(Cardinality, u32, u32, u32, Conflict)> = None;
        for c in conflicts {
            let kind = if self.opts.prioritize {
                self.classify(id, &c)
            } else {
                Cardinality::Unknown
            };
            let key = (kind, c.t, c.i, c.j, c);
            if best
                .as_ref()
                .is_none_or(|b| (key.0, key.1, key.2, key.3) < (b.0, b.1, b.2, b.3))
            {
                best = Some(key);
            }
        }
        let b = best.expect("a node with conflicts");
        (b.4, b.0)
    }

    /// The CG heuristic of node `id`: a minimum vertex cover of its cardinal conflicts.
    fn cg_heuristic(&mut self, id: usize) -> u64 {
        let conflicts = self.nodes[id].conflicts.clone();
        let mut edges = Vec::new();
        for c in &conflicts {
            if self.classify(id, c) == Cardinality::Cardinal {
                edges.push((c.i, c.j));
            }
        }
        min_vertex_cover(&edges) as u64
    }

    fn report(&self, ctx: &SolveContext) {
        let n = &self.n;
        ctx.record(&CbsStats {
            root_cost: n.root_cost,
            ct_generated: n.generated,
            ct_expanded: n.expanded,
            low_level_calls: n.low_level_calls,
            low_level_expansions: self.low.expansions,
            low_level_peak_nodes: self.low.peak_nodes as u64,
            bypasses: n.bypasses,
            mdds: n.mdds,
            split_cardinal: n.cardinal,
            split_semi_cardinal: n.semi_cardinal,
            split_non_cardinal: n.non_cardinal,
            h_raised: n.h_raised,
        });
    }
}
