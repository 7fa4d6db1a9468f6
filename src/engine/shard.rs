//! `--shard i/n`: a deterministic split of a run into `n` disjoint shares.
//!
//! A task's share is a stable hash of its instance's key (FNV-1a, 64 bit — fixed
//! forever, unlike `std`'s randomly seeded hasher) modulo `n`. It depends on nothing but the
//! key, so every machine of an array job computes the same split without talking to the
//! others, all configurations of an instance land in the same share (the instance is loaded
//! once), and the shares' outputs concatenated hold exactly one unsharded run's results.

use std::fmt;
use std::str::FromStr;

/// Share `index` of `count` (0-based: `0/2` and `1/2` are the two halves).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Shard {
    /// Which share, `0..count`.
    pub index: u32,
    /// How many shares.
    pub count: u32,
}

impl Shard {
    /// Share `index` of `count`; `None` unless `index < count`.
    pub fn new(index: u32, count: u32) -> Option<Shard> {
        (index < count).then_some(Shard { index, count })
    }

    /// Whether the instance with this key belongs to this share.
    pub fn contains(&self, key: &str) -> bool {
        fnv1a64(key.as_bytes()) % self.count as u64 == self.index as u64
    }
}

impl FromStr for Shard {
    type Err = String;

    /// Reads `i/n`, e.g. `0/4`. A Slurm array job passes `$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT`.
    fn from_str(text: &str) -> Result<Shard, String> {
        let bad = || format!("`{text}`: write the shard as i/n with 0 <= i < n, e.g. 0/4");
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let i: u32 = i.trim().parse().map_err(|_| bad())?;
        let n: u32 = n.trim().parse().map_err(|_| bad())?;
        Shard::new(i, n).ok_or_else(bad)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// 64-bit FNV-1a: a tiny, well-known hash whose values never change between versions or
/// platforms.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shares_partition_the_keys() {
        let keys: Vec<String> = (0..500).map(|i| format!("inst-{i}")).collect();
        let shards: Vec<Shard> = (0..3).map(|i| Shard::new(i, 3).unwrap()).collect();
        for k in &keys {
            assert_eq!(shards.iter().filter(|s| s.contains(k)).count(), 1, "{k}");
        }
        // Not degenerate: every share gets a fair part.
        for s in &shards {
            let n = keys.iter().filter(|k| s.contains(k)).count();
            assert!((100..240).contains(&n), "share {s} has {n} of 500");
        }
    }

    #[test]
    fn parses_and_rejects() {
        assert_eq!("1/4".parse::<Shard>(), Ok(Shard { index: 1, count: 4 }));
        for bad in ["4/4", "1", "a/2", "0/0", "-1/2"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
        // The published test vector of FNV-1a 64.
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
    }
}
