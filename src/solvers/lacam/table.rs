//! LaCAM's configuration table: every configuration the search has reached, stored once in a
//! flat arena and found again by its hash.
//!
//! A configuration is one cell per agent. At a thousand agents it is thousands of bytes, so
//! the table keeps configurations back to back in one vector (no allocation per
//! configuration), each cell in one 16-bit word when the map has fewer than 65 536 cells (two
//! otherwise), and an open-addressing index of ids over their hashes; a configuration's id is
//! also its search node's id.

use std::hash::Hasher;

use rustc_hash::FxHasher;

use crate::model::Cell;

/// The configurations seen so far, by id in order of insertion.
pub(super) struct ConfigTable {
    /// Words per configuration.
    stride: usize,
    /// Whether a cell takes two words.
    wide: bool,
    words: Vec<u16>,
    hashes: Vec<u64>,
    /// Open addressing with linear probing: `id + 1`, or 0 for an empty slot.
    slots: Vec<u32>,
    /// The configuration being looked up, encoded.
    key: Vec<u16>,
}

impl ConfigTable {
    /// An empty table of configurations of `agents` agents on a map of `cells` cells.
    pub fn new(agents: usize, cells: usize) -> ConfigTable {
        let wide = cells > u16::MAX as usize;
        ConfigTable {
            stride: agents * if wide { 2 } else { 1 },
            wide,
            words: Vec::new(),
            hashes: Vec::new(),
            slots: vec![0; 1024],
            key: Vec::new(),
        }
    }

    /// Number of configurations stored.
    pub fn len(&self) -> usize {
        self.hashes.len()
    }

    fn words(&self, id: u32) -> &[u16] {
        let i = id as usize * self.stride;
        &self.words[i..i + self.stride]
    }

    /// Configuration `id`, into `out`.
    pub fn read(&self, id: u32, out: &mut Vec<Cell>) {
        out.clear();
        let w = self.words(id);
        if self.wide {
            out.extend(
                w.chunks_exact(2)
                    .map(|p| Cell(u32::from(p[0]) | u32::from(p[1]) << 16)),
            );
        } else {
            out.extend(w.iter().map(|&c| Cell(u32::from(c))));
        }
    }

    /// The id of `config`, if it is stored.
    pub fn find(&mut self, config: &[Cell]) -> Option<u32> {
        self.probe(config).2
    }

    /// The id of `config`, inserting it if it is new; the flag says whether it was.
    pub fn find_or_insert(&mut self, config: &[Cell]) -> (u32, bool) {
        let (h, s, found) = self.probe(config);
        if let Some(id) = found {
            return (id, false);
        }
        let id = self.hashes.len() as u32;
        self.words.extend_from_slice(&self.key);
        self.hashes.push(h);
        self.slots[s] = id + 1;
        if 2 * self.hashes.len() > self.slots.len() {
            self.grow();
        }
        (id, true)
    }

    /// Encodes `config` into `key` and looks it up: its hash, the slot where it is or would
    /// go, and its id if stored.
    fn probe(&mut self, config: &[Cell]) -> (u64, usize, Option<u32>) {
        self.key.clear();
        for c in config {
            self.key.push(c.0 as u16);
            if self.wide {
                self.key.push((c.0 >> 16) as u16);
            }
        }
        debug_assert_eq!(self.key.len(), self.stride);
        let mut h = FxHasher::default();
        for &w in &self.key {
            h.write_u16(w);
        }
        let h = h.finish();
        let mask = self.slots.len() - 1;
        let mut s = h as usize & mask;
        loop {
            match self.slots[s] {
                0 => return (h, s, None),
                k => {
                    let id = k - 1;
                    if self.hashes[id as usize] == h && self.words(id) == self.key.as_slice() {
                        return (h, s, Some(id));
                    }
                }
            }
            s = (s + 1) & mask;
        }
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
    fn finds_what_it_stored_across_growth_in_both_widths() {
        for cells in [60_000, 70_000] {
            let mut t = ConfigTable::new(3, cells);
            let config = |k: u32| [Cell(k), Cell(k * 7 % cells as u32), Cell(k / 2)];
            for k in 0..3000u32 {
                assert_eq!(t.find(&config(k)), None);
                assert_eq!(t.find_or_insert(&config(k)), (k, true));
                assert_eq!(t.find(&config(k)), Some(k));
            }
            let mut out = Vec::new();
            for k in (0..3000u32).rev() {
                assert_eq!(t.find_or_insert(&config(k)), (k, false));
                t.read(k, &mut out);
                assert_eq!(out, config(k));
            }
            assert_eq!(t.len(), 3000);
        }
    }
}
