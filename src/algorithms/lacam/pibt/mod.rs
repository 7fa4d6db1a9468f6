//! PIBT, LaCAM's successor generator: one step of every agent at once, by priority
//! inheritance, under the project's separation rule (see [`crate::model::separation`]).
//!
//! Agents act in priority order. An agent takes the best cell it may legally enter (nearest
//! its goal first, ties broken by preferring cells no agent stands on, then at random);
//! "legally" means its move keeps the separation with every move already fixed, decided by
//! the tabulated rule. Fixing a move can make an unfixed neighbour's wait illegal (at the
//! classic rule: the neighbour stands on the cell being entered); such neighbours inherit the
//! priority and must move now. If one of them cannot, it stays, which breaks the move that
//! pushed it, and the pusher tries its next cell. An agent with no legal cell stays.
//!
//! From √½ on an agent may enter a cell another is leaving only straight behind it, so a
//! pushed agent can only leave straight ahead of its pusher. When the occupant of an agent's
//! first legal choice cannot leave that way — it fell back to waiting, or it is heading for
//! the pusher's own cell (head on: pushing it straight would only move the pair along in the
//! same order, and the two would never pass) — the agent waits and the occupant clears the
//! cell in whatever legal direction suits it, so the cell is free the step after; an agent
//! asked to vacate its own cell clears its way out the same way. The waiting agent stays on
//! its cell, so whoever pushed it sees its move fail and tries its next cell. A budget of
//! twice the number of agents per step bounds the clearings, which may re-decide agents that
//! earlier clearings fixed. Without the clearing, agents walk around every resting agent in
//! their way, and first plans at 0.8 cost several times more; without the head-on case,
//! searches at 0.8 stall a few steps from the goal with pairs that must swap. Measured with
//! and without it, `lacam` at 0.8 solves 18 against 13 of 28 Moving AI instances at 10 s, at
//! 0.42× the cost on the 13 both solve (`docs/reports/2026-12-16-lacam-sep08/`).
//!
//! At separations below √½ this is exactly Okumura et al.'s PIBT (vertex and swap conflicts);
//! at 0.8 it also refuses to enter a cell another agent leaves at a right angle; at 1 and
//! above, cells next to a moving agent are pushed as well. Because a pushed agent's fallback
//! wait is fixed without a check, the finished step is validated pair by pair before it is
//! returned; a step that fails is no successor (LaCAM's constraints then try others), so
//! every successor returned is a legal joint move.
//!
//! With [`Pibt::follow_straight`], PIBT refuses right-angle following below √½ too: a
//! move into a cell whose occupant has fixed a move out at a right angle to it is illegal,
//! so a pushed agent leaves straight ahead of its pusher or the push fails, as from √½ on,
//! but the clearing and the head-on case above stay off (they apply from √½ on). A classic
//! search made so leaves retiming little to repair (only right-angle followings fixed
//! before their leader's move); `lacam-retime` tries it
//! ([`crate::algorithms::lacam_retime`]).
//!
//! A plan meant to be retimed to a finer rule ([`crate::search::retime`]) must not rotate
//! agents round a cycle of cells within one step; with `no_rotations` PIBT refuses such steps
//! at any separation (from √½ on the rule refuses them anyway: a cycle on the grid always has
//! a right-angle following).
//!
//! Which pairs to ask the rule about: below a separation of 1, two unit moves `a → u` and
//! `b → t` can only conflict when they share an end cell (`t = u`), or one starts where the
//! other ends (`b = u` or `t = a`) — a test of [`crate::model::separation`] checks this against the table — so
//! a check is three cell lookups. From 1 on, every agent within the rule's radius is asked.

mod swap;
#[cfg(test)]
mod tests;

use super::guide::Guide;
use crate::model::{Cell, DistanceTable, Grid, SeparationRule};
use crate::rng::Rng;
use rand_core::Rng as _;

const NO_AGENT: u32 = u32::MAX;

/// The reusable state of PIBT steps on one problem.
pub(super) struct Pibt<'a> {
    grid: &'a Grid,
    rule: &'a SeparationRule,
    dist: Vec<&'a DistanceTable>,
    /// The agents' guide paths, whose next cell is each agent's first choice.
    guide: Option<Guide>,
    /// Below separation 1: only agents on or entering the two cells of a move can conflict.
    local: bool,
    /// The agent on each cell in the configuration being left, or [`NO_AGENT`].
    occupied: Vec<u32>,
    /// The agent whose fixed move ends on each cell, or [`NO_AGENT`].
    entering: Vec<u32>,
    /// Each agent's fixed next cell, or [`Cell::NONE`].
    next: Vec<Cell>,
    /// From separation √½ on, where a pushed agent can only leave straight ahead: clearing
    /// a cell one step ahead (see [`Pibt::wait_and_clear`]) pays.
    no_following_undecided: bool,
    /// No agent may enter the cell of an agent whose move is still being decided: that would
    /// close a cycle of moves (from separation √½ on a cycle always has a right-angle
    /// following; below it, a rotation when rotations are forbidden).
    no_rotations: bool,
    /// Below separation √½ with rotations forbidden: the finished step is checked for cycles
    /// (constraints can close one without PIBT deciding it).
    check_rotations: bool,
    /// Scratch for [`Pibt::rotates`]: the walk each agent was last reached by.
    mark: Vec<u32>,
    /// Whether each agent's [`Pibt::decide`] is running (it may still fall back to a wait).
    deciding: Vec<bool>,
    /// Stack of neighbour lists of the agents being decided (recursion shares one buffer).
    near: Vec<u32>,
    /// A random tie-breaker per cell, redrawn every step.
    tie: Vec<u32>,
    /// How many more clearings (see [`Pibt::wait_and_clear`]) this step may make.
    clears: usize,
    /// An agent may enter a cell whose occupant has already fixed its move out only
    /// straight behind it, whatever the rule (see [`Pibt::follow_straight`]).
    follow_straight: bool,
    /// Per agent, its distances to go from the cells of [`Grid::steps`] of the cell it last
    /// decided on (see [`Pibt::around`]).
    around: Vec<Around>,
    /// Failed steps by cause: a constraint breaks the separation, an agent has no legal
    /// move, the finished step breaks it.
    pub fails: [u64; 3],
}

/// An agent's distances to go from one cell and its four neighbours, in [`Grid::steps`]'
/// order ([`DistanceTable::UNREACHABLE`] where there is no cell), read once and kept for as
/// long as the agent stands there: every step decides every agent, most of whom, at scale,
/// rest on or near their goals, and a read from an agent's own table is a cache miss or
/// three (the agents' tables lie all over memory) while this array is a few hundred
/// kilobytes at 10 000 agents. (Copying the cells too, to spare [`Pibt::dist_to_go`] its
/// look at the grid, measured 7 % slower at 10 000 agents: a wider entry costs more than
/// that look.) A table's stored values never change (a lazy table stores a cell's distance
/// only once it is exact), so the copy is never stale.
#[derive(Clone, Copy)]
struct Around {
    /// The cell, or [`Cell::NONE`] before the first read.
    at: Cell,
    dist: [u32; 5],
}

impl<'a> Pibt<'a> {
    /// PIBT on `grid` under `rule`, agent `i` heading down `dist[i]` (along its `guide` path
    /// where it is on it); with `no_rotations`, no step moves agents round a cycle of cells.
    pub fn new(
        grid: &'a Grid,
        rule: &'a SeparationRule,
        dist: Vec<&'a DistanceTable>,
        guide: Option<Guide>,
        no_rotations: bool,
    ) -> Self {
        let n = dist.len();
        let straight = rule.separation() >= std::f64::consts::FRAC_1_SQRT_2;
        Pibt {
            grid,
            rule,
            dist,
            guide,
            local: rule.separation() < 1.0,
            occupied: vec![NO_AGENT; grid.len()],
            entering: vec![NO_AGENT; grid.len()],
            next: vec![Cell::NONE; n],
            no_following_undecided: straight,
            no_rotations: straight || no_rotations,
            check_rotations: no_rotations && !straight,
            mark: vec![0; n],
            deciding: vec![false; n],
            near: Vec::new(),
            tie: vec![0; grid.len()],
            clears: 0,
            follow_straight: false,
            around: vec![
                Around {
                    at: Cell::NONE,
                    dist: [0; 5],
                };
                n
            ],
            fails: [0; 3],
        }
    }

    /// This PIBT, refusing moves into a cell whose occupant leaves it at a right angle to
    /// the move even where the rule allows them (below √½).
    pub fn follow_straight(mut self, on: bool) -> Self {
        self.follow_straight = on;
        self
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
            let r = rng.next_u64();
            // Five 12-bit tie-breakers from one draw: the cell and its four neighbours.
            for (k, &t) in self.grid.steps(c).iter().enumerate() {
                if t != Cell::NONE {
                    self.tie[t.index()] = (r >> (12 * k)) as u32 & 0xfff;
                }
            }
        }
        self.next.fill(Cell::NONE);
        self.clears = 2 * from.len();
        let mut ok = true;
        for &(who, at) in constraints {
            let w = who as usize;
            self.near.clear();
            self.collect_near(from, w);
            if !self.legal(from, w, at, 0) {
                self.fails[0] += 1;
                ok = false;
                break;
            }
            self.fix(w, at);
        }
        if ok {
            // Agents standing where a constraint leads are pushed as a move would push them.
            for &(who, _) in constraints {
                self.near.clear();
                self.collect_near(from, who as usize);
                let end = self.near.len();
                self.push_blocked(from, who as usize, 0, end);
            }
            for &i in order {
                if self.next[i as usize] == Cell::NONE {
                    self.near.clear();
                    if !self.decide(from, i as usize, Cell::NONE) {
                        self.fails[1] += 1;
                        ok = false;
                        break;
                    }
                }
            }
        }
        if ok && (!self.valid(from) || (self.check_rotations && self.rotates(from))) {
            self.fails[2] += 1;
            ok = false;
        }
        for (&c, &t) in from.iter().zip(&self.next) {
            self.occupied[c.index()] = NO_AGENT;
            if t != Cell::NONE {
                self.entering[t.index()] = NO_AGENT;
            }
        }
        if ok {
            out.clear();
            out.extend_from_slice(&self.next);
        }
        ok
    }

    #[inline]
    fn fix(&mut self, i: usize, to: Cell) {
        self.next[i] = to;
        self.entering[to.index()] = i as u32;
    }

    #[inline]
    fn unfix(&mut self, i: usize) {
        let to = self.next[i];
        self.next[i] = Cell::NONE;
        if self.entering[to.index()] == i as u32 {
            self.entering[to.index()] = NO_AGENT;
        }
    }

    /// Pushes onto `near` every other agent within the rule's radius of agent `i`'s cell
    /// (nothing below separation 1, where the cell lookups of `legal` suffice).
    fn collect_near(&mut self, from: &[Cell], i: usize) {
        if self.local {
            return;
        }
        let r = self.rule.radius() as i64;
        let (x, y) = self.grid.xy(from[i]);
        let (x, y) = (x as i64, y as i64);
        let w = self.grid.width();
        for yy in (y - r).max(0)..=(y + r).min(self.grid.height() as i64 - 1) {
            for xx in (x - r).max(0)..=(x + r).min(w as i64 - 1) {
                let j = self.occupied[(yy as u32 * w + xx as u32) as usize];
                if j != NO_AGENT && j as usize != i {
                    self.near.push(j);
                }
            }
        }
    }

    /// Whether agent `i` moving to `to` keeps the separation with every fixed move (among
    /// `near[base..]`, its neighbours, from separation 1 on).
    fn legal(&self, from: &[Cell], i: usize, to: Cell, base: usize) -> bool {
        let a = from[i];
        let clash = |j: u32| {
            let j = j as usize;
            j != NO_AGENT as usize && j != i && {
                let t = self.next[j];
                t != Cell::NONE && self.rule.conflict(self.grid, a, to, from[j], t)
            }
        };
        if self.no_rotations {
            let j = self.occupied[to.index()];
            if j != NO_AGENT && j as usize != i && self.deciding[j as usize] {
                return false;
            }
        }
        if self.follow_straight && to != a && self.turns_behind(from, i, to) {
            return false;
        }
        if self.local {
            !(clash(self.entering[to.index()])
                || clash(self.occupied[to.index()])
                || (to != a && clash(self.entering[a.index()])))
        } else {
            !self.near[base..].iter().any(|&j| clash(j))
        }
    }

    /// Whether agent `i` moving from its cell to `to` would follow, at a right angle, the
    /// occupant of `to`, whose move out is fixed.
    fn turns_behind(&self, from: &[Cell], i: usize, to: Cell) -> bool {
        let j = self.occupied[to.index()];
        j != NO_AGENT && j as usize != i && {
            let t = self.next[j as usize];
            t != Cell::NONE
                && t != to
                && self.grid.move_between(to, t) != self.grid.move_between(from[i], to)
        }
    }

    /// Decides agent `i`'s move (it is unfixed), never to `forbid`; false when it had to
    /// stay without a legal move of its own.
    fn decide(&mut self, from: &[Cell], i: usize, forbid: Cell) -> bool {
        let a = from[i];
        let base = self.near.len();
        self.collect_near(from, i);
        let end = self.near.len();
        // Candidates: the free targets of `a` its goal is reachable from, best first: the
        // next cell of its guide path, then by distance.
        let around = self.around(i, a);
        let guided = self.guide.as_ref().map_or(Cell::NONE, |g| g.next(i, a));
        let mut cand = [(0u64, Cell::NONE, 0u32); 5];
        let mut k = 0;
        for (&t, &d) in self.grid.steps(a).iter().zip(&around) {
            if t != Cell::NONE && d != DistanceTable::UNREACHABLE {
                let taken = u64::from(self.occupied[t.index()] != NO_AGENT && t != a);
                let key = if t == guided {
                    0
                } else {
                    1 + ((u64::from(d) << 16) | (taken << 12) | u64::from(self.tie[t.index()]))
                };
                cand[k] = (key, t, d);
                k += 1;
            }
        }
        let cand = &mut cand[..k];
        cand.sort_unstable_by_key(|&(key, _, _)| key);
        let swap = if self.local && k > 0 {
            self.swap_partner(from, i, cand[0].1)
        } else {
            NO_AGENT
        };
        if swap != NO_AGENT {
            // Back away first, so the partner can follow and the two pass where there is room.
            cand.reverse();
        }
        self.deciding[i] = true;
        let mut decided = false;
        let mut first = true;
        for (rank, &(_, u, d)) in cand.iter().enumerate() {
            if u == forbid || !self.legal(from, i, u, base) {
                continue;
            }
            // Asked to vacate (`forbid` is its own cell), an agent whose way out is blocked
            // may still clear that way for the next step; waiting must be no better for it
            // than the move, or clearing is not worth a wait.
            let clear = first && swap == NO_AGENT && (forbid == a || d < around[0]);
            first = false;
            if clear && self.head_on(from, i, u) && self.wait_and_clear(from, i, u, base) {
                decided = true;
                break;
            }
            self.fix(i, u);
            self.push_blocked(from, i, base, end);
            if self.legal(from, i, u, base) {
                decided = true;
                self.deciding[i] = false;
                if rank == 0 && swap != NO_AGENT {
                    self.pull(from, swap as usize, a);
                }
                break;
            }
            self.unfix(i);
            if clear && self.wait_and_clear(from, i, u, base) {
                decided = true;
                break;
            }
        }
        if !decided {
            self.fix(i, a);
        }
        self.deciding[i] = false;
        self.near.truncate(base);
        decided
    }

    /// From separation √½ on, an agent may enter an occupied cell only behind an occupant
    /// leaving straight ahead. When agent `i`'s first choice `u` is held by an agent that
    /// cannot leave that way (it fell back to waiting, or it meets `i` head on), `i` waits
    /// instead and the occupant leaves `u` in whatever legal direction suits it best, so
    /// that `u` is free next step: priority inheritance that vacates cells one step ahead
    /// (without it, a high-priority agent walks around every resting agent in its way, and
    /// two agents heading for each other's cells never pass). The waiting `i` stays on its
    /// cell, so an agent pushing `i` sees its move fail and tries its next cell.
    fn wait_and_clear(&mut self, from: &[Cell], i: usize, u: Cell, base: usize) -> bool {
        let a = from[i];
        let j = self.occupied[u.index()];
        if !self.no_following_undecided
            || u == a
            || j == NO_AGENT
            || self.deciding[j as usize]
            || (self.next[j as usize] != u && self.next[j as usize] != Cell::NONE)
            || self.clears == 0
            || !self.legal(from, i, a, base)
        {
            return false;
        }
        // Every clearing fixes one more wait; the budget bounds a step's work when clearings
        // re-decide agents that earlier clearings fixed.
        self.clears -= 1;
        if self.next[j as usize] == u {
            self.unfix(j as usize);
        }
        self.fix(i, a);
        self.deciding[i] = false;
        self.decide(from, j as usize, u);
        true
    }

    /// Whether agent `i` stepping onto `u` meets the undecided occupant of `u` head on: the
    /// occupant is heading for `i`'s cell. Pushing it straight ahead would only move the pair
    /// along in the same order (from separation √½ on, a pushed agent can only go straight),
    /// so the occupant must step aside while `i` waits.
    fn head_on(&mut self, from: &[Cell], i: usize, u: Cell) -> bool {
        let j = self.occupied[u.index()];
        if !self.no_following_undecided
            || j == NO_AGENT
            || j as usize == i
            || self.next[j as usize] != Cell::NONE
        {
            return false;
        }
        // `u` is the occupant's own cell and `from[i]` one of its neighbours: both kept.
        let here = self.around(j as usize, u)[0];
        self.dist_to_go(j as usize, from[i]) < here
    }

    /// Agent `i`'s distance to go from `c`: from the distances kept for it (see [`Around`])
    /// when `c` is among them — after a step every agent stands on or next to the cell it
    /// decided on — else from its table.
    #[inline]
    pub(super) fn dist_to_go(&self, i: usize, c: Cell) -> u32 {
        let kept = &self.around[i];
        if kept.at == c {
            return kept.dist[0];
        }
        if kept.at != Cell::NONE {
            let steps = self.grid.steps(kept.at);
            if let Some(k) = (1..5).find(|&k| steps[k] == c) {
                return kept.dist[k];
            }
        }
        self.dist[i].get(c)
    }

    /// Agent `i`'s distances to go from `a` and its neighbours, in [`Grid::steps`]' order:
    /// read from its table when it last decided elsewhere (see [`Around`]).
    #[inline]
    fn around(&mut self, i: usize, a: Cell) -> [u32; 5] {
        let kept = &mut self.around[i];
        if kept.at != a {
            let dist = self.dist[i];
            for (d, &t) in kept.dist.iter_mut().zip(self.grid.steps(a)) {
                *d = if t == Cell::NONE {
                    DistanceTable::UNREACHABLE
                } else {
                    dist.get(t)
                };
            }
            kept.at = a;
        }
        kept.dist
    }

    /// Makes every unfixed neighbour (`near[base..end]`) whose wait agent `i`'s fixed move
    /// forbids decide its move now: priority inheritance.
    fn push_blocked(&mut self, from: &[Cell], i: usize, base: usize, end: usize) {
        let (a, u) = (from[i], self.next[i]);
        if self.local {
            let j = self.occupied[u.index()];
            if j != NO_AGENT && j as usize != i && self.next[j as usize] == Cell::NONE {
                self.decide(from, j as usize, Cell::NONE);
            }
        } else {
            for q in base..end {
                let j = self.near[q] as usize;
                if self.next[j] == Cell::NONE
                    && self.rule.conflict(self.grid, a, u, from[j], from[j])
                {
                    self.decide(from, j, Cell::NONE);
                }
            }
        }
    }

    /// Whether the fixed step moves agents round a cycle of cells, each onto the cell of the
    /// next one, which moves on too. Every agent is walked along "enters the cell of" once.
    fn rotates(&mut self, from: &[Cell]) -> bool {
        self.mark.fill(0);
        for s in 0..from.len() {
            let walk = s as u32 + 1;
            let mut i = s;
            while self.mark[i] == 0 {
                self.mark[i] = walk;
                let t = self.next[i];
                let j = self.occupied[t.index()];
                if t == from[i] || j == NO_AGENT {
                    break;
                }
                if self.mark[j as usize] == walk {
                    return true;
                }
                i = j as usize;
            }
        }
        false
    }

    /// Whether the fixed step keeps the separation for every pair of agents.
    fn valid(&mut self, from: &[Cell]) -> bool {
        for i in 0..from.len() {
            let (a, to) = (from[i], self.next[i]);
            if self.local {
                // Two moves ending on one cell leave only one of them in `entering`; a pair
                // with `b = u` is checked here, its mirror `t = a` from the other agent.
                let j = self.occupied[to.index()];
                if self.entering[to.index()] != i as u32
                    || (j != NO_AGENT
                        && j as usize != i
                        && self
                            .rule
                            .conflict(self.grid, a, to, to, self.next[j as usize]))
                {
                    return false;
                }
            } else {
                self.near.clear();
                self.collect_near(from, i);
                for &j in &self.near {
                    let j = j as usize;
                    if j > i && self.rule.conflict(self.grid, a, to, from[j], self.next[j]) {
                        return false;
                    }
                }
            }
        }
        true
    }
}
