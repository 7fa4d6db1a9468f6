//! The closed set of a joint-state search: packed states in one flat arena, deduplicated by a
//! deterministic open-addressing hash table, with one small record per state.
//!
//! A state is a fixed number of `u32` words, so `n` states are one `Vec<u32>`
//! of `n · width` words and a state's id is its index. The hash table stores only ids (linear
//! probing over a power-of-two slot array, a fixed-seed Fx-style hash, Fibonacci indexing), each
//! with the state's 32-bit hash tag, so that growing the table and rejecting most mismatches
//! never touch the arena. Nothing is allocated per state, and the
//! same table is cleared and reused by every search of a solve. A slot holds the tag beside
//! the id, so a probe reads one cache line and the arena only on a tag match.

/// No state in this slot.
const EMPTY: u64 = u64::MAX;

/// The initial number of slots.
const MIN_SLOTS: usize = 1024;
/// A table with more slots than this is replaced, not cleared, by [`StateTable::reset`].
const RESET_SLOTS: usize = 1 << 16;

/// What the search knows about one stored state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct JointNode {
    /// Cost of the best path found to it.
    pub g: u32,
    /// Its heuristic (sum of the agents' distances to their goals).
    pub h: u32,
    /// Conflicts with the conflict-avoidance table along that path (the tie-breaker).
    pub conflicts: u32,
    /// The time step of the state along that path (for time-indexed lookups).
    pub t: u32,
    /// The state it was reached from, `u32::MAX` for the root.
    pub parent: u32,
    /// Whether it has been expanded.
    pub closed: bool,
}

/// Packed states with their records and a hash index over them.
#[derive(Default)]
pub struct StateTable {
    width: usize,
    words: Vec<u32>,
    nodes: Vec<JointNode>,
    /// `tag << 32 | id`, or [`EMPTY`].
    slots: Vec<u64>,
    /// `32 - log2(slots.len())`: the shift that turns a tag into a slot index.
    shift: u32,
}

#[inline(always)]
fn hash_words(words: &[u32]) -> u32 {
    // FxHash's word step with a fixed seed, then a Fibonacci multiply whose high half is the
    // tag: its top bits index the table, so the weak low bits of Fx never matter.
    let mut h: u64 = 0x2545_f491_4f6c_dd1d;
    for &w in words {
        h = (h.rotate_left(5) ^ w as u64).wrapping_mul(0x517c_c1b7_2722_0a95);
    }
    (h.wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 32) as u32
}

impl StateTable {
    /// Empties the table for states of `width` words, keeping its allocations.
    pub fn reset(&mut self, width: usize) {
        self.width = width;
        self.words.clear();
        self.nodes.clear();
        // Clearing costs a pass over the slots: after a big search, start the next (often a
        // small one, in ID) from a modest table rather than wiping hundreds of MB.
        if self.slots.len() < MIN_SLOTS || self.slots.len() > RESET_SLOTS {
            self.slots = vec![EMPTY; MIN_SLOTS];
        } else {
            self.slots.fill(EMPTY);
        }
        self.shift = 32 - self.slots.len().trailing_zeros();
    }

    /// Number of stored states.
    #[inline]
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether no state is stored.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The words of state `id`.
    #[inline(always)]
    pub fn state(&self, id: u32) -> &[u32] {
        let i = id as usize * self.width;
        &self.words[i..i + self.width]
    }

    /// The record of state `id`.
    #[inline(always)]
    pub fn node(&self, id: u32) -> &JointNode {
        &self.nodes[id as usize]
    }

    /// The record of state `id`, for updating.
    #[inline(always)]
    pub fn node_mut(&mut self, id: u32) -> &mut JointNode {
        &mut self.nodes[id as usize]
    }

    /// The id of `state`, inserting it with record `node` when it is new. Returns the id and
    /// whether it was inserted.
    #[inline]
    pub fn find_or_insert(&mut self, state: &[u32], node: JointNode) -> (u32, bool) {
        debug_assert_eq!(state.len(), self.width);
        let tag = hash_words(state);
        let mask = self.slots.len() - 1;
        let mut i = (tag >> self.shift) as usize;
        loop {
            let slot = self.slots[i];
            if slot == EMPTY {
                break;
            }
            if (slot >> 32) as u32 == tag && self.state(slot as u32) == state {
                return (slot as u32, false);
            }
            i = (i + 1) & mask;
        }
        let id = self.nodes.len() as u32;
        self.slots[i] = (tag as u64) << 32 | id as u64;
        self.words.extend_from_slice(state);
        self.nodes.push(node);
        // A safety net: the search grows the table between expansions at half load
        // ([`StateTable::wants_growth`]), when it can afford the time; a JA expansion with
        // thousands of successors may still need it here.
        if self.nodes.len() * 4 > self.slots.len() * 3 {
            self.grow();
        }
        (id, true)
    }

    /// Whether the load exceeds one half, where probes start to lengthen.
    #[inline]
    pub fn wants_growth(&self) -> bool {
        self.nodes.len() * 2 > self.slots.len()
    }

    /// Number of hash slots (growth doubles it and rehashes every state).
    pub fn slot_count(&self) -> usize {
        self.slots.len()
    }

    /// Doubles the slot array and rehashes. Top-bit indexing keeps the order of the slots, so
    /// this is one sequential pass.
    pub fn grow(&mut self) {
        let len = self.slots.len() * 2;
        // The arena and the records would double at the same powers of two, a copy of tens
        // of MB at an unforeseen moment: make room now for every state until the next growth.
        let states = len / 2 + 64;
        self.nodes.reserve(states.saturating_sub(self.nodes.len()));
        self.words
            .reserve((states * self.width).saturating_sub(self.words.len()));
        let old = std::mem::replace(&mut self.slots, vec![EMPTY; len]);
        self.shift = 32 - len.trailing_zeros();
        let mask = len - 1;
        for slot in old.into_iter().filter(|&s| s != EMPTY) {
            let mut i = ((slot >> 32) as u32 >> self.shift) as usize;
            while self.slots[i] != EMPTY {
                i = (i + 1) & mask;
            }
            self.slots[i] = slot;
        }
    }

    /// Bytes held, for the memory figures in `stats`.
    pub fn bytes(&self) -> usize {
        self.words.capacity() * 4
            + self.nodes.capacity() * std::mem::size_of::<JointNode>()
            + self.slots.capacity() * 8
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn node() -> JointNode {
        JointNode {
            g: 0,
            h: 0,
            conflicts: 0,
            t: 0,
            parent: u32::MAX,
            closed: false,
        }
    }

    #[test]
    fn finds_what_it_stored_across_growth() {
        let mut t = StateTable::default();
        t.reset(3);
        for i in 0..5000u32 {
            let (id, new) = t.find_or_insert(&[i, i * 7, 1], node());
            assert!(new);
            assert_eq!(id, i);
        }
        for i in 0..5000u32 {
            assert_eq!(t.find_or_insert(&[i, i * 7, 1], node()), (i, false));
            assert_eq!(t.state(i), &[i, i * 7, 1]);
        }
        t.reset(2);
        assert!(t.is_empty());
        assert_eq!(t.find_or_insert(&[1, 2], node()), (0, true));
    }
}
