//! LaCAM's configuration table: every configuration the search has reached, stored once in a
//! flat arena and found again by its hash.
//!
//! A configuration is one cell per agent. At a thousand agents it is thousands of bytes, so
//! the table keeps configurations back to back in megabyte chunks ([`Rows`]: no allocation
//! per configuration, no copy as it grows), each cell in one 16-bit word when the map has
//! fewer than 65 536 cells (two otherwise), and an open-addressing index of ids over their
//! hashes; a configuration's id is also its search node's id. The search keeps PIBT's
//! priorities, a 16-bit wait count per agent and configuration, in [`Rows`] too: at 1000
//! agents a configuration and its counts take about 4 kB, and hundreds of megabytes of them
//! never pass through a doubling vector's copy (see `memory_mb` in [`super`]).

use std::hash::Hasher;

use rustc_hash::FxHasher;

use crate::model::Cell;

/// The configurations seen so far, by id in order of insertion.
pub(super) struct ConfigTable {
    /// Words per configuration.
    stride: usize,
    /// Whether a cell takes two words.
    wide: bool,
    words: Rows,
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
        let stride = agents * if wide { 2 } else { 1 };
        ConfigTable {
            stride,
            wide,
            words: Rows::new(stride),
            hashes: Vec::new(),
            slots: vec![0; 1024],
            key: Vec::new(),
        }
    }

    /// Bytes one configuration takes: its words, its hash, and its share of the index
    /// (between two and four slots per configuration).
    pub fn bytes_per_config(&self) -> usize {
        2 * self.stride + 8 + 3 * 4
    }

    /// Number of configurations stored.
    pub fn len(&self) -> usize {
        self.hashes.len()
    }

    fn words(&self, id: u32) -> &[u16] {
        self.words.row(id as usize)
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

    /// Calls `f(i, cell)` for every agent `i` of configuration `id`, in agent order.
    #[inline]
    pub fn for_each_cell(&self, id: u32, mut f: impl FnMut(usize, Cell)) {
        let w = self.words(id);
        if self.wide {
            for (i, p) in w.chunks_exact(2).enumerate() {
                f(i, Cell(u32::from(p[0]) | u32::from(p[1]) << 16));
            }
        } else {
            for (i, &c) in w.iter().enumerate() {
                f(i, Cell(u32::from(c)));
            }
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
        self.words.push(&self.key);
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

/// Words per chunk of a [`Rows`]: a megabyte.
const CHUNK_WORDS: usize = 1 << 19;

/// Rows of `width` words, stored in chunks of about a megabyte. A growing vector doubles its
/// buffer and copies it, so at its peak it holds up to three times its contents; chunks are
/// never moved, so hundreds of megabytes of rows take what they hold.
pub(super) struct Rows {
    width: usize,
    per_chunk: usize,
    chunks: Vec<Vec<u16>>,
    len: usize,
}

impl Rows {
    /// No rows of `width` words.
    pub fn new(width: usize) -> Rows {
        Rows {
            width,
            per_chunk: (CHUNK_WORDS / width.max(1)).max(1),
            chunks: Vec::new(),
            len: 0,
        }
    }

    /// Row `id`.
    #[inline]
    pub fn row(&self, id: usize) -> &[u16] {
        let i = id % self.per_chunk * self.width;
        &self.chunks[id / self.per_chunk][i..i + self.width]
    }

    /// Appends `row` (of `width` words).
    pub fn push(&mut self, row: &[u16]) {
        debug_assert_eq!(row.len(), self.width);
        if self.len.is_multiple_of(self.per_chunk) {
            self.chunks
                .push(Vec::with_capacity(self.per_chunk * self.width));
        }
        let last = self.chunks.len() - 1;
        self.chunks[last].extend_from_slice(row);
        self.len += 1;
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

    #[test]
    fn rows_span_chunks_without_moving() {
        // Rows wider than half a chunk: one per chunk.
        let width = CHUNK_WORDS / 2 + 1;
        let mut r = Rows::new(width);
        for k in 0..3u16 {
            r.push(&vec![k; width]);
        }
        assert_eq!(r.chunks.len(), 3);
        assert!((0..3).all(|k| r.row(k).iter().all(|&w| w == k as u16)));
        let mut narrow = Rows::new(3);
        let row = |k: u32| [k as u16, (k >> 16) as u16, 7];
        for k in 0..200_000u32 {
            narrow.push(&row(k));
        }
        assert!(narrow.chunks.len() > 1);
        assert_eq!(narrow.row(199_999), row(199_999));
        assert_eq!(narrow.row(5), row(5));
    }
}
