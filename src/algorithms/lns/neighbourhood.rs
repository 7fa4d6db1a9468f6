//! How LNS picks the agents to replan: three destroy heuristics of Li et al. (IJCAI 2021) and
//! the adaptive choice among them.
//!
//! - **random**: `size` agents drawn uniformly.
//! - **agent-based**: the agent most delayed beyond its distance (not chosen lately: a tabu
//!   list, emptied once every delayed agent is on it), and the agents that block its
//!   shortest path — those whose moves conflict with it walking that path from its start
//!   without waiting, or resting on its goal after it arrives; when these are too few, random
//!   walks in space-time from the chosen agents' cells add the agents they run into.
//! - **map-based**: the agents visiting an intersection cell (a cell of degree ≥ 3), and then
//!   those visiting the cells around it, breadth first, until there are `size`.
//!
//! Adaptive selection draws a heuristic with probability proportional to its weight; after
//! each iteration the weight of the one used moves towards the improvement it produced per
//! replanned agent (`w ← γ·Δ/|N| + (1−γ)·w`, with the paper's γ = 0.01), or decays by the
//! same factor when it produced none, so the heuristics that pay on this instance are drawn
//! more often.

use std::collections::VecDeque;

use crate::model::{Cell, Problem};
use crate::rng::{Rng, below, shuffle, unit_f64};
use crate::search::spacetime::{HardConstraints, PathTable};

/// Which destroy heuristic picks the neighbourhood (`neighbourhood=…`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Adaptive choice among the three below.
    Adaptive,
    /// Uniformly random agents.
    Random,
    /// A delayed agent and the agents blocking its shortest path.
    Agent,
    /// The agents around an intersection.
    Map,
}

crate::choice::choices!(Kind, "a neighbourhood", {
    Adaptive => "adaptive",
    Random => "random",
    Agent => "agent",
    Map => "map",
});

impl Kind {
    /// The heuristics adaptive selection chooses among (index = weight slot).
    const HEURISTICS: [Kind; 3] = [Kind::Random, Kind::Agent, Kind::Map];
}

/// The reaction factor γ of the adaptive weights (the paper's 0.01).
const REACTION: f64 = 0.01;

/// How many random-walk steps the agent-based heuristic takes, per wanted agent, before it
/// settles for a smaller neighbourhood.
const WALK_STEPS_PER_AGENT: usize = 16;

/// One worker's neighbourhood picker: the heuristic weights, the tabu list and the buffers.
pub struct Picker<'a> {
    problem: &'a Problem,
    kind: Kind,
    /// The size of the neighbourhood being built.
    size: usize,
    weights: [f64; 3],
    /// Cells of degree ≥ 3 (every free cell when the map has none).
    intersections: Vec<Cell>,
    tabu: Vec<bool>,
    part: (usize, usize),
    /// Membership of the neighbourhood being built.
    chosen: Vec<bool>,
    seen_cell: Vec<u32>,
    generation: u32,
    scratch: Vec<u32>,
    queue: VecDeque<Cell>,
    /// Neighbourhoods and improvements per heuristic (random, agent, map).
    pub used: [u64; 3],
    /// Iterations per heuristic that lowered the cost.
    pub improved: [u64; 3],
}

impl<'a> Picker<'a> {
    /// A picker of neighbourhoods by `kind` on `problem`, for thread `part.0` of `part.1`:
    /// its agent-based neighbourhoods centre on the agents whose index is `part.0` modulo
    /// `part.1`, so that threads do not all replan the same delayed agent.
    pub fn new(problem: &'a Problem, kind: Kind, part: (usize, usize)) -> Picker<'a> {
        let grid = problem.grid();
        let mut intersections: Vec<Cell> = grid
            .free_cells()
            .iter()
            .copied()
            .filter(|&c| grid.neighbors(c).count() >= 3)
            .collect();
        if intersections.is_empty() {
            intersections = grid.free_cells().to_vec();
        }
        Picker {
            problem,
            kind,
            size: 2,
            weights: [1.0; 3],
            intersections,
            tabu: vec![false; problem.num_agents()],
            part,
            chosen: vec![false; problem.num_agents()],
            seen_cell: vec![0; grid.len()],
            generation: 0,
            scratch: Vec::new(),
            queue: VecDeque::new(),
            used: [0; 3],
            improved: [0; 3],
        }
    }

    /// The heuristic of the next iteration (its weight slot).
    pub fn draw(&self, rng: &mut Rng) -> usize {
        match self.kind {
            Kind::Random => 0,
            Kind::Agent => 1,
            Kind::Map => 2,
            Kind::Adaptive => {
                let total: f64 = self.weights.iter().sum();
                let mut x = unit_f64(rng) * total;
                for (h, &w) in self.weights.iter().enumerate() {
                    if x < w {
                        return h;
                    }
                    x -= w;
                }
                2
            }
        }
    }

    /// Records that heuristic `h` replanned `agents` agents and lowered the cost by `gain`.
    pub fn feedback(&mut self, h: usize, agents: usize, gain: u64) {
        self.used[h] += 1;
        let w = &mut self.weights[h];
        if gain > 0 {
            self.improved[h] += 1;
            *w = REACTION * gain as f64 / agents.max(1) as f64 + (1.0 - REACTION) * *w;
        } else {
            *w *= 1.0 - REACTION;
        }
        // Keep the weights from underflowing together over a long run without improvement.
        let total: f64 = self.weights.iter().sum();
        if total < 1e-100 {
            self.weights = [1.0; 3];
        }
    }

    /// The current weights (random, agent, map).
    pub fn weights(&self) -> [f64; 3] {
        self.weights
    }

    /// Fills `out` with a neighbourhood of `size` agents by heuristic `h` for the plan in
    /// `paths` (with per-agent `delays`) whose paths are all in `table`.
    #[allow(clippy::too_many_arguments)]
    pub fn pick(
        &mut self,
        h: usize,
        size: usize,
        paths: &[Vec<Cell>],
        delays: &[u64],
        table: &PathTable<'_>,
        rng: &mut Rng,
        out: &mut Vec<u32>,
    ) {
        out.clear();
        self.size = size.min(self.problem.num_agents());
        self.chosen.iter_mut().for_each(|c| *c = false);
        match Kind::HEURISTICS[h] {
            Kind::Agent => self.agent_based(paths, delays, table, rng, out),
            Kind::Map => self.map_based(table, rng, out),
            _ => {}
        }
        // Too small a neighbourhood cannot improve anything: fill it at random.
        if out.len() < 2 {
            self.fill_random(rng, out);
        }
    }

    fn add(&mut self, agent: u32, out: &mut Vec<u32>) -> bool {
        if out.len() < self.size && !self.chosen[agent as usize] {
            self.chosen[agent as usize] = true;
            out.push(agent);
        }
        out.len() >= self.size
    }

    fn fill_random(&mut self, rng: &mut Rng, out: &mut Vec<u32>) {
        let n = self.chosen.len() as u64;
        while out.len() < self.size {
            let a = below(rng, n) as u32;
            self.add(a, out);
        }
    }

    /// The agents that `scratch` names, added in order until the neighbourhood is full.
    fn add_scratch(&mut self, out: &mut Vec<u32>) -> bool {
        let found = std::mem::take(&mut self.scratch);
        let mut full = out.len() >= self.size;
        for &b in &found {
            if full {
                break;
            }
            full = self.add(b, out);
        }
        self.scratch = found;
        self.scratch.clear();
        full
    }

    fn agent_based(
        &mut self,
        paths: &[Vec<Cell>],
        delays: &[u64],
        table: &PathTable<'_>,
        rng: &mut Rng,
        out: &mut Vec<u32>,
    ) {
        let (first, step) = self.part;
        let pick = |tabu: &[bool]| {
            (first..delays.len())
                .step_by(step)
                .filter(|&i| delays[i] > 0 && !tabu[i])
                .max_by_key(|&i| (delays[i], std::cmp::Reverse(i)))
        };
        let a = match pick(&self.tabu) {
            Some(a) => a,
            None => {
                self.tabu.iter_mut().for_each(|t| *t = false);
                match pick(&self.tabu) {
                    Some(a) => a,
                    None => return, // no agent is delayed: the plan is optimal
                }
            }
        };
        self.tabu[a] = true;
        self.add(a as u32, out);
        let problem = self.problem;
        let grid = problem.grid();
        let goal = problem.goal(a);
        // Who blocks its shortest path, walked without waiting from time 0 on.
        if let Some(sp) = problem.distance(a).shortest_path(grid, problem.start(a)) {
            for (t, w) in sp.windows(2).enumerate() {
                table.conflicting(w[0], w[1], t as u32, &mut self.scratch);
                self.scratch.retain(|&b| b as usize != a);
                if self.add_scratch(out) {
                    return;
                }
            }
            for t in sp.len() as u32 - 1..=table.horizon() {
                table.conflicting(goal, goal, t, &mut self.scratch);
                self.scratch.retain(|&b| b as usize != a);
                if self.add_scratch(out) {
                    return;
                }
            }
        }
        // Random walks in space-time from a chosen agent's cell at a random time.
        for _ in 0..WALK_STEPS_PER_AGENT * self.size {
            if out.len() >= self.size {
                return;
            }
            let from = out[below(rng, out.len() as u64) as usize] as usize;
            let path = &paths[from];
            let t0 = below(rng, path.len() as u64) as u32;
            let mut c = path[t0 as usize];
            for t in t0..t0 + self.size as u32 {
                let steps = grid.steps(c);
                let next = steps[below(rng, 5) as usize];
                let next = if next == Cell::NONE { c } else { next };
                table.conflicting(c, next, t, &mut self.scratch);
                self.scratch.retain(|&b| b as usize != from);
                if self.add_scratch(out) {
                    return;
                }
                c = next;
            }
        }
    }

    fn map_based(&mut self, table: &PathTable<'_>, rng: &mut Rng, out: &mut Vec<u32>) {
        let grid = self.problem.grid();
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.seen_cell.iter_mut().for_each(|s| *s = 0);
            self.generation = 1;
        }
        let v = self.intersections[below(rng, self.intersections.len() as u64) as usize];
        self.queue.clear();
        self.queue.push_back(v);
        self.seen_cell[v.index()] = self.generation;
        while let Some(c) = self.queue.pop_front() {
            table.visitors(c, &mut self.scratch);
            // A crowded cell gives a random subset, not always the earliest visitors.
            shuffle(&mut self.scratch, rng);
            if self.add_scratch(out) {
                return;
            }
            for n in grid.neighbors(c) {
                if self.seen_cell[n.index()] != self.generation {
                    self.seen_cell[n.index()] = self.generation;
                    self.queue.push_back(n);
                }
            }
        }
    }
}
