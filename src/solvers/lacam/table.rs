//! LaCAM's configuration table: every configuration the search has reached, stored once in a
//! flat arena and found again by its hash.
//!
//! A configuration is one cell per agent. At a thousand agents a configuration is 4 kB, so
//! the table keeps them back to back in one vector (no allocation per configuration) and an
//! open-addressing index of ids over their hashes; a configuration's id is also its search
//! node's id.

use std::hash::Hasher;

use rustc_hash::FxHasher;

use crate::model::Cell;

/// The configurations seen so far, by id in order of insertion.
pub(super) struct ConfigTable {
    agents: usize,
    cells: Vec<Cell>,
    hashes: Vec<u64>,
    /// Open addressing with linear probing: `id + 1`, or 0 for an empty slot.
    slots: Vec<u32>,
}

fn hash_of(config: &[Cell]) -> u64 {
    let mut h = FxHasher::default();
    for c in config {
        h.write_u32(c.0);
    }
    h.finish()
}

impl ConfigTable {
    /// An empty table of configurations of `agents` agents.
    pub fn new(agents: usize) -> ConfigTable {
        ConfigTable {
            agents,
            cells: Vec::new(),
            hashes: Vec::new(),
            slots: vec![0; 1024],
        }
    }

    /// Number of configurations stored.
    pub fn len(&self) -> usize {
        self.hashes.len()
    }

    /// Configuration `id`.
    #[inline]
    pub fn get(&self, id: u32) -> &[Cell] {
        let i = id as usize * self.agents;
        &self.cells[i..i + self.agents]
    }

    /// The id of `config`, inserting it if it is new; the flag says whether it was.
    pub fn find_or_insert(&mut self, config: &[Cell]) -> (u32, bool) {
        debug_assert_eq!(config.len(), self.agents);
        let h = hash_of(config);
        let mask = self.slots.len() - 1;
        let mut s = h as usize & mask;
        loop {
            match self.slots[s] {
                0 => break,
                k => {
                    let id = k - 1;
                    if self.hashes[id as usize] == h && self.get(id) == config {
                        return (id, false);
                    }
                }
            }
            s = (s + 1) & mask;
        }
        let id = self.hashes.len() as u32;
        self.cells.extend_from_slice(config);
        self.hashes.push(h);
        self.slots[s] = id + 1;
        if 2 * self.hashes.len() > self.slots.len() {
            self.grow();
        }
        (id, true)
    }

    fn grow(&mut self) {
        let mut slots = vec![0; self.slots.len() * 2];
        let mask = slots.len() - 1;
        for (id, &h) in self.hashes.iter().enumerate() {
            let mut s = h as usize & mask;
            while slots[s] != 0 {
                s = (s + 1) & mask;
            }
            slots[s] = id as u32 + 1;
        }
        self.slots = slots;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_what_it_stored_across_growth() {
        let mut t = ConfigTable::new(3);
        for k in 0..3000u32 {
            let c = [Cell(k), Cell(k + 1), Cell(k / 2)];
            assert_eq!(t.find_or_insert(&c), (k, true));
        }
        for k in (0..3000u32).rev() {
            let c = [Cell(k), Cell(k + 1), Cell(k / 2)];
            assert_eq!(t.find_or_insert(&c), (k, false));
            assert_eq!(t.get(k), &c);
        }
        assert_eq!(t.len(), 3000);
    }
}
