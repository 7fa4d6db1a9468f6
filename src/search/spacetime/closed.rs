//! The planner's map from a state key to its best node: a hash map for a planner's first
//! searches, then a dense array cut into pages that are allocated when first written, whose
//! entries count only when stamped with the current search's generation — so it is never
//! cleared between searches and a search pays only for the pages it touches.
//!
//! Zeroing a page costs more than hashing the few nodes a one-off search puts in it, so the
//! pages pay only once they are reused: pp's first plan (a search per agent) measured faster
//! on the hash, CBS's thousands of low-level searches on the pages
//! (`docs/reports/2026-12-16-spacetime-planner/`).

use rustc_hash::FxHashMap;

/// A state never reached in this search.
pub(super) const ABSENT: u32 = u32::MAX;

/// Entries per page (8 KiB).
const PAGE_BITS: u32 = 10;

/// Searches a planner runs on the hash map before it switches to pages.
const WARM_SEARCHES: u32 = 32;

/// The most keys kept in pages; larger state spaces use the hash map.
const DENSE_MAX: usize = 1 << 28;

/// The most pages a planner allocates (16 MiB); keys on pages beyond them go to the hash
/// map. One search on a large map with a long horizon touches a page for every few cells it
/// reaches: pages without a bound came to hundreds of MB on a 256×256 map with 1000 agents.
const PAGES_MAX: usize = 2 << 10;

/// The map; keys are below the size given to [`Closed::reset`].
#[derive(Default)]
pub(super) struct Closed {
    /// Pages of `generation << 32 | value` entries; an empty page was never written.
    pages: Vec<Vec<u64>>,
    generation: u32,
    use_dense: bool,
    sparse: FxHashMap<u64, u32>,
    searches: u32,
    /// Pages allocated so far.
    allocated: usize,
}

impl Closed {
    /// Forgets every entry; keys of the next search are below `keys`.
    pub(super) fn reset(&mut self, keys: usize) {
        self.searches = self.searches.saturating_add(1);
        self.use_dense = keys <= DENSE_MAX && self.searches > WARM_SEARCHES;
        if self.use_dense {
            let pages = keys.div_ceil(1 << PAGE_BITS);
            if self.pages.len() < pages {
                self.pages.resize_with(pages, Vec::new);
            }
            self.generation = self.generation.wrapping_add(1);
            if self.generation == 0 {
                for p in &mut self.pages {
                    p.iter_mut().for_each(|e| *e = 0);
                }
                self.generation = 1;
            }
        }
        self.sparse.clear();
    }

    /// The value stored for `key`, or [`ABSENT`].
    #[inline(always)]
    pub(super) fn get(&self, key: u64) -> u32 {
        if self.use_dense {
            let page = &self.pages[(key >> PAGE_BITS) as usize];
            if page.is_empty() {
                return if self.sparse.is_empty() {
                    ABSENT
                } else {
                    self.sparse.get(&key).copied().unwrap_or(ABSENT)
                };
            }
            let e = page[(key & ((1 << PAGE_BITS) - 1)) as usize];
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
            let page = &mut self.pages[(key >> PAGE_BITS) as usize];
            if page.is_empty() {
                if self.allocated >= PAGES_MAX {
                    self.sparse.insert(key, v);
                    return;
                }
                // Stamps of 0 are never current.
                *page = vec![0; 1 << PAGE_BITS];
                self.allocated += 1;
            }
            page[(key & ((1 << PAGE_BITS) - 1)) as usize] =
                (u64::from(self.generation) << 32) | u64::from(v);
        } else {
            self.sparse.insert(key, v);
        }
    }
}
