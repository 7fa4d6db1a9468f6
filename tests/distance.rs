//! Lazy distance tables read exactly what a whole BFS computes, in any order, from any
//! number of threads, and a problem's tables grow only as far as they are read.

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
        let lazy = DistanceTable::lazy(Arc::clone(&grid), target);
        for c in query_order(&grid, seed) {
            assert_eq!(lazy.get(c), whole.get(c), "seed {seed}, cell {c:?}");
            assert_eq!(lazy.reaches(c), whole.reaches(c));
        }
        assert_eq!(lazy, whole, "seed {seed}");
    }
}

#[test]
fn a_lazy_table_shared_by_threads_reads_the_same_as_a_whole_bfs() {
    for seed in 0..6 {
        // The last two are large enough for tiles.
        let (w, h) = if seed < 4 { (64, 48) } else { (200, 180) };
        let grid = Arc::new(random_grid(w, h, 20, seed));
        let target = grid.free_cells()[grid.free_cells().len() / 2];
        let whole = DistanceTable::new(&grid, target);
        let lazy = DistanceTable::lazy(Arc::clone(&grid), target);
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
