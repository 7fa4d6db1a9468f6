//! Standley's independence detection (AAAI 2010): plan agents apart, couple only those that
//! conflict — the engine of `odid` and `oa`.
//!
//! Most agents of an instance never interact, so ID plans each one alone and only couples
//! those that actually conflict. Each agent starts as its own group, planned
//! optimally, ties broken towards the fewest conflicts with the others' current paths (a
//! conflict-avoidance table). Then, until the plans are conflict-free: take the earliest
//! conflict between two groups; the first time this pair conflicts, try to replan one group at
//! its same cost around the other's paths (as hard constraints), then the other; failing both
//! (or when the pair has conflicted before), merge them into one group and plan it with OD
//! ([`crate::search::joint`]). Every group's plan then costs its own optimum, and their sum
//! bounds the team's from below, so a conflict-free result is optimal.
//!
//! [`Independence::resolve`] takes a cap on the group size: a pair that may not merge under
//! the cap is resolved by replanning one group around the other at any cost instead, which
//! is what OA ([`crate::algorithms::oa`]) raises phase by phase. Both ways are tried — each a
//! search bounded to a quarter of the node cap, since around another group's paths the
//! time-extended space of a group that cannot avoid them may be large — and the one that
//! raises the cost least is kept (then the one with fewer conflicts with the rest): the first
//! plan's quality rests on these choices. When neither way finds a plan, or such replans
//! keep chasing each other round (more than `10 · agents + 20` in one resolution), the cap is
//! too small for this instance and OA raises it.

use rustc_hash::FxHashSet;

use crate::model::{Cell, Objective, Plan, Problem, trim_final_waits};
use crate::search::conflicts;
use crate::solver::stats::{IndependenceStats, StoppedBy};
use crate::solver::{SolveContext, SolveError};

use crate::search::joint::{
    self as joint, Budget, Expansion, GroupOutcome, GroupQuery, GroupSearch,
};
use crate::search::spacetime::{Mode, PathOutcome, PathPlanner, PathQuery, PathTable};

/// One independence group: agents planned together.
#[derive(Clone, Debug)]
pub struct Group {
    /// Its agents, increasing.
    pub agents: Vec<usize>,
    /// The cost of its current paths.
    pub cost: u64,
    /// Its proved optimum alone (a lower bound on its share of any plan).
    pub lb: u64,
    alive: bool,
}

/// How a run of [`Independence::resolve`] ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Resolution {
    /// The groups' paths are conflict-free.
    Solved,
    /// A group's whole space was exhausted without a plan: the instance has none.
    Infeasible,
    /// A conflict could not be resolved within the group-size cap.
    CapTooSmall,
    /// The deadline, a cancel or the expansion budget.
    Stopped,
    /// A search reached the node cap.
    NodeLimit,
    /// A merged group grew beyond what the joint-state search holds.
    TooLarge(usize),
}

/// Counters of the independence detection.
#[derive(Clone, Copy, Debug, Default)]
pub struct IdCounters {
    /// Groups merged.
    pub merges: u64,
    /// Successful replans at the same cost around another group.
    pub same_cost_replans: u64,
    /// Replans at any cost around another group (OA's capped phases).
    pub avoid_replans: u64,
    /// The largest group planned.
    pub largest_group: usize,
}

/// The state of an independence detection: groups, their paths, the pairs tried.
pub struct Independence<'p> {
    problem: &'p Problem,
    search: GroupSearch<'p>,
    /// Singleton groups are planned by the space-time planner.
    single: PathPlanner,
    /// The paths a group must not conflict with, and those it counts conflicts with; each
    /// with the version of every agent's path it holds (0: none).
    hard: PathTable<'p>,
    hard_has: Vec<u64>,
    soft: PathTable<'p>,
    soft_has: Vec<u64>,
    /// Bumped whenever an agent's path is replaced (versions start at 1).
    version: Vec<u64>,
    node_cap: usize,
    group_of: Vec<usize>,
    groups: Vec<Group>,
    paths: Vec<Vec<Cell>>,
    /// Pairs of group ids that have conflicted before.
    tried: FxHashSet<(usize, usize)>,
    /// What it did.
    pub stats: IdCounters,
}

impl<'p> Independence<'p> {
    /// Singleton groups, not yet planned (see [`Independence::init`]).
    pub fn new(problem: &'p Problem, node_cap: usize) -> Independence<'p> {
        let n = problem.num_agents();
        Independence {
            problem,
            search: GroupSearch::new(problem),
            single: PathPlanner::new(),
            hard: PathTable::new(problem.grid(), problem.rule()),
            hard_has: vec![0; n],
            soft: PathTable::new(problem.grid(), problem.rule()),
            soft_has: vec![0; n],
            version: vec![1; n],
            node_cap,
            group_of: (0..n).collect(),
            groups: (0..n)
                .map(|i| Group {
                    agents: vec![i],
                    cost: 0,
                    lb: problem.distance(i).get(problem.start(i)) as u64,
                    alive: true,
                })
                .collect(),
            paths: vec![Vec::new(); n],
            tried: FxHashSet::default(),
            stats: IdCounters::default(),
        }
    }

    /// Plans every agent alone, in order, avoiding conflicts with those planned before it
    /// where that costs nothing.
    pub fn init(&mut self, budget: &mut Budget) -> Result<(), Resolution> {
        for i in 0..self.problem.num_agents() {
            let planned: Vec<usize> = (0..i).collect();
            match self.plan(i, &[], &planned, None, self.node_cap, budget) {
                GroupOutcome::Found(f) => self.install(i, f),
                GroupOutcome::Exhausted => return Err(Resolution::Infeasible),
                GroupOutcome::Stopped => return Err(Resolution::Stopped),
                GroupOutcome::NodeLimit => return Err(Resolution::NodeLimit),
                GroupOutcome::TooLarge => return Err(Resolution::TooLarge(1)),
            }
        }
        self.stats.largest_group = 1;
        Ok(())
    }

    /// Plans group `gid` around the paths of groups `hard` (constraints), counting
    /// conflicts with the paths of agents `soft`, within `cost_cap`.
    fn plan(
        &mut self,
        gid: usize,
        hard: &[usize],
        soft: &[usize],
        cost_cap: Option<u64>,
        node_cap: usize,
        budget: &mut Budget,
    ) -> GroupOutcome {
        let n = self.paths.len();
        let mut want = vec![false; n];
        for &h in hard {
            for &a in &self.groups[h].agents {
                want[a] = true;
            }
        }
        sync(
            &mut self.hard,
            &mut self.hard_has,
            &want,
            &self.paths,
            &self.version,
        );
        want.fill(false);
        for &a in soft {
            want[a] = true;
        }
        sync(
            &mut self.soft,
            &mut self.soft_has,
            &want,
            &self.paths,
            &self.version,
        );
        let agents = &self.groups[gid].agents;
        if let [agent] = agents[..] {
            return self.plan_single(agent, cost_cap, node_cap, budget);
        }
        let query = GroupQuery {
            agents,
            expansion: Expansion::Decomposed,
            cost_cap,
            node_cap,
        };
        self.search.search(&query, &self.hard, &self.soft, budget)
    }

    /// Plans one agent with the space-time planner, as a group search of one would.
    fn plan_single(
        &mut self,
        agent: usize,
        cost_cap: Option<u64>,
        node_cap: usize,
        budget: &mut Budget,
    ) -> GroupOutcome {
        let p = self.problem;
        let q = PathQuery {
            grid: p.grid(),
            rule: p.rule(),
            dist: p.distance(agent),
            start: p.start(agent),
            goal: p.goal(agent),
            objective: Objective::Cost,
            finish_min: 0,
            bound: cost_cap.map_or(u32::MAX, |c| {
                c.saturating_add(1).min(u32::MAX as u64) as u32
            }),
            max_nodes: node_cap,
        };
        let before = self.single.expansions;
        let out = self
            .single
            .search(Mode::AStar, &q, &self.hard, &self.soft, budget.stop_check());
        budget.stats.searches += 1;
        budget.stats.expansions += self.single.expansions - before;
        budget.stats.max_stored = budget.stats.max_stored.max(self.single.peak_nodes as u64);
        match out {
            PathOutcome::Found { cost, conflicts } => {
                let mut path = self.single.path.clone();
                trim_final_waits(&mut path);
                GroupOutcome::Found(joint::Found {
                    paths: vec![path],
                    cost: u64::from(cost),
                    conflicts: u64::from(conflicts),
                })
            }
            PathOutcome::NoPath | PathOutcome::Pruned => GroupOutcome::Exhausted,
            PathOutcome::Stopped => GroupOutcome::Stopped,
            PathOutcome::NodeLimit => GroupOutcome::NodeLimit,
        }
    }

    /// Every agent outside group `gid` and groups `hard`.
    fn others(&self, gid: usize, hard: &[usize]) -> Vec<usize> {
        (0..self.paths.len())
            .filter(|&a| self.group_of[a] != gid && !hard.contains(&self.group_of[a]))
            .collect()
    }

    fn install(&mut self, gid: usize, found: joint::Found) {
        let g = &mut self.groups[gid];
        for (j, &a) in g.agents.iter().enumerate() {
            self.paths[a] = found.paths[j].clone();
            self.version[a] += 1;
        }
        g.cost = found.cost;
    }

    /// The earliest conflict between agents of two different groups, as their group ids: of
    /// the conflicts at the earliest step, the one of the lowest `(j, i)`, `i < j`.
    pub fn first_conflict(&self) -> Option<(usize, usize)> {
        let grid = self.problem.grid();
        let rule = self.problem.rule();
        let n = self.paths.len();
        let mut earliest: Option<(usize, usize, usize)> = None;
        for j in 0..n {
            for i in 0..j {
                if self.group_of[i] == self.group_of[j] {
                    continue;
                }
                // A conflict at the earliest step so far found for a lower pair wins: look
                // only before it.
                let before = earliest.map_or(usize::MAX, |(t, _, _)| t);
                let paths = (&self.paths[i], &self.paths[j]);
                if let Some(t) = conflicts::first_conflict(grid, rule, paths.0, paths.1, before) {
                    earliest = Some((t, i, j));
                }
            }
        }
        earliest.map(|(_, i, j)| (self.group_of[i], self.group_of[j]))
    }

    fn merge(&mut self, a: usize, b: usize) -> usize {
        let mut agents = self.groups[a].agents.clone();
        agents.extend_from_slice(&self.groups[b].agents);
        agents.sort_unstable();
        let id = self.groups.len();
        for &x in &agents {
            self.group_of[x] = id;
        }
        self.groups[a].alive = false;
        self.groups[b].alive = false;
        self.stats.merges += 1;
        self.stats.largest_group = self.stats.largest_group.max(agents.len());
        self.groups.push(Group {
            lb: self.groups[a].lb + self.groups[b].lb,
            agents,
            cost: 0,
            alive: true,
        });
        id
    }

    /// Plans group `gid` optimally on its own (ties towards fewer conflicts) and records its
    /// cost as its proved optimum.
    fn plan_optimally(&mut self, gid: usize, budget: &mut Budget) -> Result<(), Resolution> {
        let soft = self.others(gid, &[]);
        match self.plan(gid, &[], &soft, None, self.node_cap, budget) {
            GroupOutcome::Found(f) => {
                self.groups[gid].lb = f.cost;
                self.install(gid, f);
                Ok(())
            }
            GroupOutcome::Exhausted => Err(Resolution::Infeasible),
            GroupOutcome::Stopped => Err(Resolution::Stopped),
            GroupOutcome::NodeLimit => Err(Resolution::NodeLimit),
            GroupOutcome::TooLarge => Err(Resolution::TooLarge(self.groups[gid].agents.len())),
        }
    }

    /// Tries to replan group `x` around group `y`'s paths: at most at `cost_cap`, within
    /// `node_cap` states. Returns whether it did; `Err` when the run must stop.
    fn replan_around(
        &mut self,
        x: usize,
        y: usize,
        cost_cap: Option<u64>,
        node_cap: usize,
        budget: &mut Budget,
    ) -> Result<bool, Resolution> {
        let soft = self.others(x, &[y]);
        match self.plan(x, &[y], &soft, cost_cap, node_cap, budget) {
            GroupOutcome::Found(f) => {
                self.install(x, f);
                Ok(true)
            }
            GroupOutcome::Exhausted | GroupOutcome::NodeLimit => Ok(false),
            GroupOutcome::Stopped => Err(Resolution::Stopped),
            GroupOutcome::TooLarge => Err(Resolution::TooLarge(self.groups[x].agents.len())),
        }
    }

    /// Resolves conflicts until none is left, merging groups of up to `cap` agents; a pair
    /// that may not merge is resolved by replanning one around the other at any cost.
    pub fn resolve(&mut self, cap: usize, budget: &mut Budget) -> Resolution {
        match self.resolve_inner(cap, budget) {
            Ok(()) => Resolution::Solved,
            Err(e) => e,
        }
    }

    fn resolve_inner(&mut self, cap: usize, budget: &mut Budget) -> Result<(), Resolution> {
        // Capped resolution may cycle (x avoids y, then y avoids x …): give it a budget.
        let avoid_limit = 10 * self.paths.len() as u64 + 20;
        let mut avoids = 0;
        'conflicts: loop {
            if budget.stopped() {
                return Err(Resolution::Stopped);
            }
            let Some((a, b)) = self.first_conflict() else {
                return Ok(());
            };
            if self.tried.insert((a.min(b), a.max(b))) {
                for (x, y) in [(a, b), (b, a)] {
                    let cost = self.groups[x].cost;
                    if self.replan_around(x, y, Some(cost), self.node_cap, budget)? {
                        self.stats.same_cost_replans += 1;
                        continue 'conflicts;
                    }
                }
            }
            if self.groups[a].agents.len() + self.groups[b].agents.len() <= cap {
                let m = self.merge(a, b);
                self.plan_optimally(m, budget)?;
                continue;
            }
            avoids += 1;
            if avoids > avoid_limit {
                return Err(Resolution::CapTooSmall);
            }
            // A bounded search: around another group's paths, the time-extended space of a
            // group that cannot avoid them may be large, and failing is an answer here.
            // Both ways are tried and the cheaper kept (then the one with fewer conflicts):
            // the first plan's quality rests on these choices.
            let cap_nodes = (self.node_cap / 4).max(1);
            let mut best: Option<(u64, u64, usize, joint::Found)> = None;
            for (x, y) in [(a, b), (b, a)] {
                let soft = self.others(x, &[y]);
                match self.plan(x, &[y], &soft, None, cap_nodes, budget) {
                    GroupOutcome::Found(f) => {
                        let increase = f.cost - self.groups[x].cost.min(f.cost);
                        if best
                            .as_ref()
                            .is_none_or(|b| (increase, f.conflicts) < (b.0, b.1))
                        {
                            best = Some((increase, f.conflicts, x, f));
                        }
                    }
                    GroupOutcome::Exhausted | GroupOutcome::NodeLimit => {}
                    GroupOutcome::Stopped => return Err(Resolution::Stopped),
                    GroupOutcome::TooLarge => {
                        return Err(Resolution::TooLarge(self.groups[x].agents.len()));
                    }
                }
            }
            let Some((_, _, x, found)) = best else {
                return Err(Resolution::CapTooSmall);
            };
            self.install(x, found);
            self.stats.avoid_replans += 1;
        }
    }

    /// Replans optimally every group whose cost exceeds its proved optimum.
    pub fn reoptimise(&mut self, budget: &mut Budget) -> Result<(), Resolution> {
        for gid in 0..self.groups.len() {
            if self.groups[gid].alive && self.groups[gid].cost > self.groups[gid].lb {
                self.plan_optimally(gid, budget)?;
            }
        }
        Ok(())
    }

    /// The current paths as a plan.
    pub fn plan_now(&self) -> Plan {
        Plan::new(self.paths.clone())
    }

    /// The current groups.
    pub fn groups(&self) -> impl Iterator<Item = &Group> {
        self.groups.iter().filter(|g| g.alive)
    }

    /// The cost of the current paths.
    pub fn cost(&self) -> u64 {
        self.groups().map(|g| g.cost).sum()
    }

    /// The sum of the groups' proved optima: a lower bound on the team's optimum.
    pub fn lower_bound(&self) -> u64 {
        self.groups().map(|g| g.lb).sum()
    }

    /// Records the counters in the run's `stats`.
    pub fn report(&self, ctx: &SolveContext) {
        ctx.record(&IndependenceStats {
            merges: self.stats.merges,
            same_cost_replans: self.stats.same_cost_replans,
            avoid_replans: self.stats.avoid_replans,
            largest_group: self.stats.largest_group as u64,
            groups: self.groups().count() as u64,
        });
    }

    /// Ends a solve whose resolution ended in `end`: the counters go into `ctx`'s stats, and an
    /// exhausted space, the node cap or an oversized group are declared. A `Solved` end is
    /// the caller's to offer.
    pub fn conclude(
        &self,
        end: Resolution,
        budget: &Budget,
        ctx: &SolveContext,
    ) -> Result<(), SolveError> {
        budget.report((end == Resolution::NodeLimit).then_some(StoppedBy::MaxNodes));
        self.report(ctx);
        match end {
            Resolution::Infeasible => ctx.prove_infeasible(),
            Resolution::TooLarge(n) => return Err(joint::too_large(n)),
            Resolution::Solved
            | Resolution::CapTooSmall
            | Resolution::Stopped
            | Resolution::NodeLimit => {}
        }
        Ok(())
    }
}

/// Makes `table` hold exactly the current paths of the agents `want`s, touching only those
/// whose path changed since (`has[a]`: the version it holds, 0 for none).
fn sync(
    table: &mut PathTable<'_>,
    has: &mut [u64],
    want: &[bool],
    paths: &[Vec<Cell>],
    version: &[u64],
) {
    for a in 0..paths.len() {
        let v = if want[a] && !paths[a].is_empty() {
            version[a]
        } else {
            0
        };
        if has[a] != v {
            match v {
                0 => table.remove(a),
                _ => table.insert(a, &paths[a]),
            }
            has[a] = v;
        }
    }
}
