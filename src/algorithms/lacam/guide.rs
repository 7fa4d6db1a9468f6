//! Guide paths for PIBT: one path per agent, chosen so that the agents' paths share as few
//! places and times as they can — space-utilisation optimisation (Han & Yu, ICRA 2022), the
//! guidance lacam3 gives its PIBT.
//!
//! PIBT alone sends every agent down its own shortest path, so in a warehouse or a maze a
//! thousand agents pour into the same few corridors and spend most of the plan waiting in
//! them. A guide path may be up to `margin` steps longer than the shortest and is chosen,
//! among those, to conflict least with the other agents' guide paths: agents are planned one
//! at a time in a random order, each by a search over cells ordered by conflicts first, then
//! by length, against a [`PathTable`] of everyone else's current guide path under the
//! separation rule PIBT runs under (its soft counts, the conflict-avoidance counts CBS uses).
//! Passes repeat, in fresh orders, while they lower the total of those counts (the first
//! pass plans each agent against only those before it, so a second always follows), within
//! half the time left when the search starts, as lacam3 gives it; with an iteration cap the
//! run must be a function of its settings, so there the passes end only by converging. PIBT
//! then prefers, from a cell on an agent's guide path, the next cell along it over the
//! nearest cell to the goal (see `pibt`); an agent pushed off its guide heads for the goal
//! again.
//!
//! A guide only orders PIBT's candidates, so it changes no proof: LaCAM with guide paths is
//! as complete as without. The search is over cells, not times (a cell is closed the first
//! time it is reached; its time is the number of steps to it), which keeps a guide path no
//! longer than a search of the map, and makes a pass over a thousand agents a fraction of a
//! second.
//!
//! The unit tests check that every guide leads to its goal within the margin, and that a
//! margin lets two crossing agents' guides avoid each other.

use crate::model::{Cell, DistanceTable, Problem, SeparationRule};
use crate::rng::{Rng, shuffle};
use crate::search::spacetime::PathTable;
use crate::search::spacetime::cells::CellSearch;
use crate::solver::StopCheck;

/// Every agent's guide path, as "from this cell, go to that one".
pub(super) struct Guide {
    /// Per agent, its path's `(cell, next cell)` steps sorted by cell (a path visits a cell
    /// once), in `steps[start[i]..start[i + 1]]`.
    steps: Vec<(Cell, Cell)>,
    start: Vec<u32>,
}

/// What building the guide paths did.
pub(super) struct GuideReport {
    /// Complete passes over the agents.
    pub passes: u32,
    /// The summed conflict counts of the last complete pass (each agent's against the paths
    /// of the others at the time it was planned).
    pub conflicts: u64,
    /// Whether the time budget or the run's stop ended the passes.
    pub cut_short: bool,
}

impl Guide {
    /// The cell after `at` on agent `i`'s guide path, or [`Cell::NONE`] when `at` is not on
    /// it (or is its end).
    #[inline]
    pub fn next(&self, i: usize, at: Cell) -> Cell {
        let steps = &self.steps[self.start[i] as usize..self.start[i + 1] as usize];
        match steps.binary_search_by_key(&at, |&(c, _)| c) {
            Ok(k) => steps[k].1,
            Err(_) => Cell::NONE,
        }
    }

    /// Guide paths of `problem`'s agents down `dist`, each at most `margin` steps longer
    /// than its shortest path, with conflicts counted under `rule`. Passes stop when they no
    /// longer lower the conflicts or when `stop` says so (its own deadline, when the guide
    /// has only part of the run's time: see [`StopCheck::until`]); an agent not yet planned
    /// by then has no guide path.
    pub fn build(
        problem: &Problem,
        rule: &SeparationRule,
        dist: &[&DistanceTable],
        margin: u32,
        rng: &mut Rng,
        stop: &mut StopCheck<'_>,
    ) -> (Guide, GuideReport) {
        let (grid, n) = (problem.grid(), problem.num_agents());
        let mut table = PathTable::new(grid, rule);
        let mut search = CellSearch::new(grid.len());
        let mut paths: Vec<Vec<Cell>> = vec![Vec::new(); n];
        let mut order: Vec<usize> = (0..n).collect();
        let mut report = GuideReport {
            passes: 0,
            conflicts: 0,
            cut_short: false,
        };
        let mut previous = u64::MAX;
        'passes: loop {
            shuffle(&mut order, rng);
            let mut total = 0u64;
            for &i in &order {
                let (start, goal) = (problem.start(i), problem.goal(i));
                if stop.now() {
                    report.cut_short = true;
                    break 'passes;
                }
                if !dist[i].reaches(start) {
                    continue;
                }
                // Counted against the others only.
                table.remove(i);
                let shortest = dist[i].get(start);
                // A cell is closed by its first, least conflicting, arrival, which may come
                // too late to reach the goal within the bound; then the path is one of the
                // shortest, where every arrival is on time. Stopped, the agent keeps its
                // earlier path.
                let mut within =
                    |bound| search.run(grid, dist[i], start, goal, bound, &table, stop);
                let found = within(shortest.saturating_add(margin)).or_else(|| within(shortest));
                if let Some(conflicts) = found {
                    paths[i].clear();
                    paths[i].extend_from_slice(search.path());
                    total += u64::from(conflicts);
                }
                if !paths[i].is_empty() {
                    table.insert(i, &paths[i]);
                }
                if stop.stopped() {
                    report.cut_short = true;
                    break 'passes;
                }
            }
            report.passes += 1;
            report.conflicts = total;
            // The first pass plans each agent against only those before it: its total says
            // little, so a second pass always follows.
            if total == 0 || (report.passes >= 2 && total >= previous) {
                break;
            }
            if report.passes >= 2 {
                previous = total;
            }
        }
        let mut steps = Vec::with_capacity(paths.iter().map(Vec::len).sum());
        let mut start = Vec::with_capacity(n + 1);
        start.push(0);
        for path in &paths {
            let from = steps.len();
            steps.extend(path.windows(2).map(|w| (w[0], w[1])));
            steps[from..].sort_unstable_by_key(|&(c, _)| c);
            start.push(steps.len() as u32);
        }
        (Guide { steps, start }, report)
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;
    use std::sync::atomic::AtomicBool;

    use super::*;
    use crate::model::{Grid, Instance};
    use crate::rng::{below, rng_for};
    use crate::solver::{Settings, SolveContext};

    fn build(p: &Problem, margin: u32, seed: u64) -> (Guide, GuideReport) {
        let ctx = SolveContext::new(p, &Settings::default(), Arc::new(AtomicBool::new(false)));
        let mut stop = StopCheck::new(&ctx, None);
        let dist = p.distances();
        let mut rng = rng_for(seed, &[0x9d]);
        Guide::build(p, p.rule(), &dist, margin, &mut rng, &mut stop)
    }

    /// Forty agents on a 16 × 16 grid with random pillars (on cells of even coordinates, so
    /// the free cells stay connected): from its start, an agent following
    /// its guide reaches its goal by unit moves in at most its distance plus the margin
    /// (exactly its distance with a margin of 0).
    #[test]
    fn every_guide_path_leads_to_its_goal_within_the_margin() {
        let mut rng = rng_for(7, &[1]);
        let walls: Vec<bool> = (0..256).map(|_| below(&mut rng, 2) == 0).collect();
        let grid = Arc::new(Grid::new(16, 16, |x, y| {
            x % 2 == 1 || y % 2 == 1 || !walls[(y * 16 + x) as usize]
        }));
        let free = grid.free_cells().to_vec();
        let mut cells: Vec<usize> = (0..free.len()).collect();
        shuffle(&mut cells, &mut rng);
        let xy = |k: usize| {
            let (x, y) = grid.xy(free[cells[k]]);
            [i64::from(x), i64::from(y)]
        };
        let agents: Vec<_> = (0..40).map(|k| (xy(k), xy(40 + k))).collect();
        let p = Problem::new(Instance::from_coords("pillars", grid.clone(), &agents, 0.5).unwrap());
        for margin in [0, 3, 10] {
            let (guide, report) = build(&p, margin, 1);
            assert!(report.passes >= 1 && !report.cut_short);
            for i in 0..40 {
                let (start, goal) = (p.instance().starts()[i], p.instance().goals()[i]);
                let d = p.distance(i).get(start);
                let (mut c, mut steps) = (start, 0);
                while c != goal {
                    let next = guide.next(i, c);
                    assert!(
                        next != Cell::NONE && grid.steps(c)[1..].contains(&next),
                        "agent {i} at {c:?}, margin {margin}"
                    );
                    c = next;
                    steps += 1;
                    assert!(steps <= d + margin, "agent {i}, margin {margin}");
                }
                if margin == 0 {
                    assert_eq!(steps, d, "agent {i}");
                }
                assert_eq!(guide.next(i, goal), Cell::NONE);
            }
        }
    }

    /// Two agents crossing a 7 × 3 grid along its middle row in opposite directions: their
    /// only shortest paths meet head on; two steps of margin let one guide path step aside,
    /// and then the two share no cell at any time.
    #[test]
    fn a_margin_lets_guide_paths_avoid_each_other() {
        let grid = Arc::new(Grid::new(7, 3, |_, _| true));
        let agents = [([0, 1], [6, 1]), ([6, 1], [0, 1])];
        let p = Problem::new(Instance::from_coords("cross", grid, &agents, 0.5).unwrap());
        let (_, tight) = build(&p, 0, 1);
        assert!(tight.conflicts > 0);
        for seed in 1..=4 {
            let (guide, roomy) = build(&p, 2, seed);
            assert_eq!(roomy.conflicts, 0, "seed {seed}");
            // Walk both paths in step and check they never share or swap cells.
            let (mut a, mut b) = (p.instance().starts()[0], p.instance().starts()[1]);
            let goals = p.instance().goals();
            while a != goals[0] || b != goals[1] {
                let na = if a == goals[0] { a } else { guide.next(0, a) };
                let nb = if b == goals[1] { b } else { guide.next(1, b) };
                assert!(na != nb && !(na == b && nb == a), "seed {seed}");
                (a, b) = (na, nb);
            }
        }
    }
}
