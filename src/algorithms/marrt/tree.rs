//! The search tree: an arena of joint-state vertices in flat arrays.
//!
//! A vertex is an index, and everything about it lives in parallel arrays
//! (structure of arrays) — parent, cost, first child, next sibling, its edge's moves, and its
//! joint state as `n` contiguous cells in one flat vector. Adding a vertex appends to each
//! array, so the hot loop never allocates per vertex, and [`Tree::reset`] keeps the capacity
//! for the next run. An edge (a greedy connection of several joint steps) is stored as its
//! moves, one byte per agent per step, in one more flat arena; rewiring appends the new edge
//! and leaves the old bytes as garbage until the reset. A plan is rebuilt by replaying those
//! moves from the root's joint state ([`Tree::path_to`]), so the intermediate states of an
//! edge are never stored. A joint state is in the tree at most
//! once: an open-addressing table maps a state's hash to its vertex, comparing against the
//! stored state, with a fixed hash function so that runs are reproducible.

use crate::model::{Cell, Grid, Move};

/// No vertex.
pub const NONE: u32 = u32::MAX;

/// The tree of one run.
pub struct Tree {
    n: usize,
    states: Vec<u32>,
    parent: Vec<u32>,
    cost: Vec<u32>,
    first_child: Vec<u32>,
    next_sibling: Vec<u32>,
    edge_off: Vec<usize>,
    edge_steps: Vec<u32>,
    moves: Vec<u8>,
    hashes: Vec<u64>,
    /// Open addressing, linear probing: vertex ids, [`NONE`] for an empty slot.
    slots: Vec<u32>,
    stack: Vec<u32>,
}

/// A fixed 64-bit hash of a joint state (FxHash-style multiply-rotate, then a final mix).
#[inline]
pub fn hash_state(state: &[u32]) -> u64 {
    let mut h: u64 = 0;
    for &c in state {
        h = (h.rotate_left(5) ^ c as u64).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    crate::rng::splitmix64(h)
}

impl Tree {
    /// An empty tree for joint states of `n` agents.
    pub fn new(n: usize) -> Tree {
        Tree {
            n,
            states: Vec::new(),
            parent: Vec::new(),
            cost: Vec::new(),
            first_child: Vec::new(),
            next_sibling: Vec::new(),
            edge_off: Vec::new(),
            edge_steps: Vec::new(),
            moves: Vec::new(),
            hashes: Vec::new(),
            slots: vec![NONE; 1024],
            stack: Vec::new(),
        }
    }

    /// Empties the tree, keeping its memory.
    pub fn reset(&mut self) {
        self.states.clear();
        self.parent.clear();
        self.cost.clear();
        self.first_child.clear();
        self.next_sibling.clear();
        self.edge_off.clear();
        self.edge_steps.clear();
        self.moves.clear();
        self.hashes.clear();
        self.slots.fill(NONE);
    }

    /// Number of vertices.
    #[inline]
    pub fn len(&self) -> usize {
        self.parent.len()
    }

    /// Whether the tree has no vertex.
    pub fn is_empty(&self) -> bool {
        self.parent.is_empty()
    }

    /// The joint state of vertex `v`.
    #[inline]
    pub fn state(&self, v: u32) -> &[u32] {
        let i = v as usize * self.n;
        &self.states[i..i + self.n]
    }

    /// The cost from the root to `v`.
    #[inline]
    pub fn cost(&self, v: u32) -> u32 {
        self.cost[v as usize]
    }

    /// The parent of `v` ([`NONE`] for the root).
    #[inline]
    pub fn parent(&self, v: u32) -> u32 {
        self.parent[v as usize]
    }

    /// The vertex holding `state`, if any.
    pub fn find(&self, state: &[u32]) -> Option<u32> {
        let mask = self.slots.len() - 1;
        let mut i = hash_state(state) as usize & mask;
        loop {
            let v = self.slots[i];
            if v == NONE {
                return None;
            }
            if self.state(v) == state {
                return Some(v);
            }
            i = (i + 1) & mask;
        }
    }

    /// Adds a vertex for `state` (which must not be in the tree) under `parent`, reached by
    /// the edge `moves` (`steps` joint steps, `n` bytes each) at total cost `cost`.
    pub fn add(&mut self, state: &[u32], parent: u32, cost: u32, moves: &[u8]) -> u32 {
        debug_assert!(self.find(state).is_none());
        let v = self.len() as u32;
        self.states.extend_from_slice(state);
        self.parent.push(parent);
        self.cost.push(cost);
        self.first_child.push(NONE);
        self.next_sibling.push(NONE);
        self.edge_off.push(self.moves.len());
        self.edge_steps.push((moves.len() / self.n.max(1)) as u32);
        self.moves.extend_from_slice(moves);
        if parent != NONE {
            self.next_sibling[v as usize] = self.first_child[parent as usize];
            self.first_child[parent as usize] = v;
        }
        let h = hash_state(state);
        self.hashes.push(h);
        if self.len() * 2 > self.slots.len() {
            self.grow();
        } else {
            self.place(v, h);
        }
        v
    }

    fn place(&mut self, v: u32, h: u64) {
        let mask = self.slots.len() - 1;
        let mut i = h as usize & mask;
        while self.slots[i] != NONE {
            i = (i + 1) & mask;
        }
        self.slots[i] = v;
    }

    fn grow(&mut self) {
        let cap = self.slots.len() * 2;
        self.slots.clear();
        self.slots.resize(cap, NONE);
        for v in 0..self.len() as u32 {
            self.place(v, self.hashes[v as usize]);
        }
    }

    /// Moves `v` under `new_parent` with the edge `moves` and the new cost `cost` (lower than
    /// its current one), and lowers the cost of its whole subtree by the same amount.
    pub fn rewire(&mut self, v: u32, new_parent: u32, cost: u32, moves: &[u8]) {
        let old_parent = self.parent[v as usize];
        // Unlink v from its old parent's child list.
        let mut c = self.first_child[old_parent as usize];
        if c == v {
            self.first_child[old_parent as usize] = self.next_sibling[v as usize];
        } else {
            while self.next_sibling[c as usize] != v {
                c = self.next_sibling[c as usize];
            }
            self.next_sibling[c as usize] = self.next_sibling[v as usize];
        }
        self.parent[v as usize] = new_parent;
        self.next_sibling[v as usize] = self.first_child[new_parent as usize];
        self.first_child[new_parent as usize] = v;
        self.edge_off[v as usize] = self.moves.len();
        self.edge_steps[v as usize] = (moves.len() / self.n.max(1)) as u32;
        self.moves.extend_from_slice(moves);
        let delta = self.cost[v as usize] - cost;
        self.cost[v as usize] = cost;
        // Propagate to the subtree.
        self.stack.clear();
        let mut c = self.first_child[v as usize];
        while c != NONE {
            self.stack.push(c);
            c = self.next_sibling[c as usize];
        }
        while let Some(u) = self.stack.pop() {
            self.cost[u as usize] -= delta;
            let mut c = self.first_child[u as usize];
            while c != NONE {
                self.stack.push(c);
                c = self.next_sibling[c as usize];
            }
        }
    }

    /// The joint path from the root to `v`, every intermediate state of every edge included,
    /// appended to `out` as consecutive joint states of `n` cells.
    pub fn path_to(&self, grid: &Grid, v: u32, out: &mut Vec<Cell>) {
        let mut chain = Vec::new();
        let mut u = v;
        while u != NONE {
            chain.push(u);
            u = self.parent[u as usize];
        }
        chain.reverse();
        let n = self.n;
        out.extend(self.state(chain[0]).iter().map(|&c| Cell(c)));
        for &u in &chain[1..] {
            let off = self.edge_off[u as usize];
            for s in 0..self.edge_steps[u as usize] as usize {
                let base = out.len() - n;
                for i in 0..n {
                    let m = self.moves[off + s * n + i] as usize;
                    let next = grid.steps(out[base + i])[m];
                    debug_assert_ne!(next, Cell::NONE);
                    out.push(next);
                }
            }
            debug_assert!(
                out[out.len() - n..]
                    .iter()
                    .zip(self.state(u))
                    .all(|(a, &b)| a.0 == b),
                "an edge's moves must lead to its vertex"
            );
        }
    }

    /// Bytes held by the tree's arrays (for `stats`).
    pub fn memory_bytes(&self) -> usize {
        self.states.capacity() * 4
            + (self.parent.capacity()
                + self.cost.capacity()
                + self.first_child.capacity()
                + self.next_sibling.capacity()
                + self.edge_steps.capacity()
                + self.slots.capacity())
                * 4
            + (self.edge_off.capacity() + self.hashes.capacity()) * 8
            + self.moves.capacity()
    }
}

/// The move index of each agent for the joint step `from → to` (both primitives).
pub fn step_moves(grid: &Grid, from: &[Cell], to: &[Cell], out: &mut Vec<u8>) -> Option<()> {
    for (&a, &b) in from.iter().zip(to) {
        let m: Move = grid.move_between(a, b)?;
        out.push(m.index() as u8);
    }
    Some(())
}
