//! The seeded instance generators: the paper's set (random obstacles, random starts and
//! goals) and random scenarios on a given map at any size ([`random_scenario`]).
//!
//! The paper's set: grid sizes 10×10, 30×30, 50×50, 70×70 and 90×90; 1 to 10 agents; 120
//! instances for each of the 50 combinations (6000 in all; `per_cell` chooses how many). In
//! each instance `round(0.1 · width · height)` distinct cells, chosen uniformly at random, are
//! obstacles; then each agent gets a start and a goal drawn uniformly from the free cells,
//! redrawn until its start differs from all earlier starts, its goal from all earlier goals,
//! and its goal is reachable from its start. The separation is 0.8. Each solver runs on each
//! instance with a 5 s limit.
//!
//! An instance is a pure function of the master seed and its coordinates in
//! the set (grid size, number of agents, index), through [`crate::rng::rng_for`]. So the set
//! can be generated in any order, on any number of threads or machines, and every instance is
//! byte-identical everywhere; adding instances to a cell never changes the ones before.
//!
//! A random scenario on a map ([`random_scenario`], `marrt gen --map`) draws its starts and
//! goals from the map's largest connected component (the one of lowest label among equals,
//! as [`Grid::components`] numbers them): the starts a uniform random sequence of distinct
//! cells, the goals another, from two streams of the seed. A partial Fisher–Yates shuffle
//! draws the `k`-th cell the same whatever the number of agents, so the scenario of `n`
//! agents is the first `n` lines of the scenario of any larger number with the same seed —
//! "the first `k` agents of a scenario" is an instance, as with the Moving AI files. An agent
//! may get its start as its goal (probability one in the component's size).

use std::sync::Arc;

use rayon::prelude::*;

use crate::model::{Cell, DistanceTable, Grid, Instance};
use crate::rng::{Rng, below, rng_for};

/// The largest grid side generated: 4096 × 4096 is 16 M cells, about half a gigabyte of
/// tables; a larger size (a typo, usually) would exhaust memory instead.
pub const MAX_SIZE: u32 = 4096;

/// What to generate. [`SetSpec::paper`] is the paper's set.
#[derive(Clone, Debug, PartialEq)]
pub struct SetSpec {
    /// Square grid sides.
    pub sizes: Vec<u32>,
    /// Numbers of agents.
    pub agents: Vec<usize>,
    /// Instances per (size, agents) combination.
    pub per_cell: usize,
    /// The master seed.
    pub seed: u64,
    /// The share of cells that are obstacles (`round(fraction · width · height)` of them).
    pub obstacles: f64,
    /// The separation written into every instance.
    pub separation: f64,
}

impl SetSpec {
    /// The paper's set: sizes 10–90, 1–10 agents, `per_cell` instances each (120 in the
    /// paper), 10 % obstacles, separation 0.8.
    pub fn paper(per_cell: usize, seed: u64) -> SetSpec {
        SetSpec {
            sizes: vec![10, 30, 50, 70, 90],
            agents: (1..=10).collect(),
            per_cell,
            seed,
            obstacles: 0.1,
            separation: 0.8,
        }
    }

    /// Every instance's coordinates `(size, agents, index)`, in the set's canonical order.
    pub fn coordinates(&self) -> Vec<(u32, usize, usize)> {
        let mut out = Vec::new();
        for &s in &self.sizes {
            for &n in &self.agents {
                for i in 0..self.per_cell {
                    out.push((s, n, i));
                }
            }
        }
        out
    }

    /// Generates the whole set in canonical order, in parallel on the current rayon pool.
    pub fn generate(&self) -> Result<Vec<Instance>, GenerateError> {
        self.coordinates()
            .into_par_iter()
            .map(|(s, n, i)| paper_instance(s, n, i, self))
            .collect()
    }
}

/// Why an instance could not be generated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GenerateError {
    /// Parameters that cannot give an instance.
    #[error("{0}")]
    Impossible(String),
}

/// The name of the instance at these coordinates: `paper-30x30-n05-017`.
pub fn instance_name(size: u32, agents: usize, index: usize) -> String {
    format!("paper-{size}x{size}-n{agents:02}-{index:03}")
}

/// How many redraws of one agent's start and goal before giving up.
const MAX_DRAWS: usize = 100_000;

/// Generates the instance at `(size, agents, index)` of the set `spec`.
pub fn paper_instance(
    size: u32,
    agents: usize,
    index: usize,
    spec: &SetSpec,
) -> Result<Instance, GenerateError> {
    if size == 0 || size > MAX_SIZE {
        return Err(GenerateError::Impossible(format!(
            "grid size {size} is out of range 1..={MAX_SIZE}"
        )));
    }
    if !(0.0..1.0).contains(&spec.obstacles) {
        return Err(GenerateError::Impossible(format!(
            "obstacle share {} must be in [0, 1)",
            spec.obstacles
        )));
    }
    let name = instance_name(size, agents, index);
    let mut rng = rng_for(
        spec.seed,
        &[size as u64, size as u64, agents as u64, index as u64],
    );
    let len = size as usize * size as usize;
    let blocked_count = (spec.obstacles * len as f64).round() as usize;
    // Partial Fisher–Yates: the first `blocked_count` entries become a uniform random subset.
    let mut cells: Vec<u32> = (0..len as u32).collect();
    for k in 0..blocked_count {
        let j = k + below(&mut rng, (len - k) as u64) as usize;
        cells.swap(k, j);
    }
    let mut blocked = vec![false; len];
    for &c in &cells[..blocked_count] {
        blocked[c as usize] = true;
    }
    let grid = Arc::new(Grid::new(size, size, |x, y| {
        !blocked[(y * size + x) as usize]
    }));
    let component = grid.components();
    let free = grid.free_cells();
    if free.len() < agents {
        return Err(GenerateError::Impossible(format!(
            "{name}: {agents} agents but {} free cells",
            free.len()
        )));
    }
    let mut starts: Vec<Cell> = Vec::with_capacity(agents);
    let mut goals: Vec<Cell> = Vec::with_capacity(agents);
    for a in 0..agents {
        let (s, g) = draw_agent(&mut rng, free, &component, &starts, &goals).ok_or_else(|| {
            GenerateError::Impossible(format!("{name}: no start and goal found for agent {a}"))
        })?;
        starts.push(s);
        goals.push(g);
    }
    let agent_list = starts
        .into_iter()
        .zip(goals)
        .map(|(start, goal)| crate::model::Agent { start, goal })
        .collect();
    Instance::new(name.clone(), grid, agent_list, spec.separation)
        .map_err(|e| GenerateError::Impossible(format!("{name}: {e}")))
}

fn draw_agent(
    rng: &mut Rng,
    free: &[Cell],
    component: &[u32],
    starts: &[Cell],
    goals: &[Cell],
) -> Option<(Cell, Cell)> {
    for _ in 0..MAX_DRAWS {
        let s = free[below(rng, free.len() as u64) as usize];
        let g = free[below(rng, free.len() as u64) as usize];
        if !starts.contains(&s)
            && !goals.contains(&g)
            && component[s.index()] == component[g.index()]
        {
            return Some((s, g));
        }
    }
    None
}

/// One agent of a [`random_scenario`]: its start, its goal and the length of its shortest
/// 4-connected path between them (obstacles only, other agents ignored).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ScenarioAgent {
    /// Where it starts.
    pub start: Cell,
    /// Where it ends.
    pub goal: Cell,
    /// Moves on a shortest path from start to goal.
    pub optimal: u32,
}

/// The random streams of a scenario's starts and goals under its seed.
const SCENARIO_STARTS: u64 = 0x5ce5;
const SCENARIO_GOALS: u64 = 0x5ce6;

/// `agents` agents with distinct starts and distinct goals, all in the largest connected
/// component of `grid`, drawn from `seed` (see the module docs), each with its shortest path
/// length. Runs the length searches on the current rayon pool; the result does not depend on
/// its size.
pub fn random_scenario(
    grid: &Arc<Grid>,
    agents: usize,
    seed: u64,
) -> Result<Vec<ScenarioAgent>, GenerateError> {
    if agents == 0 {
        return Err(GenerateError::Impossible(
            "a scenario needs at least 1 agent".into(),
        ));
    }
    let component = largest_component(grid);
    if component.len() < agents {
        return Err(GenerateError::Impossible(format!(
            "{agents} agents but the map's largest connected component has only {} free cells \
             (distinct starts and distinct goals need one each)",
            component.len()
        )));
    }
    let starts = distinct_cells(&component, agents, rng_for(seed, &[SCENARIO_STARTS]));
    let goals = distinct_cells(&component, agents, rng_for(seed, &[SCENARIO_GOALS]));
    Ok(starts
        .into_par_iter()
        .zip(goals)
        .map(|(start, goal)| {
            // A whole table: on a 256×256 map a lazy one, tiled, takes twice as long.
            let optimal = DistanceTable::new(grid, goal).get(start);
            ScenarioAgent {
                start,
                goal,
                optimal,
            }
        })
        .collect())
}

/// The cells of the largest connected component, in cell order; of several as large, the
/// one of lowest label.
fn largest_component(grid: &Grid) -> Vec<Cell> {
    let label = grid.components();
    let mut size: Vec<usize> = Vec::new();
    for &c in grid.free_cells() {
        let l = label[c.index()] as usize;
        if size.len() <= l {
            size.resize(l + 1, 0);
        }
        size[l] += 1;
    }
    let Some(best) = (0..size.len()).max_by_key(|&l| (size[l], std::cmp::Reverse(l))) else {
        return Vec::new();
    };
    grid.free_cells()
        .iter()
        .copied()
        .filter(|c| label[c.index()] as usize == best)
        .collect()
}

/// The first `n` cells of a uniform random permutation of `cells` (partial Fisher–Yates:
/// the `k`-th draw does not depend on `n`).
fn distinct_cells(cells: &[Cell], n: usize, mut rng: Rng) -> Vec<Cell> {
    let mut cells = cells.to_vec();
    for k in 0..n {
        let j = k + below(&mut rng, (cells.len() - k) as u64) as usize;
        cells.swap(k, j);
    }
    cells.truncate(n);
    cells
}
