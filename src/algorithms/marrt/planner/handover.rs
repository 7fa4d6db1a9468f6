//! How a restart hands its plans over: the plan to the goal vertex offered through the
//! [`Sharing`], shortened first by [`shortcut`], and a plan grafted into the tree as a branch
//! (warm starts and shortened plans).

use std::time::Instant;

use crate::model::{Cell, Objective, Plan};

use super::super::shortcut::shortcut;
use super::super::tree::{NONE, step_moves};
use super::{RrtStar, Sharing};

impl RrtStar<'_> {
    /// Hands over the plan to the goal vertex when it beats everything handed over so far
    /// and the share's bound; with `shortcut`, its shortened version too, grafted back into
    /// the tree so that the search continues from it.
    pub(super) fn offer_goal(&mut self, share: &mut Sharing<'_>) {
        if self.goal_vertex == NONE {
            return;
        }
        let c = self.tree.cost(self.goal_vertex) as u64;
        if c >= self.bound(share) {
            return;
        }
        self.path.clear();
        self.tree
            .path_to(self.problem.grid(), self.goal_vertex, &mut self.path);
        let states: Vec<&[Cell]> = self.path.chunks(self.n).collect();
        let plan = Plan::from_joint_states(&states);
        debug_assert_eq!(
            plan.objective(Objective::Cost, &self.problem.instance().goals()),
            c
        );
        let better = if self.cfg.shortcut {
            let t = Instant::now();
            let short = shortcut(self.problem, &plan);
            self.counters.shortcut_us += t.elapsed().as_micros() as u64;
            short.map(|s| {
                let sc = s.objective(Objective::Cost, &self.problem.instance().goals());
                *self.counters.shortcuts.get_or_insert(0) += 1;
                *self.counters.shortcut_gain.get_or_insert(0) += c - sc;
                (s, sc)
            })
        } else {
            None
        };
        self.hand_over(share, plan, c);
        if let Some((s, sc)) = better {
            self.graft(&s);
            self.hand_over(share, s, sc);
        }
    }

    fn hand_over(&mut self, share: &mut Sharing<'_>, plan: Plan, cost: u64) {
        self.offered = self.offered.min(cost);
        match share {
            Sharing::Live(ctx) => {
                ctx.offer(plan);
            }
            Sharing::Batch { found, .. } => *found = Some(plan),
        }
        if self.cfg.stop_at_first {
            self.stop.ctx().cancel();
        }
    }

    /// Inserts `plan`'s joint states, in order, as a branch from the root: each the child of
    /// the previous. A state already in the tree is re-hung under the branch when that is
    /// cheaper (no cycle: its descendants cost more than it), and the branch continues from
    /// it. Joint waits are dropped (they cannot lower the cost, and every remaining step is
    /// one of the plan's, so the branch stays valid).
    pub(super) fn graft(&mut self, plan: &Plan) {
        let grid = self.problem.grid();
        let n = self.n;
        let mut cur = 0u32;
        let mut state = vec![Cell(0); n];
        let mut prev: Vec<Cell> = self.tree.state(0).iter().map(|&c| Cell(c)).collect();
        let mut moves = Vec::with_capacity(n);
        let mut packed = vec![0u32; n];
        for t in 1..=plan.horizon() {
            for (i, s) in state.iter_mut().enumerate() {
                *s = plan.at(i, t);
            }
            if state == prev {
                continue;
            }
            for (p, s) in packed.iter_mut().zip(&state) {
                *p = s.0;
            }
            moves.clear();
            if step_moves(grid, &prev, &state, &mut moves).is_none() {
                return;
            }
            let step: u32 = (0..n)
                .map(|i| Objective::Cost.step_cost(Cell(self.goal[i]), prev[i], state[i]))
                .sum();
            let cost = self.tree.cost(cur) + step;
            cur = match self.tree.find(&packed) {
                Some(v) => {
                    if cost < self.tree.cost(v) {
                        self.tree.rewire(v, cur, cost, &moves);
                    }
                    v
                }
                None => {
                    let v = self.tree.add(&packed, cur, cost, &moves);
                    self.index.insert(grid, &packed);
                    v
                }
            };
            prev.copy_from_slice(&state);
        }
        if self.tree.state(cur) == self.goal.as_slice() {
            self.goal_vertex = cur;
        }
    }
}
