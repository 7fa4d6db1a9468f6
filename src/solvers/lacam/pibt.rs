//! PIBT, LaCAM's successor generator: one step of every agent at once, by priority
//! inheritance, under the project's separation rule (see [`crate::model::separation`]).
//!
//! Agents act in priority order. An agent takes the best cell it may legally enter (nearest
//! its goal first, ties broken by preferring cells no agent stands on, then at random);
//! "legally" means its move keeps the separation with every move already fixed, checked with
//! the tabulated rule against every agent within the rule's radius. Fixing a move can make an
//! unfixed neighbour's wait illegal (at the classic rule: the neighbour stands on the cell
//! being entered); such neighbours inherit the priority and must move now. If one of them
//! cannot, it stays, which breaks the move that pushed it, and the pusher tries its next
//! cell. An agent with no legal cell stays.
//!
//! At separations below √½ this is exactly Okumura et al.'s PIBT (vertex and swap conflicts);
//! at 0.8 it also refuses to enter a cell another agent leaves at a right angle; at 1 and
//! above, cells next to a moving agent are pushed as well. Because a pushed agent's fallback
//! wait is fixed without a check, the finished step is validated pair by pair before it is
//! returned; a step that fails is no successor (LaCAM's constraints then try others), so
//! every successor returned is a legal joint move.

use crate::model::{Cell, DistanceTable, Grid, SeparationRule};
use crate::rng::Rng;
use rand_core::RngCore;

const NO_AGENT: u32 = u32::MAX;

/// The reusable state of PIBT steps on one problem.
pub(super) struct Pibt<'a> {
    grid: &'a Grid,
    rule: &'a SeparationRule,
    dist: Vec<&'a DistanceTable>,
    /// The agent on each cell in the configuration being left, or [`NO_AGENT`].
    occupied: Vec<u32>,
    /// Each agent's fixed next cell, or [`Cell::NONE`].
    next: Vec<Cell>,
    /// Stack of neighbour lists of the agents being decided (recursion shares one buffer).
    near: Vec<u32>,
    /// A random tie-breaker per cell, redrawn every step.
    tie: Vec<u32>,
}

impl<'a> Pibt<'a> {
    /// PIBT on `grid` under `rule`, agent `i` heading down `dist[i]`.
    pub fn new(grid: &'a Grid, rule: &'a SeparationRule, dist: Vec<&'a DistanceTable>) -> Self {
        let n = dist.len();
        Pibt {
            grid,
            rule,
            dist,
            occupied: vec![NO_AGENT; grid.len()],
            next: vec![Cell::NONE; n],
            near: Vec::new(),
            tie: vec![0; grid.len()],
        }
    }

    /// One step from `from`: agents in `order` (highest priority first), the moves in
    /// `constraints` (agent, cell) imposed first. Writes the successor into `out` and returns
    /// true, or returns false when no legal successor was found.
    pub fn step(
        &mut self,
        from: &[Cell],
        order: &[u32],
        constraints: &[(u32, Cell)],
        rng: &mut Rng,
        out: &mut Vec<Cell>,
    ) -> bool {
        for (i, &c) in from.iter().enumerate() {
            self.occupied[c.index()] = i as u32;
            self.tie[c.index()] = rng.next_u32();
            for &t in &self.grid.steps(c)[1..] {
                if t != Cell::NONE {
                    self.tie[t.index()] = rng.next_u32();
                }
            }
        }
        self.next.fill(Cell::NONE);
        let mut ok = true;
        for &(who, at) in constraints {
            let w = who as usize;
            self.near.clear();
            self.collect_near(from, w);
            if !self.legal(from, w, at, 0) {
                ok = false;
                break;
            }
            self.next[w] = at;
        }
        if ok {
            for &i in order {
                if self.next[i as usize] == Cell::NONE {
                    self.near.clear();
                    if !self.decide(from, i as usize) {
                        ok = false;
                        break;
                    }
                }
            }
        }
        ok = ok && self.valid(from);
        for &c in from {
            self.occupied[c.index()] = NO_AGENT;
        }
        if ok {
            out.clear();
            out.extend_from_slice(&self.next);
        }
        ok
    }

    /// Pushes onto `near` every other agent within the rule's radius of agent `i`'s cell.
    fn collect_near(&mut self, from: &[Cell], i: usize) {
        let r = self.rule.radius() as i64;
        let (x, y) = self.grid.xy(from[i]);
        let (x, y) = (x as i64, y as i64);
        for yy in (y - r).max(0)..=(y + r).min(self.grid.height() as i64 - 1) {
            for xx in (x - r).max(0)..=(x + r).min(self.grid.width() as i64 - 1) {
                let c = (yy as u32 * self.grid.width() + xx as u32) as usize;
                let j = self.occupied[c];
                if j != NO_AGENT && j as usize != i {
                    self.near.push(j);
                }
            }
        }
    }

    /// Whether agent `i` moving to `to` keeps the separation with every fixed move among
    /// `near[base..]` (its neighbours).
    fn legal(&self, from: &[Cell], i: usize, to: Cell, base: usize) -> bool {
        let a = from[i];
        self.near[base..].iter().all(|&j| {
            let j = j as usize;
            let t = self.next[j];
            t == Cell::NONE || !self.rule.conflict(self.grid, a, to, from[j], t)
        })
    }

    /// Decides agent `i`'s move (it is unfixed); false when it had to stay without a legal
    /// move of its own.
    fn decide(&mut self, from: &[Cell], i: usize) -> bool {
        let a = from[i];
        let base = self.near.len();
        self.collect_near(from, i);
        let end = self.near.len();
        // Candidates: the free targets of `a` its goal is reachable from, best first.
        let dist = self.dist[i];
        let mut cand = [(0u64, Cell::NONE); 5];
        let mut k = 0;
        for &t in self.grid.steps(a) {
            if t != Cell::NONE && dist.reaches(t) {
                let taken = u64::from(self.occupied[t.index()] != NO_AGENT && t != a);
                let key = (u64::from(dist.get(t)) << 33) | (taken << 32) | u64::from(self.tie[t.index()]);
                cand[k] = (key, t);
                k += 1;
            }
        }
        let cand = &mut cand[..k];
        cand.sort_unstable_by_key(|&(key, _)| key);
        for &(_, u) in cand.iter() {
            if !self.legal(from, i, u, base) {
                continue;
            }
            self.next[i] = u;
            // Neighbours whose wait this move forbids inherit the priority.
            for q in base..end {
                let j = self.near[q] as usize;
                if self.next[j] == Cell::NONE
                    && self.rule.conflict(self.grid, a, u, from[j], from[j])
                {
                    self.decide(from, j);
                }
            }
            if self.legal(from, i, u, base) {
                self.near.truncate(base);
                return true;
            }
            self.next[i] = Cell::NONE;
        }
        self.next[i] = a;
        self.near.truncate(base);
        false
    }

    /// Whether the fixed step keeps the separation for every pair of agents.
    fn valid(&mut self, from: &[Cell]) -> bool {
        for i in 0..from.len() {
            self.near.clear();
            self.collect_near(from, i);
            let (a, to) = (from[i], self.next[i]);
            for &j in &self.near {
                let j = j as usize;
                if j > i && self.rule.conflict(self.grid, a, to, from[j], self.next[j]) {
                    return false;
                }
            }
        }
        true
    }
}
