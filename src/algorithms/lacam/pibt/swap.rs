//! PIBT's swap emulation (after lacam3's push and swap), below separation 1: two agents
//! that must pass each other in a corridor swap by one pulling the other along behind it to
//! the next branch, where they part.

use super::{NO_AGENT, Pibt};
use crate::model::Cell;

impl Pibt<'_> {
    /// The swap emulation of lacam3's PIBT (after push and swap), below separation 1: when
    /// agent `i`'s best cell `best` leads into a corridor where it and another agent must
    /// pass each other, the agent to pass — the one on `best`, or one behind `i` that `i`
    /// clears the way for — provided there is a branch ahead where the two can part.
    pub(super) fn swap_partner(&self, from: &[Cell], i: usize, best: Cell) -> u32 {
        let a = from[i];
        let j = self.occupied[best.index()];
        if j != NO_AGENT
            && j as usize != i
            && self.next[j as usize] == Cell::NONE
            && self.swap_required(i, j as usize, a, best)
            && self.swap_possible(best, a)
        {
            return j;
        }
        if best != a {
            for &u in &self.grid.steps(a)[1..] {
                if u == Cell::NONE {
                    continue;
                }
                let k = self.occupied[u.index()];
                if k != NO_AGENT
                    && from[k as usize] != best
                    && self.swap_required(k as usize, i, a, best)
                    && self.swap_possible(best, a)
                {
                    return k;
                }
            }
        }
        NO_AGENT
    }

    /// The exits of `v` other than `back`, not counting dead ends where an agent rests on its
    /// goal: how many, and one of them.
    fn exits(&self, v: Cell, back: Cell) -> (usize, Cell) {
        let (mut n, mut other) = (0, Cell::NONE);
        for &u in &self.grid.steps(v)[1..] {
            if u == Cell::NONE || u == back {
                continue;
            }
            let k = self.occupied[u.index()];
            let dead_end = self.grid.neighbors(u).count() == 1;
            if !(dead_end && k != NO_AGENT && self.dist_to_go(k as usize, u) == 0) {
                n += 1;
                other = u;
            }
        }
        (n, other)
    }

    /// Whether `pusher` (on `v_pusher`) heading through `puller` (on `v_puller`) down a
    /// corridor needs the two to swap: the corridor has no branch before the pusher's way
    /// and the puller's part.
    fn swap_required(&self, pusher: usize, puller: usize, v_pusher: Cell, v_puller: Cell) -> bool {
        let (mut v_pusher, mut v_puller) = (v_pusher, v_puller);
        let d = |c| self.dist_to_go(pusher, c);
        let dl = |c| self.dist_to_go(puller, c);
        // Where `v_puller` branches at once (most cells off corridors) the walk below ends
        // before it moves, and the answer needs no distance but to tell whether `v_pusher`
        // is the pusher's goal: the same answer as the walk's, without two reads from the
        // pusher's table — for a neighbour of the deciding agent the second is two cells
        // from where it last decided, a cache miss and often a step of its lazy table (at
        // 10 000 agents these reads were a fifth of the straight-following search).
        let first = self.exits(v_puller, v_pusher);
        if first.0 >= 2 {
            return v_pusher == self.dist[pusher].target() && dl(v_pusher) < dl(v_puller);
        }
        // The walk's first step reuses those exits.
        let mut known = Some(first);
        while d(v_puller) < d(v_pusher) {
            let (n, next) = known
                .take()
                .unwrap_or_else(|| self.exits(v_puller, v_pusher));
            if n >= 2 {
                return false;
            }
            if n == 0 {
                break;
            }
            v_pusher = v_puller;
            v_puller = next;
        }
        dl(v_pusher) < dl(v_puller) && (d(v_pusher) == 0 || d(v_puller) < d(v_pusher))
    }

    /// Whether backing away from `v_puller` through `v_pusher` reaches a branch where two
    /// agents can part.
    fn swap_possible(&self, v_pusher: Cell, v_puller: Cell) -> bool {
        let origin = v_pusher;
        let (mut v_pusher, mut v_puller) = (v_pusher, v_puller);
        for _ in 0..self.grid.len() {
            if v_puller == origin {
                return false;
            }
            let (n, next) = self.exits(v_puller, v_pusher);
            if n >= 2 {
                return true;
            }
            if n == 0 {
                return false;
            }
            v_pusher = v_puller;
            v_puller = next;
        }
        false
    }

    /// Hands cell `to` (just vacated) to the swap partner `j`, if it is still undecided, no
    /// one else enters `to`, and the move is legal with every fixed move.
    pub(super) fn pull(&mut self, from: &[Cell], j: usize, to: Cell) {
        if self.next[j] == Cell::NONE
            && self.entering[to.index()] == NO_AGENT
            && from[j] != to
            && self.grid.move_between(from[j], to).is_some()
            && self.legal(from, j, to, self.near.len())
        {
            self.fix(j, to);
        }
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::super::Pibt;
    use crate::model::{Cell, Grid, Instance, Problem, SeparationRule};

    /// `swap_required` as lacam3 defines it: walk down the corridor while the pusher gets
    /// nearer its goal, giving up at a branch.
    fn by_the_walk(p: &Pibt<'_>, pusher: usize, puller: usize, mut vp: Cell, mut vl: Cell) -> bool {
        let d = |c| p.dist_to_go(pusher, c);
        let dl = |c| p.dist_to_go(puller, c);
        while d(vl) < d(vp) {
            let (n, next) = p.exits(vl, vp);
            if n >= 2 {
                return false;
            }
            if n == 0 {
                break;
            }
            vp = vl;
            vl = next;
        }
        dl(vp) < dl(vl) && (d(vp) == 0 || d(vl) < d(vp))
    }

    /// The check that skips the walk where the puller's cell branches answers as the walk
    /// does, for every pair of agents and every pair of neighbouring cells of a map with
    /// open ground, corridors and dead ends, goals among them, with swaps required both at
    /// branching cells and down corridors.
    #[test]
    fn the_swap_check_answers_as_the_corridor_walk() {
        let rows = [
            "......@.@.",
            ".@@@@.@.@.",
            ".@......@.",
            ".@.@@@@.@.",
            "...@..@...",
            "@@.@..@@@.",
            "...@......",
        ];
        let grid = Arc::new(Grid::new(10, 7, |x, y| {
            rows[y as usize].as_bytes()[x as usize] == b'.'
        }));
        let agents = [
            ([0, 0], [2, 2]),
            ([9, 0], [7, 4]),
            ([0, 6], [4, 4]),
            ([9, 6], [0, 4]),
            ([5, 2], [7, 0]),
            ([2, 6], [9, 3]),
            ([0, 2], [5, 4]),
        ];
        let p = Problem::new(Instance::from_coords("swaps", grid.clone(), &agents, 0.5).unwrap());
        let rule = SeparationRule::new(0.5);
        let dist = (0..agents.len()).map(|i| p.distance(i)).collect();
        let pibt = Pibt::new(&grid, &rule, dist, None, false);
        let (mut required, mut branching_swaps, mut corridor_swaps) = (0, 0, 0);
        for pusher in 0..agents.len() {
            for puller in (0..agents.len()).filter(|&j| j != pusher) {
                for &vp in grid.free_cells() {
                    for &vl in grid.steps(vp)[1..].iter().filter(|&&c| c != Cell::NONE) {
                        let answer = pibt.swap_required(pusher, puller, vp, vl);
                        assert_eq!(
                            answer,
                            by_the_walk(&pibt, pusher, puller, vp, vl),
                            "pusher {pusher} on {vp:?}, puller {puller} on {vl:?}"
                        );
                        required += usize::from(answer);
                        // The two ways to a swap: from a branching cell, or down a corridor.
                        let branching = pibt.exits(vl, vp).0 >= 2;
                        branching_swaps += usize::from(answer && branching);
                        corridor_swaps += usize::from(answer && !branching && vp != p.goal(pusher));
                    }
                }
            }
        }
        assert!(
            required > 20 && branching_swaps > 0 && corridor_swaps > 0,
            "{required} {branching_swaps} {corridor_swaps}"
        );
    }
}
