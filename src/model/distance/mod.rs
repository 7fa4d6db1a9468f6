//! Single-agent shortest-path distances: the heuristic and the lower bound of every solver.
//!
//! With static obstacles, the distance from any cell to an agent's goal on the free grid
//! (other agents ignored) never changes, so it is one breadth-first search from the goal into
//! a flat array indexed by cell id, and every solver reads it: A*'s heuristic, the greedy
//! extensions of MA-RRT*, PIBT's preference order, and the lower bound (see
//! [the costs](crate::model#costs)).
//!
//! At a thousand agents on a large map, whole tables cost more than the searches need: a
//! search near the goals reads only the cells a few steps around the agents. So a table made
//! by [`DistanceTable::lazy`] keeps its BFS frontier and resumes it only when a cell not yet
//! reached is read, stopping as soon as that cell has its distance (BFS assigns a cell its
//! final distance the moment it is discovered). A problem's tables are aimed at their agent's
//! start ([`DistanceTable::lazy_toward`]): the first reads (the lower bound, PIBT's first
//! steps) are there, and an A* from the goal towards the start, resumed on later reads
//! (Silver's reverse resumable A*), reaches the start after about a tenth of the cells a BFS
//! expands on the large Moving AI maps. The array holds atomics so that a table
//! shared by every thread is read with plain loads; the frontier sits behind a mutex that
//! only a read of an unreached cell takes. On maps of [`TILED_FROM_CELLS`] cells and more, a
//! lazy table's array is cut into 16×16 tiles of the map, each allocated when the BFS first
//! reaches it: a BFS grown only to its agent's start leaves most tiles of a large map
//! unallocated. Values are stored in the narrowest integer that
//! can hold every distance of the grid (`u16` while the free cells number at most 65 535,
//! with `u16::MAX` kept as the "not reached" marker), which halves the memory of a thousand
//! tables on a 256×256 map.

mod store;

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering::*};

use parking_lot::Mutex;

use super::grid::{Cell, Grid};
pub use store::TILED_FROM_CELLS;
use store::{Cells, Store};

/// Where a lazy table's search stopped: the cells found but not yet expanded, by f-value
/// (see [`Frontier::expand`]). Gone once the search has covered the target's component.
#[derive(Clone, Debug)]
struct Frontier {
    /// The cell the search is aimed at (the lower bound's and PIBT's first reads are an
    /// agent's start), or [`Cell::NONE`] for a plain breadth-first search.
    toward: Cell,
    /// The f-value of `levels[0]`.
    base: u32,
    /// How f-values differ from level to level, as a power of two: a move changes the
    /// Manhattan distance to `toward` by one either way, so f (steps + Manhattan distance)
    /// moves by 0 or 2 (shift 1); without an aim f is the distance and moves by 1 (shift 0).
    shift: u32,
    /// The cells to expand, by f-value; `levels[head]` is the least non-empty one.
    levels: Vec<Level>,
    head: usize,
}

/// The cells of one f-value still to expand.
#[derive(Clone, Debug, Default)]
struct Level {
    /// Cells whose distance is already stored: each is in exactly one level, once.
    exact: Vec<Cell>,
    /// Cells found at this f-value whose distance may still fall; one may be listed several
    /// times (found from several cells), in a later level than its own, or be exact by now.
    tentative: Vec<Cell>,
}

/// Manhattan distance from `c` to `toward`, or 0 when `toward` is [`Cell::NONE`].
#[inline(always)]
fn heuristic(grid: &Grid, toward: Cell, c: Cell) -> u32 {
    if toward == Cell::NONE {
        0
    } else {
        grid.manhattan(c, toward)
    }
}

impl Frontier {
    /// The search from `target` (stored by the caller when it is free) aimed at `toward`.
    fn new(grid: &Grid, target: Cell, toward: Cell) -> Frontier {
        let grid_free = grid.is_free(target);
        let (base, shift) = if toward == Cell::NONE || !grid_free || !grid.is_free(toward) {
            (0, 0)
        } else {
            (grid.manhattan(target, toward), 1)
        };
        let toward = if shift == 0 { Cell::NONE } else { toward };
        Frontier {
            toward,
            base,
            shift,
            levels: vec![Level {
                exact: if grid_free { vec![target] } else { Vec::new() },
                tentative: Vec::new(),
            }],
            head: 0,
        }
    }

    /// The heuristic: Manhattan distance to `toward`, a lower bound on the steps between two
    /// cells that changes by at most one per step (consistent), or 0.
    #[inline(always)]
    fn h(&self, grid: &Grid, c: Cell) -> u32 {
        heuristic(grid, self.toward, c)
    }

    /// The level of f-value `f` (at least the head's), created on first use.
    #[inline(always)]
    fn level(&mut self, f: u32) -> &mut Level {
        let k = ((f - self.base) >> self.shift) as usize;
        if k >= self.levels.len() {
            self.levels.resize_with(k + 1, Level::default);
        }
        &mut self.levels[k]
    }

    /// The least f-value still to expand after moving the head past empty levels (freeing
    /// them), or `None` when the search is done.
    fn least(&mut self) -> Option<u32> {
        while let Some(l) = self.levels.get_mut(self.head) {
            if !l.exact.is_empty() || !l.tentative.is_empty() {
                return Some(self.base + ((self.head as u32) << self.shift));
            }
            *l = Level::default();
            self.head += 1;
        }
        None
    }

    /// Continues the search until `stop` has a distance, nothing is left to expand (with
    /// `stop == Cell::NONE` that is the whole search) or `budget` cells are expanded. The
    /// caller is the only writer of `store` (it holds the table's lock, or owns the table).
    ///
    /// Without an aim this is breadth first. With one it is A* from the target towards
    /// `toward` with the Manhattan heuristic (Silver's reverse resumable A*): a cell's
    /// distance is stored once it is exact, which holds for a cell popped at the least
    /// f-value, and already when a cell is found from one at the least f-value with the same
    /// f (any shorter way to it would pass through a cell still to expand with a smaller f;
    /// a BFS's discovery is the case of no heuristic). A random start is reached after
    /// expanding about a tenth of the cells a BFS to it expands on the three large Moving AI
    /// maps (`docs/reports/2026-12-22-scale10k/`, round 2), and later reads of cells off the
    /// way resume the search from there.
    fn expand(&mut self, grid: &Grid, store: &Store, stop: Cell, mut budget: usize) -> Grown {
        if stop != Cell::NONE && store.load(stop) != DistanceTable::UNREACHABLE {
            return Grown::Reached;
        }
        // The least f-value when `stop` was last tried without expanding: trying again is
        // worth it only once that has risen.
        let mut tried = None;
        loop {
            let Some(f) = self.least() else {
                return Grown::Done;
            };
            if stop != Cell::NONE && tried != Some(f) {
                tried = Some(f);
                if self.exact_now(grid, store, stop, f) {
                    return Grown::Reached;
                }
            }
            if budget == 0 {
                return Grown::OutOfBudget;
            }
            budget -= 1;
            let level = &mut self.levels[self.head];
            let (c, d) = match level.exact.pop() {
                Some(c) => (c, store.load(c)),
                None => {
                    let c = level.tentative.pop().expect("a non-empty level");
                    if store.load(c) != DistanceTable::UNREACHABLE {
                        continue; // exact already, expanded from its own level
                    }
                    let d = f - self.h(grid, c);
                    store.store(c, d);
                    if c == stop {
                        // Expanded later: it is listed as exact.
                        self.levels[self.head].exact.push(c);
                        return Grown::Reached;
                    }
                    (c, d)
                }
            };
            let mut found = false;
            for &n in &grid.steps(c)[1..] {
                if n == Cell::NONE || store.load(n) != DistanceTable::UNREACHABLE {
                    continue;
                }
                let fn_ = d + 1 + self.h(grid, n);
                if fn_ == f || self.toward == Cell::NONE {
                    store.store(n, d + 1);
                    self.level(fn_).exact.push(n);
                    found |= n == stop;
                } else {
                    self.level(fn_).tentative.push(n);
                }
            }
            if found {
                return Grown::Reached;
            }
        }
    }

    /// Whether `c` (not reached yet) can be given its distance without expanding anything:
    /// a neighbour with a stored distance gives it one, exact when its f-value is `least`,
    /// the least still to expand (the argument of [`Frontier::expand`]). Then it is stored and
    /// listed for expansion.
    fn exact_now(&mut self, grid: &Grid, store: &Store, c: Cell, least: u32) -> bool {
        if !grid.is_free(c) {
            return false;
        }
        let Some(d) = grid.steps(c)[1..]
            .iter()
            .filter(|&&n| n != Cell::NONE)
            .map(|&n| store.load(n))
            .min()
            .filter(|&d| d != DistanceTable::UNREACHABLE)
            .map(|d| d + 1)
        else {
            return false;
        };
        let f = d + self.h(grid, c);
        // Without an aim every cell at the least distance is stored already: one more step
        // is exact too.
        let slack = if self.toward == Cell::NONE { 1 } else { 0 };
        if f > least + slack {
            return false;
        }
        store.store(c, d);
        self.level(f).exact.push(c);
        true
    }
}

/// Distances to one cell from every cell of a grid (the motion graph is undirected), either
/// complete ([`DistanceTable::new`]) or grown on demand ([`DistanceTable::lazy`]); both read
/// the same through [`DistanceTable::get`]. `Send + Sync`.
#[derive(Debug)]
pub struct DistanceTable {
    target: Cell,
    store: Store,
    /// Set (Release) once every reachable cell has its distance and the frontier is gone.
    complete: AtomicBool,
    /// The search still to resume, with the grid it runs on.
    frontier: Mutex<Option<(Arc<Grid>, Frontier)>>,
}

impl DistanceTable {
    /// The value of an unreachable (or blocked) cell.
    pub const UNREACHABLE: u32 = u32::MAX;

    /// Bytes a [`DistanceTable::lazy`] table on `grid` allocates before its search reaches
    /// any cell (its array, or its index of tiles): what every agent of a problem costs up
    /// front, checked against [`crate::limits::MAX_TABLE_BYTES`] by [`crate::model::Instance::new`].
    pub fn reserved_bytes(grid: &Grid) -> u64 {
        Store::reserved_bytes(grid)
    }

    /// A table that runs its BFS from `target` only as far as reads require.
    pub fn lazy(grid: Arc<Grid>, target: Cell) -> DistanceTable {
        DistanceTable::lazy_toward(grid, target, Cell::NONE)
    }

    /// A lazy table whose search is aimed at `toward` (A* with the Manhattan heuristic; see
    /// [`DistanceTable::lazy`] for the rest): reads near `toward` and near the shortest ways
    /// from there to `target` cost far fewer cells than a BFS. The same distances as
    /// [`DistanceTable::lazy`]; [`Cell::NONE`] (or a blocked cell) aims nowhere.
    pub fn lazy_toward(grid: Arc<Grid>, target: Cell, toward: Cell) -> DistanceTable {
        // Tiles cost a lookup per read (whole-process, LaCAM's first plan for 1000 agents:
        // 1.3× the time on the warehouse for 6 % less memory, 1.2–1.4× on 256×256 for 45 %
        // less), so only large maps have them.
        let store = if grid.len() >= TILED_FROM_CELLS {
            Store::tiled(Arc::clone(&grid))
        } else {
            Store::Dense(Cells::new(grid.len(), grid.free_cells().len()))
        };
        if grid.is_free(target) {
            store.store(target, 0);
        }
        DistanceTable {
            target,
            store,
            complete: AtomicBool::new(false),
            frontier: Mutex::new(Some((
                Arc::clone(&grid),
                Frontier::new(&grid, target, toward),
            ))),
        }
    }

    /// The whole table: breadth-first search from `target` over every reachable free cell.
    pub fn new(grid: &Grid, target: Cell) -> DistanceTable {
        let store = Store::Dense(Cells::new(grid.len(), grid.free_cells().len()));
        if grid.is_free(target) {
            store.store(target, 0);
        }
        Frontier::new(grid, target, Cell::NONE).expand(grid, &store, Cell::NONE, usize::MAX);
        DistanceTable {
            target,
            store,
            complete: AtomicBool::new(true),
            frontier: Mutex::new(None),
        }
    }

    /// The cell the distances lead to.
    pub fn target(&self) -> Cell {
        self.target
    }

    /// Steps from `c` to the target, or [`Self::UNREACHABLE`]. A cell the BFS has not reached
    /// yet resumes it (under the table's lock) until it does, or until the search is done.
    #[inline(always)]
    pub fn get(&self, c: Cell) -> u32 {
        match self.store.load(c) {
            Self::UNREACHABLE => self.get_unreached(c),
            d => d,
        }
    }

    /// Whether the target can be reached from `c`.
    #[inline(always)]
    pub fn reaches(&self, c: Cell) -> bool {
        self.get(c) != Self::UNREACHABLE
    }

    /// The read of a cell without a distance yet: unreachable if the search is complete, else
    /// the search resumes until `c` is discovered.
    #[cold]
    #[inline(never)]
    fn get_unreached(&self, c: Cell) -> u32 {
        // Acquire pairs with the Release in `grow`: once complete, every store is visible.
        if self.complete.load(Acquire) || self.grow(c) {
            self.store.load(c)
        } else {
            Self::UNREACHABLE
        }
    }

    /// Resumes the search, under the table's lock, until `stop` has a distance (`true`) or
    /// the search is done (`false`).
    fn grow(&self, stop: Cell) -> bool {
        loop {
            match self.grow_some(stop, usize::MAX) {
                Grown::Reached => return true,
                Grown::Done => return false,
                Grown::OutOfBudget => {}
            }
        }
    }

    /// [`DistanceTable::grow`], expanding at most `budget` cells.
    fn grow_some(&self, stop: Cell, budget: usize) -> Grown {
        let mut guard = self.frontier.lock();
        // Another thread may have grown the table, or finished it, while this one waited.
        let Some((grid, f)) = guard.as_mut() else {
            return if stop != Cell::NONE && self.store.load(stop) != Self::UNREACHABLE {
                Grown::Reached
            } else {
                Grown::Done
            };
        };
        let grown = f.expand(grid, &self.store, stop, budget);
        if grown == Grown::Done {
            *guard = None;
            self.complete.store(true, Release);
        }
        grown
    }

    /// [`DistanceTable::get`], unless `stop` says so first: the search resumes
    /// [`GROW_CHUNK`] cells at a time and polls `stop` before each chunk, so growing a table
    /// across a large map (a few hundred milliseconds on 4096×4096) follows a deadline or a
    /// signal within a fraction of a millisecond. `None` when it said stop (the table stays
    /// as far as it grew).
    pub fn get_unless(&self, c: Cell, stop: &mut dyn FnMut() -> bool) -> Option<u32> {
        loop {
            let d = self.store.load(c);
            if d != Self::UNREACHABLE || self.complete.load(Acquire) {
                return Some(self.store.load(c));
            }
            if stop() {
                return None;
            }
            if self.grow_some(c, GROW_CHUNK) == Grown::Done {
                return Some(self.store.load(c));
            }
        }
    }

    /// Runs the search to the end (a no-op on a complete table).
    pub fn complete(&self) {
        if !self.complete.load(Acquire) {
            self.grow(Cell::NONE);
        }
    }

    /// Whether every reachable cell has its distance already.
    pub fn is_complete(&self) -> bool {
        self.complete.load(Acquire)
    }

    /// Bytes of the distance values: one per cell of the grid, blocked ones included, for a
    /// complete table; one per cell of the tiles reached so far for a lazy one.
    pub fn bytes(&self) -> usize {
        self.store.bytes()
    }

    /// One shortest path from `from` to the target, following the table downhill and, among
    /// equal choices, the first move in [`crate::model::Move::ALL`] order. `None` when unreachable.
    pub fn shortest_path(&self, grid: &Grid, from: Cell) -> Option<Vec<Cell>> {
        if !self.reaches(from) {
            return None;
        }
        let mut path = vec![from];
        let mut c = from;
        while c != self.target {
            let d = self.get(c);
            c = grid
                .neighbors(c)
                .find(|&n| self.get(n) + 1 == d)
                .expect("a BFS table always has a downhill neighbour");
            path.push(c);
        }
        Some(path)
    }
}

/// Cells a table's search expands between two polls of [`DistanceTable::get_unless`]'s
/// `stop`: tens of nanoseconds each, so a poll every few hundred microseconds.
pub const GROW_CHUNK: usize = 1 << 14;

/// How far a resumed search got.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Grown {
    /// The cell asked for has its distance.
    Reached,
    /// The search is complete (the cell, if any, is unreachable).
    Done,
    /// The budget ran out first.
    OutOfBudget,
}

impl Clone for DistanceTable {
    fn clone(&self) -> DistanceTable {
        let frontier = self.frontier.lock();
        DistanceTable {
            target: self.target,
            store: self.store.clone(),
            complete: AtomicBool::new(self.complete.load(Acquire)),
            frontier: Mutex::new(frontier.clone()),
        }
    }
}

/// Two tables are equal when they lead to the same cell with the same distances everywhere
/// (lazy ones are completed to compare).
impl PartialEq for DistanceTable {
    fn eq(&self, other: &DistanceTable) -> bool {
        self.complete();
        other.complete();
        self.target == other.target
            && self.store.len() == other.store.len()
            && (0..self.store.len() as u32)
                .all(|i| self.store.load(Cell(i)) == other.store.load(Cell(i)))
    }
}

impl Eq for DistanceTable {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bfs_goes_around_walls() {
        // . . .
        // @ @ .
        // . . .
        let g = Grid::new(3, 3, |x, y| !(y == 1 && x < 2));
        let t = DistanceTable::new(&g, g.cell_at(0, 2).unwrap());
        assert_eq!(t.get(g.cell_at(0, 0).unwrap()), 6);
        assert_eq!(t.get(g.cell_at(0, 1).unwrap()), DistanceTable::UNREACHABLE);
        let p = t.shortest_path(&g, g.cell_at(0, 0).unwrap()).unwrap();
        assert_eq!(p.len(), 7);
        assert!(p.windows(2).all(|w| g.manhattan(w[0], w[1]) == 1));
    }

    #[test]
    fn a_lazy_table_grows_only_as_far_as_it_is_read() {
        // A 1×9 corridor with the target at its left end.
        let g = Arc::new(Grid::new(9, 1, |_, _| true));
        let c = |x| g.cell_at(x, 0).unwrap();
        let t = DistanceTable::lazy(Arc::clone(&g), c(0));
        assert_eq!(t.get(c(2)), 2);
        assert!(!t.is_complete());
        // Cells beyond the read are still unreached in the array itself.
        assert_eq!(t.store.load(c(5)), DistanceTable::UNREACHABLE);
        assert_eq!(t.get(c(8)), 8);
        t.complete();
        assert!(t.is_complete());
        assert_eq!(t, DistanceTable::new(&g, c(0)));
    }

    #[test]
    fn a_tiled_table_allocates_only_the_tiles_its_bfs_reached() {
        let g = Arc::new(Grid::new(256, 256, |_, _| true));
        assert!(g.len() >= TILED_FROM_CELLS);
        let target = g.cell_at(5, 5).unwrap();
        let t = DistanceTable::lazy(Arc::clone(&g), target);
        // Ten steps away: the BFS stops within the tiles around the target.
        assert_eq!(t.get(g.cell_at(10, 10).unwrap()), 10);
        let whole = 4 * g.len();
        assert!(t.bytes() * 50 < whole, "{} of {whole}", t.bytes());
        assert_eq!(t.get(g.cell_at(255, 255).unwrap()), 500);
        assert_eq!(t, DistanceTable::new(&g, target));
        assert_eq!(
            t.bytes(),
            whole,
            "every tile, in 32 bits (65 536 free cells)"
        );
    }

    #[test]
    fn narrow_storage_up_to_65535_free_cells_and_wide_beyond() {
        let small = Grid::new(255, 257, |_, _| true); // 65 535 free cells
        let big = Grid::new(256, 256, |_, _| true); // 65 536
        let ts = DistanceTable::new(&small, Cell(0));
        let tb = DistanceTable::new(&big, Cell(0));
        assert_eq!(ts.bytes(), 2 * small.len());
        assert_eq!(tb.bytes(), 4 * big.len());
        // The farthest cells: distances of 510 both, and the far corner of the 1×N extreme.
        assert_eq!(ts.get(Cell(small.len() as u32 - 1)), 254 + 256);
        assert_eq!(tb.get(Cell(big.len() as u32 - 1)), 255 + 255);
        let line = Grid::new(65_535, 1, |_, _| true);
        let tl = DistanceTable::new(&line, Cell(0));
        assert_eq!(tl.bytes(), 2 * line.len());
        assert_eq!(tl.get(Cell(65_534)), 65_534);
    }
}
