//! Single-agent shortest-path distances: the heuristic and the lower bound of every solver.
//!
//! With static obstacles, the distance from any cell to an agent's goal on the free grid
//! (other agents ignored) never changes, so it is computed by one breadth-first search from
//! the goal into a flat array indexed by cell id, and every solver reads it: A*'s heuristic,
//! the greedy extensions of MA-RRT*, PIBT's preference order, and the lower bound (see
//! [the costs](crate::model#costs)). A [`crate::model::Problem`] builds each agent's table the
//! first time a solver asks for it, so building them is part of the timed solve.

use super::grid::{Cell, Grid};

/// Distances to one cell from every cell of a grid (the motion graph is undirected).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DistanceTable {
    target: Cell,
    dist: Vec<u32>,
}

impl DistanceTable {
    /// The value of an unreachable (or blocked) cell.
    pub const UNREACHABLE: u32 = u32::MAX;

    /// Breadth-first search from `target` over the free cells.
    pub fn new(grid: &Grid, target: Cell) -> DistanceTable {
        let mut dist = vec![Self::UNREACHABLE; grid.len()];
        // A flat FIFO: every free cell enters at most once, so a vector with a read cursor
        // is the whole queue.
        let mut queue: Vec<Cell> = Vec::with_capacity(grid.free_cells().len());
        if grid.is_free(target) {
            dist[target.index()] = 0;
            queue.push(target);
        }
        let mut head = 0;
        while let Some(&c) = queue.get(head) {
            head += 1;
            let d = dist[c.index()] + 1;
            for &n in &grid.steps(c)[1..] {
                if n != Cell::NONE && dist[n.index()] == Self::UNREACHABLE {
                    dist[n.index()] = d;
                    queue.push(n);
                }
            }
        }
        DistanceTable { target, dist }
    }

    /// The cell the distances lead to.
    pub fn target(&self) -> Cell {
        self.target
    }

    /// Steps from `c` to the target, or [`Self::UNREACHABLE`].
    #[inline(always)]
    pub fn get(&self, c: Cell) -> u32 {
        self.dist[c.index()]
    }

    /// Whether the target can be reached from `c`.
    #[inline(always)]
    pub fn reaches(&self, c: Cell) -> bool {
        self.dist[c.index()] != Self::UNREACHABLE
    }

    /// The raw array, indexed by cell id.
    pub fn as_slice(&self) -> &[u32] {
        &self.dist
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
}
