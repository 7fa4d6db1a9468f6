//! Which priority order to try next.
//!
//! The first order follows a fixed rule (longest single-agent distance first:
//! the agents with the most to lose from detours choose first), and every later one is
//! derived from what the earlier ones taught. An order that failed puts its failing agent
//! first; otherwise orders alternate between moving the most delayed agent of the best plan
//! so far to an earlier place (weighted by its delay) and a seeded random permutation. Orders
//! are never repeated (each tried order is remembered by a 64-bit hash, so a long run on a
//! big team stays small), and when there are few enough (`n! ≤ 8! = 40320`) the untried ones
//! are enumerated in the end, so pp on small teams stops when every order has been tried.

use std::hash::{Hash, Hasher};

use rustc_hash::{FxHashSet, FxHasher};

use crate::model::Problem;
use crate::rng::{Rng, below, rng_for};
use crate::solver::StopCheck;

/// Teams up to this size have all their orders tried eventually (`8! = 40320`).
const EXHAUSTIVE_AGENTS: usize = 8;

/// What the last order taught.
pub(super) enum Feedback<'a> {
    /// This agent found no path behind the ones before it.
    Failed(&'a [u32], u32),
    /// It gave a plan or was cut off by the bound: nothing specific.
    Other,
}

/// The best plan's order and each agent's delay in it (cost minus its distance).
pub(super) struct Best<'a> {
    pub(super) order: &'a [u32],
    pub(super) delays: &'a [u32],
}

/// The order generator of one pp run.
pub(super) struct Orders {
    n: usize,
    rng: Rng,
    /// Hashes of the orders handed out.
    tried: FxHashSet<u64>,
    /// `n!` when the team is small enough for every order to be tried.
    total: Option<usize>,
    /// The next permutation to consider in lexicographic enumeration.
    cursor: Option<Vec<u32>>,
    /// Counts derived orders, to alternate the rules.
    step: u64,
}

impl Orders {
    /// The generator for `problem`'s agents, seeded from `seed`.
    pub(super) fn new(problem: &Problem, seed: u64) -> Orders {
        let n = problem.num_agents();
        Orders {
            n,
            rng: rng_for(seed, &[0x7070, n as u64]),
            tried: FxHashSet::default(),
            total: (n <= EXHAUSTIVE_AGENTS).then(|| (1..=n).product()),
            cursor: Some((0..n as u32).collect()),
            step: 0,
        }
    }

    /// Longest single-agent distance first; ties by agent index. `None` when `stop` ends
    /// the run first: reading a distance may grow its table, a thousand of which on a large
    /// map take longer than a short limit, so the clock is read between agents.
    pub(super) fn first(&mut self, problem: &Problem, stop: &mut StopCheck) -> Option<Vec<u32>> {
        let mut dist = Vec::with_capacity(self.n);
        for i in 0..self.n {
            if stop.now() {
                return None;
            }
            dist.push(problem.distance(i).get(problem.start(i)));
        }
        let mut order: Vec<u32> = (0..self.n as u32).collect();
        order.sort_by_key(|&i| std::cmp::Reverse(dist[i as usize]));
        self.tried.insert(key(&order));
        Some(order)
    }

    /// Whether every order has been tried.
    pub(super) fn exhausted(&self) -> bool {
        self.total.is_some_and(|t| self.tried.len() >= t)
    }

    /// How many distinct orders have been handed out.
    pub(super) fn tried(&self) -> usize {
        self.tried.len()
    }

    /// The next order to try, or `None` when every order has been tried.
    pub(super) fn next(&mut self, last: Feedback<'_>, best: Option<Best<'_>>) -> Option<Vec<u32>> {
        if self.exhausted() {
            return None;
        }
        let mut candidate = match last {
            Feedback::Failed(order, agent) if order.first() != Some(&agent) => {
                let mut o = order.to_vec();
                let p = o.iter().position(|&a| a == agent).expect("agent in order");
                o[..=p].rotate_right(1);
                o
            }
            _ => {
                self.step += 1;
                match best {
                    Some(b) if self.step % 2 == 1 => self
                        .promote_delayed(b)
                        .unwrap_or_else(|| self.random_order()),
                    _ => self.random_order(),
                }
            }
        };
        let mut redraws = 0;
        while self.tried.contains(&key(&candidate)) {
            if self.total.is_some() {
                candidate = self.next_untried()?;
                break;
            }
            redraws += 1;
            if redraws > 16 {
                break; // astronomically unlikely for n > 6; a repeat costs one evaluation
            }
            candidate = self.random_order();
        }
        self.tried.insert(key(&candidate));
        Some(candidate)
    }

    /// The best order with one delayed agent (chosen with probability proportional to its
    /// delay) moved to a uniformly chosen earlier place.
    fn promote_delayed(&mut self, best: Best<'_>) -> Option<Vec<u32>> {
        let total: u64 = best
            .order
            .iter()
            .skip(1)
            .map(|&a| best.delays[a as usize] as u64)
            .sum();
        if total == 0 {
            return None;
        }
        let mut pick = below(&mut self.rng, total);
        let mut pos = 1;
        for (p, &a) in best.order.iter().enumerate().skip(1) {
            let d = best.delays[a as usize] as u64;
            if pick < d {
                pos = p;
                break;
            }
            pick -= d;
        }
        let to = below(&mut self.rng, pos as u64) as usize;
        let mut o = best.order.to_vec();
        o[to..=pos].rotate_right(1);
        Some(o)
    }

    fn random_order(&mut self) -> Vec<u32> {
        let mut o: Vec<u32> = (0..self.n as u32).collect();
        for i in (1..self.n).rev() {
            let j = below(&mut self.rng, i as u64 + 1) as usize;
            o.swap(i, j);
        }
        o
    }

    /// The lexicographically next order not tried yet.
    fn next_untried(&mut self) -> Option<Vec<u32>> {
        while let Some(c) = self.cursor.take() {
            let mut next = c.clone();
            self.cursor = next_permutation(&mut next).then_some(next);
            if !self.tried.contains(&key(&c)) {
                return Some(c);
            }
        }
        None
    }
}

/// An order's identity in the set of tried orders. (A collision would only skip one order.)
fn key(order: &[u32]) -> u64 {
    let mut h = FxHasher::default();
    order.hash(&mut h);
    h.finish()
}

/// Advances `p` to its lexicographic successor; false when `p` was the last permutation.
fn next_permutation(p: &mut [u32]) -> bool {
    let Some(i) = p.windows(2).rposition(|w| w[0] < w[1]) else {
        return false;
    };
    let j = p
        .iter()
        .rposition(|&x| x > p[i])
        .expect("a larger element exists");
    p.swap(i, j);
    p[i + 1..].reverse();
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn permutations_are_enumerated_in_order() {
        let mut p = [0, 1, 2];
        let mut seen = vec![p.to_vec()];
        while next_permutation(&mut p) {
            seen.push(p.to_vec());
        }
        assert_eq!(seen.len(), 6);
        assert_eq!(seen.last().unwrap(), &[2, 1, 0]);
    }
}
