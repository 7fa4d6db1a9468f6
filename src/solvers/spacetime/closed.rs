//! The planner's map from a state key to its best node: a dense array whose entries count
//! only when stamped with the current search's generation, so it is never cleared between
//! searches, or a hash map when the state space is too large for an array.

use rustc_hash::FxHashMap;

/// A state never reached in this search.
pub(super) const ABSENT: u32 = u32::MAX;

/// The largest dense table, in entries (8 bytes each); larger searches use the hash map.
const DENSE_MAX: usize = 1 << 22;

/// The map; keys are below the size given to [`Closed::reset`].
#[derive(Default)]
pub(super) struct Closed {
    dense: Vec<u64>,
    generation: u32,
    use_dense: bool,
    sparse: FxHashMap<u64, u32>,
}

impl Closed {
    /// Forgets every entry; keys of the next search are below `keys`.
    pub(super) fn reset(&mut self, keys: usize) {
        self.use_dense = keys <= DENSE_MAX;
        if self.use_dense {
            if self.dense.len() < keys {
                // A fresh zeroed allocation is lazily zeroed by the system (no memset), and
                // stamps of 0 are never current: nothing needs copying.
                self.dense = vec![0; keys.next_power_of_two().min(DENSE_MAX)];
            }
            self.generation = self.generation.wrapping_add(1);
            if self.generation == 0 {
                self.dense.iter_mut().for_each(|e| *e = 0);
                self.generation = 1;
            }
        } else {
            self.sparse.clear();
        }
    }

    /// The value stored for `key`, or [`ABSENT`].
    #[inline(always)]
    pub(super) fn get(&self, key: u64) -> u32 {
        if self.use_dense {
            let e = self.dense[key as usize];
            if (e >> 32) as u32 == self.generation {
                e as u32
            } else {
                ABSENT
            }
        } else {
            self.sparse.get(&key).copied().unwrap_or(ABSENT)
        }
    }

    /// Stores `v` (not [`ABSENT`]) for `key`.
    #[inline(always)]
    pub(super) fn set(&mut self, key: u64, v: u32) {
        if self.use_dense {
            self.dense[key as usize] = (u64::from(self.generation) << 32) | u64::from(v);
        } else {
            self.sparse.insert(key, v);
        }
    }
}
