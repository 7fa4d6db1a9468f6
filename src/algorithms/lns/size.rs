//! How many agents an LNS iteration replans: a fixed number, or a size chosen adaptively
//! among 2, 4, …, 32 by the improvement each has bought per unit of search work.
//!
//! Which size pays depends on the instance: on a sparse map eight agents replanned together
//! find detours that one or two cannot, while on a crowded one (a warehouse with a thousand
//! agents, where one agent's search behind a goal others keep crossing expands tens of
//! thousands of states) two agents at a time measured 4 % cheaper plans than eight for the
//! same number of expansions, and on random-32-32-10 with 200 agents eight beat two
//! (`docs/reports/2026-12-16-lns-at-scale/`, the fixed-work table). So, as in Li et al.'s
//! adaptive destroy heuristics and the bandit-chosen sizes of later LNS work, each size keeps
//! a running mean of the cost it removed and of the work it took — the SIPP expansions plus
//! the path cells taken out of and put back into the table, so the measure is deterministic.
//! Each of 2, 4 and 8 is tried once; then the size with the best ratio of mean cost removed
//! to mean work is drawn, but for 10 % of exploring draws, which pick a size with probability
//! in proportion to 1/size (so exploring costs about as much work at every size, and 16 and 32
//! first come up there). So a size that stopped paying gives way and one that starts to can
//! come back. The paper's fixed size is 8 (`size=8`); `stats.lns_sizes` counts the iterations
//! per size.

use crate::rng::{Rng, unit_f64};

/// How the number of agents per iteration is chosen (`size=…`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Size {
    /// Always this many (at least 2).
    Fixed(usize),
    /// Adaptively among [`SIZES`].
    Adaptive,
}

impl std::fmt::Display for Size {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Size::Fixed(n) => write!(f, "{n}"),
            Size::Adaptive => f.write_str("adaptive"),
        }
    }
}

/// Reads what `size`'s declaration accepts, `adaptive` or a number of at least 2.
impl std::str::FromStr for Size {
    type Err = String;

    fn from_str(text: &str) -> Result<Size, String> {
        match (text, text.parse::<usize>()) {
            ("adaptive", _) => Ok(Size::Adaptive),
            (_, Ok(n)) if n >= 2 => Ok(Size::Fixed(n)),
            _ => Err(format!(
                "`{text}` is not `adaptive` or a number of at least 2"
            )),
        }
    }
}

/// The sizes adaptive choice draws from (those up to the number of agents).
pub const SIZES: [usize; 5] = [2, 4, 8, 16, 32];

/// The sizes tried once each before the first choice by rate (2, 4 and 8); the larger ones
/// first come up in exploring draws. A portfolio runs LNS in short turns, each from scratch,
/// and one iteration of 32 agents on a thousand-agent warehouse takes half a second.
const WARM_SIZES: usize = 3;

/// The share of exploring draws.
const EXPLORE: f64 = 0.1;

/// The weight of the newest observation in a size's running means.
const REACTION: f64 = 0.1;

/// One size's record.
#[derive(Clone, Copy, Default)]
struct Arm {
    tries: u32,
    gain: f64,
    work: f64,
}

/// One worker's size chooser.
pub struct Sizer {
    sizes: Vec<usize>,
    arms: Vec<Arm>,
}

impl Sizer {
    /// A chooser for `size` on an instance of `agents` agents.
    pub fn new(size: Size, agents: usize) -> Sizer {
        let sizes: Vec<usize> = match size {
            Size::Fixed(n) => vec![n.min(agents)],
            Size::Adaptive => {
                let mut v: Vec<usize> = SIZES.iter().map(|&s| s.min(agents)).collect();
                v.dedup();
                v
            }
        };
        Sizer {
            arms: vec![Arm::default(); sizes.len()],
            sizes,
        }
    }

    /// The sizes it chooses among.
    pub fn sizes(&self) -> &[usize] {
        &self.sizes
    }

    /// How often each size was drawn.
    pub fn tries(&self) -> Vec<u64> {
        self.arms.iter().map(|a| u64::from(a.tries)).collect()
    }

    /// The next iteration's size, as an index into [`Sizer::sizes`]: each of the three
    /// smallest once, smallest first; then the best rate so far, or in one draw of ten a
    /// size drawn with probability proportional to 1/size, so that exploring costs about as
    /// much work at every size.
    pub fn draw(&self, rng: &mut Rng) -> usize {
        let n = self.arms.len();
        if n == 1 {
            return 0;
        }
        if let Some(k) = (0..n.min(WARM_SIZES)).find(|&k| self.arms[k].tries == 0) {
            return k;
        }
        if unit_f64(rng) < EXPLORE {
            let total: f64 = self.sizes.iter().map(|&s| 1.0 / s as f64).sum();
            let mut x = unit_f64(rng) * total;
            for (k, &s) in self.sizes.iter().enumerate() {
                if x < 1.0 / s as f64 {
                    return k;
                }
                x -= 1.0 / s as f64;
            }
            return n - 1;
        }
        // An untried size has no rate yet: it waits for an exploring draw.
        let rate = |a: &Arm| a.gain / a.work.max(1.0);
        // The first of equal rates: the smallest size.
        (0..n).fold(0, |best, k| {
            if rate(&self.arms[k]) > rate(&self.arms[best]) {
                k
            } else {
                best
            }
        })
    }

    /// Records that size `k` removed `gain` from the cost with `work` units of work.
    pub fn feedback(&mut self, k: usize, gain: u64, work: u64) {
        let a = &mut self.arms[k];
        let r = if a.tries == 0 { 1.0 } else { REACTION };
        a.gain = r * gain as f64 + (1.0 - r) * a.gain;
        a.work = r * work as f64 + (1.0 - r) * a.work;
        a.tries = a.tries.saturating_add(1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::rng_for;

    #[test]
    fn the_size_that_pays_best_per_work_is_drawn_most() {
        let mut sizer = Sizer::new(Size::Adaptive, 1000);
        assert_eq!(sizer.sizes(), &SIZES);
        let mut rng = rng_for(1, &[0]);
        // Size 4 gains 10 per 100 units of work; the others gain 10 per 1000.
        for _ in 0..2000 {
            let k = sizer.draw(&mut rng);
            let work = if sizer.sizes()[k] == 4 { 100 } else { 1000 };
            sizer.feedback(k, 10, work);
        }
        let tries = sizer.tries();
        assert!(tries.iter().all(|&t| t > 0), "{tries:?}");
        assert!(tries[1] > 1700, "{tries:?}");
        // Exploring draws favour small sizes: 2 is drawn more than 32.
        assert!(tries[0] > tries[4], "{tries:?}");
    }

    #[test]
    fn sizes_stop_at_the_number_of_agents_and_a_fixed_size_is_kept() {
        assert_eq!(Sizer::new(Size::Adaptive, 5).sizes(), &[2, 4, 5]);
        assert_eq!(Sizer::new(Size::Fixed(8), 100).sizes(), &[8]);
        assert_eq!("adaptive".parse::<Size>(), Ok(Size::Adaptive));
        assert_eq!("6".parse::<Size>(), Ok(Size::Fixed(6)));
        assert!("1".parse::<Size>().is_err());
    }
}
