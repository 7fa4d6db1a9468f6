//! One LNS worker: a plan, its paths in a [`PathTable`], and the destroy–repair iteration on
//! them; also the replay of another worker's accepted changes onto this plan.
//!
//! An iteration takes the neighbourhood's paths out of the table, replans its agents one by
//! one in a random order with SIPP against every other path (the ones already replanned
//! included), and keeps the new paths when they cost strictly less in total; otherwise the
//! old paths go back. Each agent's search is bounded by what the old total leaves once the
//! agents replanned so far and the shortest distances of those still to come are paid, so a
//! repair that cannot win is cut off early (branch and bound, as in pp).

use crate::model::{Cell, Objective, Plan, Problem, trim_final_waits};
use crate::rng::{Rng, shuffle};
use crate::search::spacetime::{
    Free, HardConstraints, Mode, PathOutcome, PathPlanner, PathQuery, PathTable,
};
use crate::solver::StopCheck;

use super::neighbourhood::Picker;
use super::size::Sizer;

/// Accepted new paths for some agents: what one worker hands the others.
#[derive(Clone)]
pub struct Change {
    /// The agents, in the order they were replanned.
    pub agents: Vec<u32>,
    /// Their new paths, in the same order.
    pub paths: Vec<Vec<Cell>>,
    /// Their paths before, in the same order.
    pub old: Vec<Vec<Cell>>,
}

/// How one iteration ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Step {
    /// The neighbourhood got cheaper paths: the cost fell by this much.
    Improved(u64),
    /// No cheaper repair was found; the plan is unchanged.
    Kept,
    /// The run must stop; the plan is unchanged.
    Stopped,
}

/// One worker's plan and buffers.
pub struct Worker<'a> {
    problem: &'a Problem,
    objective: Objective,
    /// The current plan's paths (trailing goal waits trimmed) and per-agent costs.
    paths: Vec<Vec<Cell>>,
    costs: Vec<u64>,
    /// Per agent: cost beyond its shortest distance.
    delays: Vec<u64>,
    total: u64,
    table: PathTable<'a>,
    planner: PathPlanner,
    max_nodes: usize,
    rng: Rng,
    pub(super) picker: Picker<'a>,
    pub(super) sizer: Sizer,
    neighbourhood: Vec<u32>,
    fresh: Vec<Vec<Cell>>,
    /// Per agent of the neighbourhood: whether its path is already in the table.
    placed: Vec<bool>,
    /// The changes accepted since the last [`Worker::take_log`].
    log: Vec<Change>,
    /// Counters: iterations run, their work and the replays' (see [`Worker::work`]), and
    /// changes of other workers replayed and kept.
    pub(super) iterations: u64,
    work: u64,
    pub(super) merged: u64,
    /// The part of [`Worker::work`] spent keeping in step with other workers: replaying
    /// their changes, adopting their plans.
    pub(super) catch_up_work: u64,
}

impl<'a> Worker<'a> {
    /// A worker starting from `plan` (a valid plan of `problem`), or `None` when `stop`
    /// said stop while the plan's paths were being tabled (a plan of millions of cells
    /// takes a good part of a second).
    pub fn new(
        problem: &'a Problem,
        objective: Objective,
        plan: &Plan,
        (picker, sizer): (Picker<'a>, Sizer),
        rng: Rng,
        max_nodes: usize,
        stop: &mut StopCheck<'_>,
    ) -> Option<Worker<'a>> {
        let n = problem.num_agents();
        let mut w = Worker {
            problem,
            objective,
            paths: vec![Vec::new(); n],
            costs: vec![0; n],
            delays: vec![0; n],
            total: 0,
            table: PathTable::new(problem.grid(), problem.rule()),
            planner: PathPlanner::new(),
            max_nodes,
            rng,
            picker,
            sizer,
            neighbourhood: Vec::new(),
            fresh: Vec::new(),
            placed: Vec::new(),
            log: Vec::new(),
            iterations: 0,
            work: 0,
            merged: 0,
            catch_up_work: 0,
        };
        for (i, p) in plan.paths.iter().enumerate() {
            if stop.now() {
                return None;
            }
            let mut p = p.clone();
            trim_final_waits(&mut p);
            w.set_path(i, p);
            w.table.insert(i, &w.paths[i]);
        }
        Some(w)
    }

    /// SIPP expansions of every repair so far.
    pub fn expansions(&self) -> u64 {
        self.planner.expansions
    }

    /// The work of the iterations and replays so far: SIPP expansions plus twice the path
    /// cells taken out of the table and put back, a deterministic measure of their time.
    pub fn work(&self) -> u64 {
        self.work
    }

    /// The plan's objective value.
    pub fn total(&self) -> u64 {
        self.total
    }

    /// The current plan.
    pub fn plan(&self) -> Plan {
        Plan::new(self.paths.clone())
    }

    /// The current plan's paths, final waits trimmed.
    pub fn paths(&self) -> &[Vec<Cell>] {
        &self.paths
    }

    /// Makes `paths` (another worker's plan of the same problem, final waits trimmed, valid)
    /// this worker's plan, moving only the paths that differ; returns how many did. Its
    /// work, two units per cell moved, counts as replaying.
    pub fn adopt(&mut self, paths: &[Vec<Cell>]) -> usize {
        let differ: Vec<usize> = (0..paths.len())
            .filter(|&a| self.paths[a] != paths[a])
            .collect();
        // Every old path leaves the table before any new one enters: an agent's new path may
        // cross another's old one, which is leaving too.
        let mut cells = 0;
        for &a in &differ {
            cells += self.paths[a].len() + paths[a].len();
            self.table.remove(a);
        }
        for &a in &differ {
            self.table.insert(a, &paths[a]);
            self.set_path(a, paths[a].clone());
        }
        self.work += cells as u64;
        self.catch_up_work += cells as u64;
        differ.len()
    }

    /// The changes accepted since the last call.
    pub fn take_log(&mut self) -> Vec<Change> {
        std::mem::take(&mut self.log)
    }

    fn set_path(&mut self, i: usize, path: Vec<Cell>) {
        let p = self.problem;
        let cost = self.objective.path_cost(&path, p.goal(i));
        self.total = self.total - self.costs[i] + cost;
        self.costs[i] = cost;
        self.delays[i] = cost.saturating_sub(p.distance(i).get(p.start(i)) as u64);
        self.paths[i] = path;
    }

    /// One destroy–repair iteration, its heuristic drawn by the picker and its size by the
    /// sizer.
    pub fn step(&mut self, stop: &mut StopCheck<'_>) -> Step {
        let h = self.picker.draw(&mut self.rng);
        let k = self.sizer.draw(&mut self.rng);
        self.iterate(h, k, stop)
    }

    /// One destroy–repair iteration with a neighbourhood of the heuristic `h` (0 random, 1
    /// agent-based, 2 map-based) and of the sizer's `k`-th size.
    pub fn iterate(&mut self, h: usize, k: usize, stop: &mut StopCheck<'_>) -> Step {
        self.iterations += 1;
        let mut nb = std::mem::take(&mut self.neighbourhood);
        self.picker.pick(
            h,
            self.sizer.sizes()[k],
            &self.paths,
            &self.delays,
            &self.table,
            &mut self.rng,
            &mut nb,
        );
        shuffle(&mut nb, &mut self.rng);
        let (step, work) = self.measured(&nb, None, stop);
        if step != Step::Stopped {
            let gain = match step {
                Step::Improved(g) => g,
                _ => 0,
            };
            self.picker.feedback(h, nb.len(), gain);
            self.sizer.feedback(k, gain, work);
        }
        self.neighbourhood = nb;
        step
    }

    /// [`Worker::repair`] of `nb` (logged unless it replays `hints`) and its work, added to
    /// [`Worker::work`].
    fn measured(
        &mut self,
        nb: &[u32],
        hints: Option<&[Vec<Cell>]>,
        stop: &mut StopCheck<'_>,
    ) -> (Step, u64) {
        let before = self.planner.expansions;
        let cells: usize = nb.iter().map(|&a| self.paths[a as usize].len()).sum();
        let step = self.repair(nb, hints, hints.is_none(), stop);
        // Taking the paths out and putting paths back costs about a unit per cell.
        let work = self.planner.expansions - before + 2 * cells as u64;
        self.work += work;
        (step, work)
    }

    /// Replans the agents of `nb` in that order against everyone else; with `hints` (one
    /// path per agent of `nb`), first takes each hint that fits, in order, and replans only
    /// the agents whose hint does not. A cheaper result is kept, and logged when `log` says
    /// so.
    fn repair(
        &mut self,
        nb: &[u32],
        hints: Option<&[Vec<Cell>]>,
        log: bool,
        stop: &mut StopCheck<'_>,
    ) -> Step {
        let p = self.problem;
        let lb = |a: u32| p.distance(a as usize).get(p.start(a as usize)) as u64;
        let old: u64 = nb.iter().map(|&a| self.costs[a as usize]).sum();
        let mut remaining: u64 = nb.iter().map(|&a| lb(a)).sum();
        for &a in nb {
            self.table.remove(a as usize);
        }
        self.fresh.resize_with(nb.len(), Vec::new);
        self.placed.clear();
        self.placed.resize(nb.len(), false);
        let mut partial = 0u64;
        for (j, hint) in hints.into_iter().flatten().enumerate() {
            let a = nb[j] as usize;
            if fits(&self.table, hint, p.goal(a)) {
                self.fresh[j].clone_from(hint);
                self.table.insert(a, hint);
                partial += self.objective.path_cost(hint, p.goal(a));
                remaining -= lb(nb[j]);
                self.placed[j] = true;
            }
        }
        let mut outcome = None;
        for (j, &a) in nb.iter().enumerate() {
            if self.placed[j] {
                continue;
            }
            let a = a as usize;
            let dist = p.distance(a);
            remaining -= dist.get(p.start(a)) as u64;
            // The total must end strictly below `old`.
            let Some(bound) = old.checked_sub(partial + remaining).filter(|&b| b > 0) else {
                outcome = Some(Step::Kept);
                break;
            };
            let q = PathQuery {
                grid: p.grid(),
                rule: p.rule(),
                dist,
                start: p.start(a),
                goal: p.goal(a),
                objective: self.objective,
                finish_min: 0,
                bound: bound.min(u32::MAX as u64) as u32,
                max_nodes: self.max_nodes,
            };
            match self
                .planner
                .search(Mode::Sipp, &q, &self.table, &Free, stop)
            {
                PathOutcome::Found { .. } => {
                    let path = &mut self.fresh[j];
                    path.clone_from(&self.planner.path);
                    trim_final_waits(path);
                    partial += self.objective.path_cost(path, p.goal(a));
                    self.table.insert(a, path);
                }
                PathOutcome::Stopped => {
                    outcome = Some(Step::Stopped);
                    break;
                }
                PathOutcome::NoPath | PathOutcome::Pruned | PathOutcome::NodeLimit => {
                    outcome = Some(Step::Kept);
                    break;
                }
            }
        }
        if outcome.is_none() && partial < old {
            self.accept(nb, log);
            return Step::Improved(old - partial);
        }
        for &a in nb {
            self.table.insert(a as usize, &self.paths[a as usize]);
        }
        outcome.unwrap_or(Step::Kept)
    }

    /// Makes `fresh[..nb.len()]` (already in the table) the paths of `nb`, logged or not.
    fn accept(&mut self, nb: &[u32], log: bool) {
        let mut change = Change {
            agents: nb.to_vec(),
            paths: Vec::with_capacity(nb.len()),
            old: Vec::with_capacity(nb.len()),
        };
        for (j, &a) in nb.iter().enumerate() {
            let path = std::mem::take(&mut self.fresh[j]);
            change.paths.push(path.clone());
            change.old.push(std::mem::take(&mut self.paths[a as usize]));
            self.set_path(a as usize, path);
        }
        if log {
            self.log.push(change);
        }
    }

    /// Takes back `change`, the last change made to this plan not yet taken back.
    pub fn undo(&mut self, change: &Change) {
        self.put(&change.agents, &change.old);
    }

    /// Makes `change` (made on this very plan by another worker) without checking it.
    pub fn redo(&mut self, change: &Change) {
        self.put(&change.agents, &change.paths);
    }

    fn put(&mut self, agents: &[u32], paths: &[Vec<Cell>]) {
        for &a in agents {
            self.table.remove(a as usize);
        }
        for (&a, path) in agents.iter().zip(paths) {
            self.table.insert(a as usize, path);
            self.set_path(a as usize, path.clone());
        }
    }

    /// Applies another worker's `change` to this plan when it still makes this plan
    /// cheaper: the change's paths that still fit are taken, in order, and its agents whose
    /// paths no longer fit are replanned (unlogged). Returns whether it was kept. In a dense
    /// plan a third of the paths of another thread's change collide with this thread's own
    /// recent changes (warehouse, 1000 agents), so a change of four agents would mostly be
    /// lost if it had to fit whole; replanning the few that collide costs a fraction of the
    /// search that found the change.
    pub fn replay(&mut self, change: &Change, stop: &mut StopCheck<'_>) -> bool {
        let (step, work) = self.measured(&change.agents, Some(&change.paths), stop);
        self.catch_up_work += work;
        let kept = matches!(step, Step::Improved(_));
        self.merged += u64::from(kept);
        kept
    }
}

/// Whether `path` (ending on `goal`, where the agent then rests) breaks no constraint of
/// `table`.
fn fits(table: &PathTable<'_>, path: &[Cell], goal: Cell) -> bool {
    path.last() == Some(&goal)
        && path
            .windows(2)
            .enumerate()
            .all(|(t, w)| table.allows(w[0], w[1], t as u32))
        && table.rest_from(goal) < path.len() as u32
}
