//! The grid world: cells, obstacles and the 4-connected motion graph.
//!
//! A cell is a compact integer id (`y * width + x`), and everything a solver asks of the map
//! in its hot loop — is this cell free, where does this move lead, what are this cell's
//! coordinates — is one array read. The moves are the five motion primitives (wait and the
//! four unit steps, see [world and motion](crate::model#world-and-motion)), and a step's move
//! is recovered from its two cells ([`Grid::primitive_between`]), so a path needs no separate
//! record of its moves.

use std::fmt;

/// A cell of a [`Grid`], by its compact id `y * width + x`.
///
/// Ids are dense, so per-cell data (distance tables, reservations) lives in flat arrays
/// indexed by [`Cell::index`].
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug, Default)]
#[repr(transparent)]
pub struct Cell(pub u32);

impl Cell {
    /// The sentinel used in precomputed tables for "no such cell".
    pub const NONE: Cell = Cell(u32::MAX);

    /// The id as an array index.
    #[inline(always)]
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// One of the five motion primitives (see [world and motion](crate::model#world-and-motion)).
/// Each takes one second.
///
/// `Up` decreases `y` (towards the top row of the map text), as in the Moving AI files.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
#[repr(u8)]
pub enum Move {
    /// Stay on the cell.
    Wait = 0,
    /// `y - 1`.
    Up = 1,
    /// `y + 1`.
    Down = 2,
    /// `x - 1`.
    Left = 3,
    /// `x + 1`.
    Right = 4,
}

impl Move {
    /// All five primitives, `Wait` first, in the order of their discriminants.
    pub const ALL: [Move; 5] = [Move::Wait, Move::Up, Move::Down, Move::Left, Move::Right];

    /// The displacement `(dx, dy)` of the move.
    #[inline(always)]
    pub fn delta(self) -> (i32, i32) {
        match self {
            Move::Wait => (0, 0),
            Move::Up => (0, -1),
            Move::Down => (0, 1),
            Move::Left => (-1, 0),
            Move::Right => (1, 0),
        }
    }

    /// The move with this displacement, if it is one of the five primitives.
    pub fn from_delta(dx: i64, dy: i64) -> Option<Move> {
        match (dx, dy) {
            (0, 0) => Some(Move::Wait),
            (0, -1) => Some(Move::Up),
            (0, 1) => Some(Move::Down),
            (-1, 0) => Some(Move::Left),
            (1, 0) => Some(Move::Right),
            _ => None,
        }
    }

    /// The primitive's index `0..5`, for tables indexed by move.
    #[inline(always)]
    pub fn index(self) -> usize {
        self as usize
    }
}

/// A rectangular grid of free and blocked cells with its motion graph precomputed.
#[derive(Clone, PartialEq, Eq)]
pub struct Grid {
    width: u32,
    height: u32,
    /// Bit `c` set when cell `c` is free.
    free: Vec<u64>,
    /// Every free cell in increasing id order: uniform sampling is one index draw.
    free_cells: Vec<Cell>,
    /// For each cell and each [`Move`], the cell it leads to, or [`Cell::NONE`] when the
    /// target is off the map or blocked (or the cell itself is blocked).
    step: Vec<[Cell; 5]>,
    /// `(x, y)` of every cell, so that coordinates never cost a division.
    coords: Vec<(u16, u16)>,
}

/// How often work over a whole map polls its [`Halt`]: every this many rows (64 rows of a
/// 4096-wide map, a quarter-million cells, are a few milliseconds).
pub const HALT_ROWS: u32 = 64;

/// What work over a whole map (reading it, building its tables, labelling its components)
/// polls to learn that it should stop: a run's deadline or a signal. A plain function, so the
/// model knows nothing of solvers' stop checks; [`Halt::NEVER`] never stops.
#[derive(Clone, Copy)]
pub struct Halt<'a>(Option<&'a (dyn Fn() -> bool + Sync)>);

/// The work was stopped by its [`Halt`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("stopped before it was done (a deadline or a signal)")]
pub struct Halted;

impl<'a> Halt<'a> {
    /// A halt that never stops.
    pub const NEVER: Halt<'static> = Halt(None);

    /// A halt that stops once `stop` returns `true`.
    pub fn new(stop: &'a (dyn Fn() -> bool + Sync)) -> Halt<'a> {
        Halt(Some(stop))
    }

    /// `Err(Halted)` when it says stop.
    pub fn check(&self) -> Result<(), Halted> {
        match self.0 {
            Some(stop) if stop() => Err(Halted),
            _ => Ok(()),
        }
    }

    /// [`Halt::check`] at every [`HALT_ROWS`]-th row `y`.
    pub fn poll_row(&self, y: u32) -> Result<(), Halted> {
        if y.is_multiple_of(HALT_ROWS) {
            self.check()?;
        }
        Ok(())
    }
}

/// The largest side a grid may have: coordinates are stored as `u16`.
pub const MAX_SIDE: u32 = 65_535;

impl Grid {
    /// Builds a grid of `width × height` cells where `is_free(x, y)` tells which are free.
    ///
    /// Panics if a side is zero or larger than [`MAX_SIDE`]; the map readers check this
    /// first and report it as an error.
    pub fn new(width: u32, height: u32, is_free: impl FnMut(u32, u32) -> bool) -> Grid {
        Grid::build(width, height, is_free, Halt::NEVER).expect("never halted")
    }

    /// [`Grid::new`], polling `halt` every [`HALT_ROWS`] rows: a map of millions of cells
    /// takes seconds to build on a loaded machine, and a deadline or a signal that comes
    /// meanwhile must not wait for it. `Err(Halted)` when `halt` said stop.
    pub fn build(
        width: u32,
        height: u32,
        mut is_free: impl FnMut(u32, u32) -> bool,
        halt: Halt<'_>,
    ) -> Result<Grid, Halted> {
        assert!(
            (1..=MAX_SIDE).contains(&width) && (1..=MAX_SIDE).contains(&height),
            "grid sides must be in 1..={MAX_SIDE}, got {width}×{height}"
        );
        let len = width as usize * height as usize;
        let mut free = vec![0u64; len.div_ceil(64)];
        let mut free_cells = Vec::new();
        let mut coords = Vec::with_capacity(len);
        for y in 0..height {
            halt.poll_row(y)?;
            for x in 0..width {
                let c = (y * width + x) as usize;
                coords.push((x as u16, y as u16));
                if is_free(x, y) {
                    free[c / 64] |= 1 << (c % 64);
                    free_cells.push(Cell(c as u32));
                }
            }
        }
        let mut grid = Grid {
            width,
            height,
            free,
            free_cells,
            step: Vec::with_capacity(len),
            coords,
        };
        for y in 0..height {
            halt.poll_row(y)?;
            for x in 0..width {
                let c = Cell(y * width + x);
                let mut out = [Cell::NONE; 5];
                if grid.is_free(c) {
                    for m in Move::ALL {
                        let (dx, dy) = m.delta();
                        if let Some(t) = grid.cell_at(x as i64 + dx as i64, y as i64 + dy as i64)
                            && grid.is_free(t)
                        {
                            out[m.index()] = t;
                        }
                    }
                }
                grid.step.push(out);
            }
        }
        Ok(grid)
    }

    /// Number of columns.
    #[inline(always)]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Number of rows.
    #[inline(always)]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Number of cells, free or blocked (`width × height`).
    #[inline(always)]
    pub fn len(&self) -> usize {
        self.coords.len()
    }

    /// Always false: a grid has at least one cell.
    pub fn is_empty(&self) -> bool {
        self.coords.is_empty()
    }

    /// The cell at `(x, y)`, or `None` when that is outside the map.
    #[inline]
    pub fn cell_at(&self, x: i64, y: i64) -> Option<Cell> {
        if x >= 0 && y >= 0 && x < self.width as i64 && y < self.height as i64 {
            Some(Cell((y as u32) * self.width + x as u32))
        } else {
            None
        }
    }

    /// The coordinates `(x, y)` of a cell.
    #[inline(always)]
    pub fn xy(&self, c: Cell) -> (u32, u32) {
        let (x, y) = self.coords[c.index()];
        (x as u32, y as u32)
    }

    /// Whether the cell is free (not an obstacle).
    #[inline(always)]
    pub fn is_free(&self, c: Cell) -> bool {
        let i = c.index();
        i < self.len() && self.free[i / 64] & (1 << (i % 64)) != 0
    }

    /// Every free cell, in increasing id order.
    #[inline(always)]
    pub fn free_cells(&self) -> &[Cell] {
        &self.free_cells
    }

    /// Number of blocked cells.
    pub fn obstacle_count(&self) -> usize {
        self.len() - self.free_cells.len()
    }

    /// Where `m` leads from `c`, or `None` when the target is blocked or off the map.
    #[inline(always)]
    pub fn step(&self, c: Cell, m: Move) -> Option<Cell> {
        let t = self.step[c.index()][m.index()];
        (t != Cell::NONE).then_some(t)
    }

    /// The five targets of `c` indexed by [`Move::index`], [`Cell::NONE`] where a move is
    /// impossible. `Wait` is at index 0 and is `c` itself for a free cell.
    #[inline(always)]
    pub fn steps(&self, c: Cell) -> &[Cell; 5] {
        &self.step[c.index()]
    }

    /// The free 4-neighbours of `c` (wait excluded).
    pub fn neighbors(&self, c: Cell) -> impl Iterator<Item = Cell> + '_ {
        self.step[c.index()][1..]
            .iter()
            .copied()
            .filter(|&t| t != Cell::NONE)
    }

    /// The connected component of every cell (`u32::MAX` for blocked cells), numbered in
    /// the order of their lowest free cell: one flood fill, linear in the map. Two cells are
    /// connected exactly when their labels are equal and not `u32::MAX`.
    pub fn components(&self) -> Vec<u32> {
        self.components_until(Halt::NEVER).expect("never halted")
    }

    /// [`Grid::components`], polling `halt` every [`HALT_ROWS`] rows' worth of cells labelled.
    pub fn components_until(&self, halt: Halt<'_>) -> Result<Vec<u32>, Halted> {
        let mut label = vec![u32::MAX; self.len()];
        let mut stack = Vec::new();
        let mut next = 0;
        let chunk = (HALT_ROWS * self.width) as usize;
        let mut labelled = 0usize;
        for &c in self.free_cells() {
            if label[c.index()] != u32::MAX {
                continue;
            }
            label[c.index()] = next;
            stack.push(c);
            while let Some(v) = stack.pop() {
                labelled += 1;
                if labelled.is_multiple_of(chunk) {
                    halt.check()?;
                }
                for n in self.neighbors(v) {
                    if label[n.index()] == u32::MAX {
                        label[n.index()] = next;
                        stack.push(n);
                    }
                }
            }
            next += 1;
        }
        Ok(label)
    }

    /// The primitive that takes an agent from `a` to `b`, if `b` is `a` or 4-adjacent to it.
    /// Says nothing of whether the cells are free.
    #[inline]
    pub fn move_between(&self, a: Cell, b: Cell) -> Option<Move> {
        let (ax, ay) = self.xy(a);
        let (bx, by) = self.xy(b);
        Move::from_delta(bx as i64 - ax as i64, by as i64 - ay as i64)
    }

    /// The primitive of a step `a → b` known to be one (a wait or a 4-adjacent move, as in
    /// any path on the motion graph), from the difference of the ids: no division.
    ///
    /// The width is tested before `±1`: on a one-column map the next id is the cell below,
    /// not a cell to the right. Any other difference is not a step on this map (panics).
    #[inline(always)]
    pub fn primitive_between(&self, a: Cell, b: Cell) -> Move {
        let d = b.0 as i64 - a.0 as i64;
        let w = self.width as i64;
        let m = match d {
            0 => Move::Wait,
            _ if d == w => Move::Down,
            _ if d == -w => Move::Up,
            1 => Move::Right,
            -1 => Move::Left,
            _ => panic!("not a motion primitive: {a:?} -> {b:?}"),
        };
        debug_assert_eq!(Some(m), self.move_between(a, b), "{a:?} -> {b:?}");
        m
    }

    /// Manhattan distance between two cells.
    #[inline(always)]
    pub fn manhattan(&self, a: Cell, b: Cell) -> u32 {
        let (ax, ay) = self.coords[a.index()];
        let (bx, by) = self.coords[b.index()];
        (ax.abs_diff(bx) + ay.abs_diff(by)) as u32
    }

    /// The map as Moving AI text rows, `.` free and `@` blocked, top row first.
    pub fn to_rows(&self) -> Vec<String> {
        (0..self.height)
            .map(|y| {
                (0..self.width)
                    .map(|x| {
                        if self.is_free(Cell(y * self.width + x)) {
                            '.'
                        } else {
                            '@'
                        }
                    })
                    .collect()
            })
            .collect()
    }
}

impl fmt::Debug for Grid {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "Grid {}×{}", self.width, self.height)?;
        for row in self.to_rows() {
            writeln!(f, "  {row}")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(rows: &[&str]) -> Grid {
        let h = rows.len() as u32;
        let w = rows[0].len() as u32;
        Grid::new(w, h, |x, y| rows[y as usize].as_bytes()[x as usize] == b'.')
    }

    #[test]
    fn components_split_at_walls_and_number_by_their_first_cell() {
        // Two rooms joined nowhere; a diagonal gap does not connect them.
        let g = grid(&["..@.", "@@@.", "...@"]);
        let label = g.components();
        let at = |x, y| label[g.cell_at(x, y).unwrap().index()];
        assert_eq!((at(0, 0), at(1, 0)), (0, 0));
        assert_eq!((at(3, 0), at(3, 1)), (1, 1));
        assert_eq!(
            (at(0, 2), at(2, 2)),
            (2, 2),
            "below the wall, not joined to (3, 1)"
        );
        assert_eq!(at(2, 0), u32::MAX, "blocked");
    }

    #[test]
    fn steps_respect_edges_and_obstacles() {
        let g = grid(&["..@", "..."]);
        let c = g.cell_at(1, 0).unwrap();
        assert_eq!(g.step(c, Move::Right), None, "blocked target");
        assert_eq!(g.step(c, Move::Up), None, "off the top");
        assert_eq!(g.step(c, Move::Down), g.cell_at(1, 1));
        assert_eq!(g.step(c, Move::Wait), Some(c));
        let blocked = g.cell_at(2, 0).unwrap();
        assert!(g.steps(blocked).iter().all(|&t| t == Cell::NONE));
        assert_eq!(g.neighbors(c).count(), 2);
        assert_eq!(g.free_cells().len(), 5);
        assert_eq!(g.obstacle_count(), 1);
    }

    #[test]
    fn move_between_recovers_every_primitive() {
        let g = grid(&["...", "...", "..."]);
        let mid = g.cell_at(1, 1).unwrap();
        for m in Move::ALL {
            let t = g.step(mid, m).unwrap();
            assert_eq!(g.move_between(mid, t), Some(m));
        }
        assert_eq!(g.move_between(mid, g.cell_at(0, 0).unwrap()), None);
    }

    #[test]
    fn primitive_between_agrees_on_one_column_and_one_row_maps() {
        for g in [
            grid(&[".", ".", "."]),
            grid(&["..."]),
            grid(&["."]),
            grid(&["..", ".."]),
        ] {
            for &c in g.free_cells() {
                for m in Move::ALL {
                    if let Some(t) = g.step(c, m) {
                        assert_eq!(g.primitive_between(c, t), m, "{g:?} {c:?} {m:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn rows_round_trip() {
        let rows = ["..@", "@.."];
        let g = grid(&rows);
        assert_eq!(g.to_rows(), rows);
    }
}
