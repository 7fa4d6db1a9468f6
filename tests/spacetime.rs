//! The space-time planner, in A* and in SIPP mode, against an independent time-expanded
//! Dijkstra written here from the definitions: random small grids with obstacles, random
//! reserved paths (arbitrary walks, which may cross each other), separations 0.5, 0.8 and 1.0,
//! both objectives and random "finish no earlier than" times.

mod common;

use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use common::too_close;
use marrt::model::separation::min_distance_sq;
use marrt::search::spacetime::{
    Free, HardConstraints, Mode, PathOutcome, PathPlanner, PathQuery, PathTable, SoftConstraints,
};
use marrt::solver::StopCheck;
use marrt::{Cell, Grid, Instance, Move, Objective, Problem, Settings, SolveContext};

/// splitmix64: the test's own random numbers.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
}

fn xy(g: &Grid, c: Cell) -> (f64, f64) {
    let (x, y) = g.xy(c);
    (x as f64, y as f64)
}

fn at(p: &[Cell], t: usize) -> Cell {
    p[t.min(p.len() - 1)]
}

/// One random task.
struct Case {
    problem: Problem,
    reserved: Vec<Vec<Cell>>,
    finish_min: u32,
    objective: Objective,
}

impl Case {
    fn moving_conflicts(&self, from: Cell, to: Cell, t: usize) -> bool {
        let g = self.problem.grid();
        let sep = self.problem.instance().separation();
        self.reserved
            .iter()
            .any(|p| too_close(g, from, to, at(p, t), at(p, t + 1), sep))
    }

    /// The optimal cost by Dijkstra over (cell, time), time up to a bound past which waiting
    /// can no longer help: every reserved agent rests and `finish_min` is behind.
    fn reference(&self) -> Option<u32> {
        let g = self.problem.grid();
        let start = self.problem.start(0);
        let goal = self.problem.goal(0);
        let horizon = self.reserved.iter().map(|p| p.len() - 1).max().unwrap_or(0);
        let limit = horizon.max(self.finish_min as usize) + g.len() + 2;
        let step = |from: Cell, to: Cell| match self.objective {
            Objective::Cost => u32::from(!(from == goal && to == goal)),
            Objective::Soc => 1,
        };
        let mut best: HashMap<(Cell, usize), u32> = HashMap::new();
        let mut heap = BinaryHeap::new();
        best.insert((start, 0), 0);
        heap.push(Reverse((0u32, start.0, 0usize)));
        while let Some(Reverse((c, cell, t))) = heap.pop() {
            let cell = Cell(cell);
            if best[&(cell, t)] < c {
                continue;
            }
            if cell == goal
                && t >= self.finish_min as usize
                && (t..=horizon.max(t)).all(|u| !self.moving_conflicts(goal, goal, u))
            {
                return Some(c);
            }
            if t == limit {
                continue;
            }
            for m in Move::ALL {
                let Some(to) = g.step(cell, m) else { continue };
                if self.moving_conflicts(cell, to, t) {
                    continue;
                }
                let nc = c + step(cell, to);
                if best.get(&(to, t + 1)).is_none_or(|&b| nc < b) {
                    best.insert((to, t + 1), nc);
                    heap.push(Reverse((nc, to.0, t + 1)));
                }
            }
        }
        None
    }

    /// Checks a returned path from the definitions: a walk of primitives on free cells from
    /// the start, ending on the goal no earlier than `finish_min`, resting there for ever,
    /// conflicting with no reserved move, of the cost claimed.
    fn check_path(&self, path: &[Cell], cost: u32, what: &str) {
        let g = self.problem.grid();
        let sep = self.problem.instance().separation();
        let goal = self.problem.goal(0);
        assert_eq!(path[0], self.problem.start(0), "{what}");
        assert_eq!(*path.last().unwrap(), goal, "{what}");
        assert!(path.len() > self.finish_min as usize, "{what}");
        for w in path.windows(2) {
            assert!(
                g.is_free(w[1]) && g.move_between(w[0], w[1]).is_some(),
                "{what}"
            );
        }
        let horizon = self.reserved.iter().map(|p| p.len()).max().unwrap_or(0);
        for t in 0..path.len().max(horizon) + 1 {
            let (a0, a1) = (at(path, t), at(path, t + 1));
            for p in &self.reserved {
                let (b0, b1) = (at(p, t), at(p, t + 1));
                let d2 = min_distance_sq(
                    xy(g, a0).into(),
                    xy(g, a1).into(),
                    xy(g, b0).into(),
                    xy(g, b1).into(),
                );
                assert!(d2 > sep * sep, "{what}: conflict at step {t}");
            }
        }
        let expected = match self.objective {
            Objective::Cost => self.objective.path_cost(path, goal),
            Objective::Soc => path.len() as u64 - 1,
        };
        assert_eq!(u64::from(cost), expected, "{what}: claimed cost");
    }
}

fn random_case(rng: &mut Rng, sep: f64, objective: Objective) -> Option<Case> {
    let w = 4 + rng.below(5) as u32;
    let h = 4 + rng.below(5) as u32;
    let density = rng.below(25);
    let cells: Vec<bool> = (0..w * h).map(|_| rng.below(100) >= density).collect();
    let grid = Arc::new(Grid::new(w, h, |x, y| cells[(y * w + x) as usize]));
    let free = grid.free_cells().to_vec();
    if free.len() < 2 {
        return None;
    }
    let pick = |rng: &mut Rng| free[rng.below(free.len() as u64) as usize];
    let (s, t) = (pick(rng), pick(rng));
    let coords = |c: Cell| {
        let (x, y) = grid.xy(c);
        [x as i64, y as i64]
    };
    let inst = Instance::from_coords("case", grid.clone(), &[(coords(s), coords(t))], sep).ok()?;
    let problem = Problem::new(inst);
    if problem.is_trivially_infeasible() {
        return None;
    }
    let reserved = (0..rng.below(7))
        .map(|_| {
            let mut p = vec![pick(rng)];
            for _ in 0..rng.below(14) {
                let here = *p.last().unwrap();
                let m = Move::ALL[rng.below(5) as usize];
                p.push(grid.step(here, m).unwrap_or(here));
            }
            p
        })
        .collect();
    let finish_min = if rng.below(3) == 0 {
        rng.below(12) as u32
    } else {
        0
    };
    Some(Case {
        problem,
        reserved,
        finish_min,
        objective,
    })
}

fn plan(case: &Case, mode: Mode) -> (PathOutcome, Vec<Cell>) {
    let p = &case.problem;
    let mut table = PathTable::new(p.grid(), p.rule());
    for (k, path) in case.reserved.iter().enumerate() {
        table.insert(k, path);
    }
    let q = PathQuery {
        grid: p.grid(),
        rule: p.rule(),
        dist: p.distance(0),
        start: p.start(0),
        goal: p.goal(0),
        objective: case.objective,
        finish_min: case.finish_min,
        bound: u32::MAX,
        max_nodes: usize::MAX,
    };
    let ctx = SolveContext::new(p, &Settings::default(), Arc::new(AtomicBool::new(false)));
    let mut stop = StopCheck::new(&ctx, None);
    let mut planner = PathPlanner::new();
    let out = planner.search(mode, &q, &table, &Free, &mut stop);
    (out, planner.path.clone())
}

#[test]
fn both_modes_match_time_expanded_dijkstra() {
    let mut rng = Rng(11);
    let (mut found, mut none, mut detours) = (0, 0, 0);
    for sep in [0.5, 0.8, 1.0] {
        for objective in Objective::ALL {
            let mut cases = 0;
            while cases < 150 {
                let Some(case) = random_case(&mut rng, sep, objective) else {
                    continue;
                };
                cases += 1;
                let expected = case.reference();
                for mode in [Mode::AStar, Mode::Sipp] {
                    let what = format!(
                        "{mode} sep {sep} {objective} finish_min {} reserved {:?}",
                        case.finish_min, case.reserved
                    );
                    match plan(&case, mode) {
                        (PathOutcome::Found { cost, .. }, path) => {
                            assert_eq!(Some(cost), expected, "{what}: path {path:?}");
                            case.check_path(&path, cost, &what);
                            found += 1;
                            let d = case.problem.distance(0).get(case.problem.start(0));
                            detours += usize::from(cost > d);
                        }
                        (PathOutcome::NoPath, _) => {
                            assert_eq!(expected, None, "{what}");
                            none += 1;
                        }
                        (other, _) => panic!("{what}: {other:?}"),
                    }
                }
            }
        }
    }
    eprintln!("{found} paths ({detours} detours), {none} proved impossible");
    // The random cases exercise every outcome: detours around reservations and no path.
    assert!(
        found >= 1000 && detours >= 200 && none >= 30,
        "{found} {detours} {none}"
    );
}

#[test]
fn a_bound_prunes_and_a_node_cap_stops() {
    let mut rng = Rng(5);
    let mut checked = 0;
    while checked < 40 {
        let Some(case) = random_case(&mut rng, 0.8, Objective::Cost) else {
            continue;
        };
        let Some(opt) = case.reference() else {
            continue;
        };
        checked += 1;
        let p = &case.problem;
        let table = {
            let mut t = PathTable::new(p.grid(), p.rule());
            for (k, path) in case.reserved.iter().enumerate() {
                t.insert(k, path);
            }
            t
        };
        for mode in [Mode::AStar, Mode::Sipp] {
            let q = PathQuery {
                grid: p.grid(),
                rule: p.rule(),
                dist: p.distance(0),
                start: p.start(0),
                goal: p.goal(0),
                objective: case.objective,
                finish_min: case.finish_min,
                bound: opt,
                max_nodes: usize::MAX,
            };
            let ctx = SolveContext::new(p, &Settings::default(), Arc::new(AtomicBool::new(false)));
            let mut stop = StopCheck::new(&ctx, None);
            let mut planner = PathPlanner::new();
            // Only paths cheaper than the optimum are wanted: there are none.
            assert_eq!(
                planner.search(mode, &q, &table, &Free, &mut stop),
                PathOutcome::Pruned,
                "{mode}"
            );
            let q = PathQuery {
                bound: opt + 1,
                ..q
            };
            assert_eq!(
                planner.search(mode, &q, &table, &Free, &mut stop),
                PathOutcome::Found {
                    cost: opt,
                    conflicts: 0
                },
                "{mode}"
            );
            if opt >= 2 {
                let q = PathQuery { max_nodes: 1, ..q };
                assert_eq!(
                    planner.search(mode, &q, &table, &Free, &mut stop),
                    PathOutcome::NodeLimit,
                    "{mode}"
                );
            }
        }
    }
}

/// The reservation table's answers — is a move allowed (also by the shorter check between two
/// stays free of others), how many agents does it meet, which waits are unsafe — against the
/// rule applied to every reserved path, with enough paths
/// that the table's per-cell timelines (not its few-agents scan) answer, at separations on
/// both sides of √½ and of 1.
#[test]
fn path_table_answers_match_the_rule_on_every_path() {
    let mut rng = Rng(5);
    let (mut blocked, mut dead_cells) = (0, 0);
    let (mut between, mut between_blocked) = (0, 0);
    for sep in [0.5, 0.6, 0.75, 0.8, 1.0, 1.5] {
        for _ in 0..12 {
            let w = 4 + rng.below(4) as u32;
            let h = 4 + rng.below(4) as u32;
            let grid = Grid::new(w, h, |_, _| rng.below(100) >= 15);
            let free = grid.free_cells().to_vec();
            if free.len() < 4 {
                continue;
            }
            let rule = marrt::model::SeparationRule::new(sep);
            let mut table = PathTable::new(&grid, &rule);
            let reserved: Vec<Vec<Cell>> = (0..9 + rng.below(10))
                .map(|_| {
                    let mut p = vec![free[rng.below(free.len() as u64) as usize]];
                    for _ in 0..rng.below(12) {
                        let here = *p.last().unwrap();
                        let m = Move::ALL[rng.below(5) as usize];
                        p.push(grid.step(here, m).unwrap_or(here));
                    }
                    p
                })
                .collect();
            for (k, p) in reserved.iter().enumerate() {
                table.insert(k, p);
            }
            let horizon = reserved.iter().map(|p| p.len() as u32 - 1).max().unwrap();
            let meets = |from: Cell, to: Cell, t: u32| {
                let t = t as usize;
                reserved
                    .iter()
                    .filter(|p| too_close(&grid, from, to, at(p, t), at(p, t + 1), sep))
                    .count() as u32
            };
            for &from in &free {
                for m in Move::ALL {
                    let Some(to) = grid.step(from, m) else {
                        continue;
                    };
                    for t in 0..horizon + 2 {
                        let n = meets(from, to, t);
                        let what = format!("sep {sep} {from:?}->{to:?} at {t}: {reserved:?}");
                        assert_eq!(
                            HardConstraints::allows(&table, from, to, t),
                            n == 0,
                            "{what}"
                        );
                        assert_eq!(SoftConstraints::count(&table, from, to, t), n, "{what}");
                        blocked += usize::from(n > 0);
                        // Between two stays free of others (what SIPP asks about) the
                        // shorter check gives the same answer.
                        let on = |c: Cell, t: u32| reserved.iter().any(|p| at(p, t as usize) == c);
                        if from != to && !on(from, t) && !on(to, t + 1) {
                            assert_eq!(
                                table.allows_between_safe(from, to, t),
                                n == 0,
                                "between safe stays: {what}"
                            );
                            between += 1;
                            between_blocked += usize::from(n > 0);
                        }
                    }
                }
                let mut waits = Vec::new();
                let dead = table.unsafe_waits(from, &mut waits);
                let what = format!("sep {sep} waits on {from:?}: {reserved:?}");
                for t in 0..horizon.min(dead) {
                    assert_eq!(
                        waits.contains(&t),
                        meets(from, from, t) > 0,
                        "{what} at {t}"
                    );
                }
                assert_eq!(dead == u32::MAX, meets(from, from, horizon) == 0, "{what}");
                if dead != u32::MAX {
                    dead_cells += 1;
                    assert!(
                        (dead..horizon + 2).all(|t| meets(from, from, t) > 0),
                        "{what}"
                    );
                }
            }
        }
    }
    assert!(blocked > 1000 && dead_cells > 50, "{blocked} {dead_cells}");
    assert!(
        between > 1000 && between_blocked > 100,
        "{between} {between_blocked}"
    );
}
