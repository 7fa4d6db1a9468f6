//! Lazy distance tables, plain or aimed at a cell, read exactly what a whole BFS computes,
//! in any order, from any number of threads, and a problem's tables grow only as far as they
//! are read.

use std::sync::Arc;

use marrt::rng::{below, rng_for};
use marrt::{Agent, Cell, DistanceTable, Grid, Instance, Problem};

/// A `w`×`h` grid with about `percent` % of its cells blocked, from `seed`.
fn random_grid(w: u32, h: u32, percent: u64, seed: u64) -> Grid {
    let mut rng = rng_for(seed, &[u64::from(w), u64::from(h)]);
    let blocked: Vec<bool> = (0..w * h).map(|_| below(&mut rng, 100) < percent).collect();
    Grid::new(w, h, |x, y| !blocked[(y * w + x) as usize])
}

/// Every cell of `grid` (blocked ones too) in a random order, each several times.
fn query_order(grid: &Grid, seed: u64) -> Vec<Cell> {
    let mut rng = rng_for(seed, &[7]);
    (0..3 * grid.len())
        .map(|_| Cell(below(&mut rng, grid.len() as u64) as u32))
        .collect()
}

#[test]
fn lazy_reads_agree_with_a_whole_bfs_on_random_grids_in_random_orders() {
    // The last three are large enough for tiles, one of them not a multiple of the tile.
    for seed in 0..43 {
        let (w, h) = match seed {
            40 => (256, 128),
            41 => (181, 203),
            42 => (1, 40_000),
            _ => (1 + seed as u32 % 23, 1 + (seed as u32 * 7) % 19),
        };
        let grid = Arc::new(random_grid(w, h, seed % 45, seed));
        let Some(&target) = grid
            .free_cells()
            .get(seed as usize % grid.free_cells().len().max(1))
        else {
            continue;
        };
        let whole = DistanceTable::new(&grid, target);
        // Aimed nowhere, at a free cell, at a blocked one.
        let free = grid.free_cells();
        let blocked = (0..grid.len() as u32).map(Cell).find(|&c| !grid.is_free(c));
        let aims = [
            Some(Cell::NONE),
            Some(free[(seed as usize * 7919) % free.len()]),
            blocked,
        ];
        for toward in aims.into_iter().flatten() {
            let lazy = DistanceTable::lazy_toward(Arc::clone(&grid), target, toward);
            // The aim first, as the lower bound reads it, then anywhere.
            if toward != Cell::NONE {
                assert_eq!(lazy.get(toward), whole.get(toward), "seed {seed}");
            }
            for c in query_order(&grid, seed) {
                assert_eq!(
                    lazy.get(c),
                    whole.get(c),
                    "seed {seed}, {toward:?}, cell {c:?}"
                );
                assert_eq!(lazy.reaches(c), whole.reaches(c));
            }
            assert_eq!(lazy, whole, "seed {seed}, {toward:?}");
        }
    }
}

#[test]
fn aimed_tables_read_near_their_aim_agree_with_a_whole_bfs() {
    // Reads around the aim and along the way to the target, as PIBT makes them, where an
    // aimed search has stored the fewest cells: each read is exact when it is made.
    for seed in 0..30 {
        let grid = Arc::new(random_grid(40 + seed as u32, 30, seed % 35, seed));
        let free = grid.free_cells();
        let target = free[(seed as usize * 31) % free.len()];
        let toward = free[(seed as usize * 7919 + 5) % free.len()];
        let whole = DistanceTable::new(&grid, target);
        let lazy = DistanceTable::lazy_toward(Arc::clone(&grid), target, toward);
        let mut at = toward;
        for _ in 0..200 {
            for n in grid.steps(at).iter().filter(|&&n| n != Cell::NONE) {
                assert_eq!(lazy.get(*n), whole.get(*n), "seed {seed}, cell {n:?}");
            }
            // Downhill when reachable, else anywhere next door.
            at = grid
                .neighbors(at)
                .min_by_key(|&n| (lazy.get(n), n.0 % 3))
                .unwrap_or(at);
        }
    }
}

#[test]
fn a_problem_s_lower_bound_grows_its_tables_along_the_way_not_around_the_goal() {
    // An empty 256×256 map, the goal near one corner, the start near the other: a BFS from
    // the goal to the start reaches nearly every tile; a search aimed at the start stores
    // little more than one way there.
    let grid = Arc::new(Grid::new(256, 256, |_, _| true));
    let c = |x, y| grid.cell_at(x, y).unwrap();
    let agents = vec![Agent {
        start: c(250, 240),
        goal: c(5, 9),
    }];
    let p = Problem::new(Instance::new("open", Arc::clone(&grid), agents, 0.5).unwrap());
    assert_eq!(p.lower_bound(), Some(245 + 231));
    let whole = DistanceTable::new(&grid, c(5, 9));
    let t = p.distance(0);
    assert!(
        t.bytes() * 8 < whole.bytes(),
        "{} of {} bytes",
        t.bytes(),
        whole.bytes()
    );
    assert_eq!(t, &whole);
}

#[test]
fn a_lazy_table_shared_by_threads_reads_the_same_as_a_whole_bfs() {
    for seed in 0..6 {
        // The last two are large enough for tiles.
        let (w, h) = if seed < 4 { (64, 48) } else { (200, 180) };
        let grid = Arc::new(random_grid(w, h, 20, seed));
        let target = grid.free_cells()[grid.free_cells().len() / 2];
        let whole = DistanceTable::new(&grid, target);
        let toward = if seed % 2 == 0 {
            Cell::NONE
        } else {
            grid.free_cells()[seed as usize]
        };
        let lazy = DistanceTable::lazy_toward(Arc::clone(&grid), target, toward);
        std::thread::scope(|s| {
            for t in 0..4 {
                let (grid, whole, lazy) = (&grid, &whole, &lazy);
                s.spawn(move || {
                    for c in query_order(grid, seed * 10 + t) {
                        assert_eq!(lazy.get(c), whole.get(c), "thread {t}, cell {c:?}");
                    }
                });
            }
        });
        assert_eq!(lazy, whole);
    }
}

#[test]
fn a_problem_grows_its_tables_only_as_far_as_the_reads_go() {
    // One agent on a 1×100 corridor, start at x = 10, goal at x = 0: the lower bound needs
    // the BFS to reach x = 10 only.
    let grid = Arc::new(Grid::new(100, 1, |_, _| true));
    let c = |x| grid.cell_at(x, 0).unwrap();
    let agents = vec![Agent {
        start: c(10),
        goal: c(0),
    }];
    let p = Problem::new(Instance::new("corridor", Arc::clone(&grid), agents, 0.5).unwrap());
    assert!(!p.has_distance(0));
    assert_eq!(p.lower_bound(), Some(10));
    let t = p.distance(0);
    assert!(p.has_distance(0) && !t.is_complete());
    assert_eq!(t.get(c(99)), 99);
    t.complete();
    assert!(t.is_complete());
    assert_eq!(t.get(c(55)), 55);
}
