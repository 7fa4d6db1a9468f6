//! Multi-valued decision diagrams, reduced to what conflict classification needs: at which
//! times every optimal path of an agent (under its constraints) is on one single cell.
//!
//! After Boyarski et al., ICBS 2015: a conflict is *cardinal* for an agent when every
//! optimal path of that agent makes the conflicting move, i.e. when the set `S_t` of cells
//! that optimal paths occupy at time `t` is a singleton at both ends of the step (at `t + 1`
//! only, for a vertex constraint). `S_t` is computed by a forward pass of cheapest costs-to-come
//! over (cell, time), pruned by `g + h ≤ c*`, and a backward pass of costs-to-go: a state lies
//! on an optimal path iff the two add up to `c*`. Under `cost` waits on the goal are free, so
//! optimal paths of one cost can have many lengths; the passes run until every constraint is in
//! the past and only the goal is left, where the cost-to-go is the plain distance. Under `soc`
//! every optimal path arrives exactly at `c*`, and the diagram is the classic layered one.

use crate::model::{Cell, Objective};
use crate::search::spacetime::PathQuery;

use super::constraint::ConstraintTable;

/// Which times have a single cell in the agent's MDD. Beyond the stored times, the agent is
/// resting on its goal in every optimal path (a singleton).
#[derive(Clone, Debug, Default)]
pub struct Mdd {
    singleton: Vec<bool>,
    /// The number of (cell, time) states in the diagram.
    pub size: usize,
}

impl Mdd {
    /// Whether every optimal path is on the same cell at time `t`.
    #[inline]
    pub fn singleton(&self, t: usize) -> bool {
        self.singleton.get(t).copied().unwrap_or(true)
    }

    /// Widths: whether each time is a singleton, up to the last time stored.
    pub fn levels(&self) -> &[bool] {
        &self.singleton
    }
}

/// The MDD builder with its buffers.
#[derive(Default)]
pub struct MddBuilder {
    /// Per layer: (cell, cheapest cost to come).
    layers: Vec<Vec<(Cell, u32)>>,
    /// Cell → index in the layer being built or read, `u32::MAX` when absent.
    index: Vec<u32>,
    /// Costs to go of the layer after the current one, and of the current one.
    next_ctg: Vec<u32>,
    ctg: Vec<u32>,
}

impl MddBuilder {
    /// The MDD of `q`'s agent for optimal cost `cost` under its constraints `ct`.
    pub fn build(&mut self, q: &PathQuery<'_>, ct: &ConstraintTable, cost: u32) -> Mdd {
        let cells = q.grid.len();
        if self.index.len() < cells {
            self.index.resize(cells, u32::MAX);
        }
        for l in &mut self.layers {
            l.clear();
        }
        // From `base` on, the cost to go of a state in the diagram is its distance.
        let base = match q.objective {
            Objective::Cost => ct.free_from().max(ct.finish_min()),
            Objective::Soc => cost,
        } as usize;
        let h = |c: Cell| q.dist.get(c);
        self.layer(0).push((q.start, 0));
        let mut t = 0usize;
        // Forward: cheapest costs to come, pruned by g + h <= cost.
        loop {
            let done = {
                let l = &self.layers[t];
                t >= base && l.len() == 1 && l[0].0 == q.goal
            };
            // The second bound only guards against a wrong `cost`; it is never reached.
            if done || self.layers[t].is_empty() || t > base + cost as usize + cells {
                break;
            }
            let cur = std::mem::take(&mut self.layers[t]);
            let mut next = std::mem::take(self.layer(t + 1));
            for &(v, g) in &cur {
                for &w in q.grid.steps(v) {
                    if w == Cell::NONE || !ct.allows(v, w, t as u32) {
                        continue;
                    }
                    let g2 = g + q.objective.step_cost(q.goal, v, w);
                    if h(w) == u32::MAX || g2 + h(w) > cost {
                        continue;
                    }
                    let k = self.index[w.index()];
                    if k == u32::MAX {
                        self.index[w.index()] = next.len() as u32;
                        next.push((w, g2));
                    } else if next[k as usize].1 > g2 {
                        next[k as usize].1 = g2;
                    }
                }
            }
            for &(w, _) in &next {
                self.index[w.index()] = u32::MAX;
            }
            self.layers[t] = cur;
            self.layers[t + 1] = next;
            t += 1;
        }
        let last = t;
        // Backward: costs to go; a state is on an optimal path iff g + ctg == cost.
        let mut singleton = vec![false; last + 1];
        let mut size = 0;
        self.next_ctg.clear();
        for t in (0..=last).rev() {
            self.ctg.clear();
            let layer = &self.layers[t];
            if t >= base {
                self.ctg.extend(layer.iter().map(|&(v, _)| h(v)));
            } else {
                let next = &self.layers[t + 1];
                for (k, &(w, _)) in next.iter().enumerate() {
                    self.index[w.index()] = k as u32;
                }
                for &(v, _) in layer {
                    let mut best = u32::MAX;
                    for &w in q.grid.steps(v) {
                        if w == Cell::NONE || !ct.allows(v, w, t as u32) {
                            continue;
                        }
                        let k = self.index[w.index()];
                        if k != u32::MAX && self.next_ctg[k as usize] != u32::MAX {
                            let c = q.objective.step_cost(q.goal, v, w) + self.next_ctg[k as usize];
                            best = best.min(c);
                        }
                    }
                    self.ctg.push(best);
                }
                for &(w, _) in next {
                    self.index[w.index()] = u32::MAX;
                }
            }
            let mut on = 0;
            for (k, &(_, g)) in layer.iter().enumerate() {
                let c = self.ctg[k];
                if c != u32::MAX && g + c == cost {
                    on += 1;
                } else {
                    // Off every optimal path: no predecessor may route through it.
                    self.ctg[k] = u32::MAX;
                }
            }
            size += on;
            singleton[t] = on == 1;
            std::mem::swap(&mut self.ctg, &mut self.next_ctg);
        }
        Mdd { singleton, size }
    }

    fn layer(&mut self, t: usize) -> &mut Vec<(Cell, u32)> {
        while self.layers.len() <= t {
            self.layers.push(Vec::new());
        }
        &mut self.layers[t]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithms::cbs::constraint::Constraint;
    use crate::model::{DistanceTable, Grid, SeparationRule};
    use crate::search::spacetime::{Free, Mode, PathOutcome, PathPlanner};
    use crate::solver::{Settings, SolveContext, StopCheck};

    /// Plans `start → goal` on an open 3×2 grid under `constraints` and builds the MDD of the
    /// optimal cost; returns the path, its cost and the MDD.
    fn plan(
        start: (i64, i64),
        goal: (i64, i64),
        constraints: &[Constraint],
        objective: Objective,
    ) -> (Vec<Cell>, u32, Mdd) {
        let grid = Grid::new(3, 2, |_, _| true);
        let s = grid.cell_at(start.0, start.1).unwrap();
        let g = grid.cell_at(goal.0, goal.1).unwrap();
        let rule = SeparationRule::new(0.5);
        let dist = DistanceTable::new(&grid, g);
        let table = ConstraintTable::new(g, constraints);
        let q = PathQuery {
            grid: &grid,
            rule: &rule,
            dist: &dist,
            start: s,
            goal: g,
            objective,
            finish_min: 0,
            bound: u32::MAX,
            max_nodes: usize::MAX,
        };
        let inst = crate::model::Instance::from_coords(
            "t",
            std::sync::Arc::new(grid.clone()),
            &[([start.0, start.1], [goal.0, goal.1])],
            0.5,
        )
        .unwrap();
        let problem = crate::model::Problem::new(inst);
        let ctx = SolveContext::new(&problem, &Settings::default(), Default::default());
        let mut planner = PathPlanner::new();
        let mut stop = StopCheck::new(&ctx, None);
        let PathOutcome::Found { cost, .. } =
            planner.search(Mode::AStar, &q, &table, &Free, &mut stop)
        else {
            panic!("no path");
        };
        let path = planner.path.clone();
        let mdd = MddBuilder::default().build(&q, &table, cost);
        (path, cost, mdd)
    }

    #[test]
    fn a_straight_corridor_is_one_path() {
        let (_, cost, mdd) = plan((0, 0), (2, 0), &[], Objective::Cost);
        assert_eq!(cost, 2);
        assert!((0..10).all(|t| mdd.singleton(t)));
        // Two ways round a corner: the middle level has two cells.
        let (_, cost, mdd) = plan((0, 0), (1, 1), &[], Objective::Soc);
        assert_eq!(cost, 2);
        assert_eq!(mdd.levels(), &[true, false, true]);
    }

    #[test]
    fn a_later_constraint_on_the_goal_makes_the_agent_step_aside() {
        let goal = Cell(2); // (2, 0)
        let c = [Constraint::Vertex { cell: goal, t: 4 }];
        // Paper cost: arrive at 2, wait for free, step aside at 4 to (1,0) or (2,1), return.
        let (path, cost, mdd) = plan((0, 0), (2, 0), &c, Objective::Cost);
        assert_eq!((cost, path.len()), (4, 6));
        assert!(path[2] == goal && path[3] == goal && path[4] != goal && path[5] == goal);
        let singles: Vec<bool> = (0..7).map(|t| mdd.singleton(t)).collect();
        assert_eq!(singles, [true, true, true, true, false, true, true]);
        // Sum of arrival times: the agent may arrive for good only at 5.
        let (path, cost, _) = plan((0, 0), (2, 0), &c, Objective::Soc);
        assert_eq!((cost, path.len()), (5, 6));
        assert_eq!(crate::model::Objective::Soc.path_cost(&path, goal), 5);
    }
}
