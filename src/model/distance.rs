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
//! final distance the moment it is discovered). The array holds atomics so that a table
//! shared by every thread is read with plain loads; the frontier sits behind a mutex that
//! only a read of an unreached cell takes. On maps of [`TILED_FROM_CELLS`] cells and more, a
//! lazy table's array is cut into 16×16 tiles of the map, each allocated when the BFS first
//! reaches it: a BFS grown only to its agent's start leaves most tiles of a large map
//! unallocated. Values are stored in the narrowest integer that
//! can hold every distance of the grid (`u16` while the free cells number at most 65 535,
//! with `u16::MAX` kept as the "not reached" marker), which halves the memory of a thousand
//! tables on a 256×256 map.

use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, AtomicU16, AtomicU32, Ordering::*};
use std::sync::{Arc, OnceLock};

use parking_lot::Mutex;

use super::grid::{Cell, Grid, Move};

/// The per-cell distances, in the narrowest type the grid allows. Every value equal to the
/// type's maximum means "not reached (yet)".
#[derive(Debug)]
enum Cells {
    Narrow(Box<[AtomicU16]>),
    Wide(Box<[AtomicU32]>),
}

impl Cells {
    /// An array of `len` unreached cells, `u16` when at most `free` distances must fit.
    fn new(len: usize, free: usize) -> Cells {
        if free <= usize::from(u16::MAX) {
            Cells::Narrow((0..len).map(|_| AtomicU16::new(u16::MAX)).collect())
        } else {
            Cells::Wide((0..len).map(|_| AtomicU32::new(u32::MAX)).collect())
        }
    }

    /// The value at `i`, widened; [`DistanceTable::UNREACHABLE`] when not reached.
    #[inline(always)]
    fn load(&self, i: usize) -> u32 {
        match self {
            Cells::Narrow(v) => {
                let d = v[i].load(Relaxed);
                if d == u16::MAX {
                    DistanceTable::UNREACHABLE
                } else {
                    u32::from(d)
                }
            }
            Cells::Wide(v) => v[i].load(Relaxed),
        }
    }

    /// Stores `d` (always below the type's maximum: a distance is at most free cells − 1).
    #[inline(always)]
    fn store(&self, i: usize, d: u32) {
        match self {
            Cells::Narrow(v) => v[i].store(d as u16, Relaxed),
            Cells::Wide(v) => v[i].store(d, Relaxed),
        }
    }

    fn len(&self) -> usize {
        match self {
            Cells::Narrow(v) => v.len(),
            Cells::Wide(v) => v.len(),
        }
    }

    /// Bytes per cell.
    fn width(&self) -> usize {
        match self {
            Cells::Narrow(_) => 2,
            Cells::Wide(_) => 4,
        }
    }
}

/// Maps of at least this many cells get tiled lazy tables (64 kB a table and more).
pub const TILED_FROM_CELLS: usize = 1 << 15;

/// Tiles of a lazy table are `TILE × TILE` cells of the map.
const TILE_SHIFT: u32 = 4;
const TILE: u32 = 1 << TILE_SHIFT;

/// A table's values: one array over the whole grid (a complete table), or, for a lazy table,
/// square tiles of the map allocated when its BFS first reaches one of their cells, so the
/// part of the map a search never needed takes no memory (on a 256×256 map a BFS grown to an
/// agent's start reaches 43 % of the free cells on average).
#[derive(Debug)]
enum Store {
    Dense(Cells),
    Tiled {
        grid: Arc<Grid>,
        /// Tiles per row of tiles.
        across: usize,
        /// The grid's free cells, which fix the tiles' value width.
        free: usize,
        tiles: Box<[OnceLock<Cells>]>,
    },
}

/// The tile of `(x, y)` and the cell's index in it.
#[inline(always)]
fn tile_of(x: u32, y: u32, across: usize) -> (usize, usize) {
    let t = (y >> TILE_SHIFT) as usize * across + (x >> TILE_SHIFT) as usize;
    let o = (((y & (TILE - 1)) << TILE_SHIFT) | (x & (TILE - 1))) as usize;
    (t, o)
}

impl Store {
    fn tiled(grid: Arc<Grid>) -> Store {
        let across = grid.width().div_ceil(TILE) as usize;
        let down = grid.height().div_ceil(TILE) as usize;
        Store::Tiled {
            free: grid.free_cells().len(),
            across,
            tiles: (0..across * down).map(|_| OnceLock::new()).collect(),
            grid,
        }
    }

    /// The value of `c`, widened; [`DistanceTable::UNREACHABLE`] when not reached.
    #[inline(always)]
    fn load(&self, c: Cell) -> u32 {
        match self {
            Store::Dense(cells) => cells.load(c.index()),
            Store::Tiled {
                grid,
                across,
                tiles,
                ..
            } => {
                let (x, y) = grid.xy(c);
                let (t, o) = tile_of(x, y, *across);
                tiles[t]
                    .get()
                    .map_or(DistanceTable::UNREACHABLE, |cells| cells.load(o))
            }
        }
    }

    /// Stores `d` at `c`, allocating its tile on the first store there. Only the table's one
    /// writer calls it (see [`expand`]).
    #[inline(always)]
    fn store(&self, c: Cell, d: u32) {
        match self {
            Store::Dense(cells) => cells.store(c.index(), d),
            Store::Tiled {
                grid,
                across,
                free,
                tiles,
            } => {
                let (x, y) = grid.xy(c);
                let (t, o) = tile_of(x, y, *across);
                let area = (TILE * TILE) as usize;
                tiles[t].get_or_init(|| Cells::new(area, *free)).store(o, d);
            }
        }
    }

    /// Cells of the grid the store covers.
    fn len(&self) -> usize {
        match self {
            Store::Dense(cells) => cells.len(),
            Store::Tiled { grid, .. } => grid.len(),
        }
    }

    /// Bytes of values allocated.
    fn bytes(&self) -> usize {
        match self {
            Store::Dense(cells) => cells.len() * cells.width(),
            Store::Tiled { tiles, .. } => tiles
                .iter()
                .filter_map(OnceLock::get)
                .map(|t| t.len() * t.width())
                .sum(),
        }
    }
}

impl Clone for Cells {
    fn clone(&self) -> Cells {
        match self {
            Cells::Narrow(v) => Cells::Narrow(v.iter().map(|a| a.load(Relaxed).into()).collect()),
            Cells::Wide(v) => Cells::Wide(v.iter().map(|a| a.load(Relaxed).into()).collect()),
        }
    }
}

impl Clone for Store {
    fn clone(&self) -> Store {
        match self {
            Store::Dense(cells) => Store::Dense(cells.clone()),
            Store::Tiled {
                grid,
                across,
                free,
                tiles,
            } => Store::Tiled {
                grid: Arc::clone(grid),
                across: *across,
                free: *free,
                tiles: tiles
                    .iter()
                    .map(|t| {
                        let copy = OnceLock::new();
                        if let Some(cells) = t.get() {
                            let _ = copy.set(cells.clone());
                        }
                        copy
                    })
                    .collect(),
            },
        }
    }
}

/// Where a lazy table's BFS stopped: the cells discovered but not yet expanded, and the grid
/// to expand them on. Gone once the search has covered the target's component.
#[derive(Clone, Debug)]
struct Frontier {
    grid: Arc<Grid>,
    queue: VecDeque<Cell>,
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
    frontier: Mutex<Option<Frontier>>,
}

impl DistanceTable {
    /// The value of an unreachable (or blocked) cell.
    pub const UNREACHABLE: u32 = u32::MAX;

    /// A table that runs its BFS from `target` only as far as reads require.
    pub fn lazy(grid: Arc<Grid>, target: Cell) -> DistanceTable {
        // Tiles cost a lookup per read (whole-process, LaCAM's first plan for 1000 agents:
        // 1.3× the time on the warehouse for 6 % less memory, 1.2–1.4× on 256×256 for 45 %
        // less), so only large maps have them.
        let store = if grid.len() >= TILED_FROM_CELLS {
            Store::tiled(Arc::clone(&grid))
        } else {
            Store::Dense(Cells::new(grid.len(), grid.free_cells().len()))
        };
        let mut queue = VecDeque::new();
        if grid.is_free(target) {
            store.store(target, 0);
            queue.push_back(target);
        }
        DistanceTable {
            target,
            store,
            complete: AtomicBool::new(false),
            frontier: Mutex::new(Some(Frontier { grid, queue })),
        }
    }

    /// The whole table: breadth-first search from `target` over every reachable free cell.
    pub fn new(grid: &Grid, target: Cell) -> DistanceTable {
        let store = Store::Dense(Cells::new(grid.len(), grid.free_cells().len()));
        let mut queue = VecDeque::new();
        if grid.is_free(target) {
            store.store(target, 0);
            queue.push_back(target);
        }
        expand(&store, grid, &mut queue, Cell::NONE);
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
        let mut guard = self.frontier.lock();
        // Another thread may have grown the table, or finished it, while this one waited.
        let Some(f) = guard.as_mut() else {
            return stop != Cell::NONE && self.store.load(stop) != Self::UNREACHABLE;
        };
        if expand(&self.store, &f.grid, &mut f.queue, stop) {
            return true;
        }
        *guard = None;
        self.complete.store(true, Release);
        false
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
    /// equal choices, the first move in [`crate::Move::ALL`] order. `None` when unreachable.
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

/// Continues the BFS of `queue` on `grid` until `stop` has a distance (`true`) or the queue
/// runs dry (`false`; with `stop == Cell::NONE` that is the whole search). The caller is the
/// only writer (it holds the table's lock, or owns the table).
fn expand(store: &Store, grid: &Grid, queue: &mut VecDeque<Cell>, stop: Cell) -> bool {
    let reached = |c: Cell| c != Cell::NONE && store.load(c) != DistanceTable::UNREACHABLE;
    if reached(stop) {
        return true;
    }
    if let Store::Tiled {
        across,
        free,
        tiles,
        ..
    } = store
    {
        return expand_tiled(tiles, *across, *free, grid, queue, stop);
    }
    while let Some(c) = queue.pop_front() {
        let d = store.load(c) + 1;
        for &n in &grid.steps(c)[1..] {
            if n != Cell::NONE && store.load(n) == DistanceTable::UNREACHABLE {
                store.store(n, d);
                queue.push_back(n);
            }
        }
        if reached(stop) {
            return true;
        }
    }
    false
}

/// [`expand`] on tiles: a neighbour's tile and place come from the popped cell's coordinates
/// and the move, and one tile lookup serves both the test and the store. This loop is most of
/// the time of growing a thousand tables.
fn expand_tiled(
    tiles: &[OnceLock<Cells>],
    across: usize,
    free: usize,
    grid: &Grid,
    queue: &mut VecDeque<Cell>,
    stop: Cell,
) -> bool {
    let area = (TILE * TILE) as usize;
    let deltas = Move::ALL.map(Move::delta);
    while let Some(c) = queue.pop_front() {
        // A popped cell's neighbours are all discovered before the search may stop.
        let mut found = false;
        let (x, y) = grid.xy(c);
        let (own, o) = tile_of(x, y, across);
        // A popped cell's tile exists: it was stored there.
        let home = tiles[own].get_or_init(|| Cells::new(area, free));
        let d = home.load(o) + 1;
        for (k, &n) in grid.steps(c).iter().enumerate().skip(1) {
            if n == Cell::NONE {
                continue;
            }
            let (dx, dy) = deltas[k];
            let (nx, ny) = (x.wrapping_add_signed(dx), y.wrapping_add_signed(dy));
            let (t, o) = tile_of(nx, ny, across);
            // Most neighbours share the popped cell's tile.
            let tile = if t == own {
                home
            } else {
                tiles[t].get_or_init(|| Cells::new(area, free))
            };
            if tile.load(o) == DistanceTable::UNREACHABLE {
                tile.store(o, d);
                queue.push_back(n);
                found |= n == stop;
            }
        }
        if found {
            return true;
        }
    }
    false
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
