//! A distance table's values: one flat array over the grid, or square tiles of the map
//! allocated as its search reaches them, each in the narrowest integer type the grid allows.

use std::sync::atomic::{AtomicU16, AtomicU32, Ordering::*};
use std::sync::{Arc, OnceLock};

use super::DistanceTable;
use crate::model::grid::{Cell, Grid};

/// The per-cell distances, in the narrowest type the grid allows. Every value equal to the
/// type's maximum means "not reached (yet)".
#[derive(Debug)]
pub(super) enum Cells {
    Narrow(Box<[AtomicU16]>),
    Wide(Box<[AtomicU32]>),
}

impl Cells {
    /// An array of `len` unreached cells, `u16` when at most `free` distances must fit.
    pub(super) fn new(len: usize, free: usize) -> Cells {
        if free <= usize::from(u16::MAX) {
            Cells::Narrow((0..len).map(|_| AtomicU16::new(u16::MAX)).collect())
        } else {
            Cells::Wide((0..len).map(|_| AtomicU32::new(u32::MAX)).collect())
        }
    }

    /// The value at `i`, widened; [`DistanceTable::UNREACHABLE`] when not reached.
    #[inline(always)]
    pub(super) fn load(&self, i: usize) -> u32 {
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
    pub(super) fn store(&self, i: usize, d: u32) {
        match self {
            Cells::Narrow(v) => v[i].store(d as u16, Relaxed),
            Cells::Wide(v) => v[i].store(d, Relaxed),
        }
    }

    pub(super) fn len(&self) -> usize {
        match self {
            Cells::Narrow(v) => v.len(),
            Cells::Wide(v) => v.len(),
        }
    }

    /// Bytes per cell.
    pub(super) fn width(&self) -> usize {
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
pub(super) enum Store {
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
    /// Bytes a lazy table on `grid` allocates before its BFS reaches a cell: the whole array
    /// of a dense one, the tile index of a tiled one.
    pub(super) fn reserved_bytes(grid: &Grid) -> u64 {
        if grid.len() >= TILED_FROM_CELLS {
            let tiles = grid.width().div_ceil(TILE) as u64 * grid.height().div_ceil(TILE) as u64;
            tiles * std::mem::size_of::<OnceLock<Cells>>() as u64
        } else {
            let width = if grid.free_cells().len() <= usize::from(u16::MAX) {
                2
            } else {
                4
            };
            grid.len() as u64 * width
        }
    }

    pub(super) fn tiled(grid: Arc<Grid>) -> Store {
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
    pub(super) fn load(&self, c: Cell) -> u32 {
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
    /// writer calls it (its search, under the table's lock).
    #[inline(always)]
    pub(super) fn store(&self, c: Cell, d: u32) {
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
    pub(super) fn len(&self) -> usize {
        match self {
            Store::Dense(cells) => cells.len(),
            Store::Tiled { grid, .. } => grid.len(),
        }
    }

    /// Bytes of values allocated.
    pub(super) fn bytes(&self) -> usize {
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
