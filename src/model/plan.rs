//! A joint plan — one path per agent — and its three metrics (see
//! [the costs](crate::model#costs)).
//!
//! A path is just its cells, one per second; the moves are implied by
//! consecutive cells, an agent stays on its goal after its last cell, and every metric is a
//! pure function of the cells and the goals, so it is the same whichever solver made the plan
//! and however far a path is padded with goal waits.

use super::grid::Cell;
use super::instance::Instance;
use super::objective::Objective;

/// One path per agent, in the instance's agent order. `paths[i][t]` is agent `i`'s cell at
/// time `t`; past the end of its path an agent is on its last cell.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Default)]
pub struct Plan {
    /// The agents' paths.
    pub paths: Vec<Vec<Cell>>,
}

/// The three numbers reported for every solution (see [the costs](crate::model#costs)).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Metrics {
    /// The paper's cost: the total time agents spend outside their destinations (every step
    /// costs 1 except a wait on one's own goal). The metric every solver minimises.
    pub cost: u64,
    /// Classic sum of costs: for each agent the time from which it stays on its goal for
    /// good, summed.
    pub soc: u64,
    /// The time at which the last agent arrives for good.
    pub makespan: u64,
}

impl Plan {
    /// A plan from its paths.
    pub fn new(paths: Vec<Vec<Cell>>) -> Plan {
        Plan { paths }
    }

    /// Builds a plan from a sequence of joint states (`states[t][i]` is agent `i`'s cell at
    /// time `t`), the form joint-space solvers produce.
    pub fn from_joint_states<S: AsRef<[Cell]>>(states: &[S]) -> Plan {
        let n = states.first().map_or(0, |s| s.as_ref().len());
        let paths = (0..n)
            .map(|i| states.iter().map(|s| s.as_ref()[i]).collect())
            .collect();
        Plan { paths }
    }

    /// Number of agents.
    pub fn num_agents(&self) -> usize {
        self.paths.len()
    }

    /// The common horizon `T = max T_i` of the paths as given.
    pub fn horizon(&self) -> usize {
        self.paths
            .iter()
            .map(|p| p.len().saturating_sub(1))
            .max()
            .unwrap_or(0)
    }

    /// Agent `i`'s cell at time `t`, padding with its last cell. The path must not be empty.
    #[inline]
    pub fn at(&self, i: usize, t: usize) -> Cell {
        cell_at(&self.paths[i], t)
    }

    /// Removes the goal waits at the end of every path (they change no metric).
    pub fn trim(&mut self) {
        for p in &mut self.paths {
            trim_final_waits(p);
        }
    }

    /// The plan's value under `objective` for the given goals.
    pub fn objective(&self, objective: Objective, goals: &[Cell]) -> u64 {
        objective.plan_cost(&self.paths, goals)
    }

    /// All three metrics for `instance`. Assumes the plan has one non-empty path per agent
    /// ending on its goal (see [`crate::model::validate()`] to check that).
    pub fn metrics(&self, instance: &Instance) -> Metrics {
        let mut m = Metrics {
            cost: 0,
            soc: 0,
            makespan: 0,
        };
        for (p, a) in self.paths.iter().zip(instance.agents()) {
            m.cost += Objective::Cost.path_cost(p, a.goal);
            let arrival = Objective::Soc.path_cost(p, a.goal);
            m.soc += arrival;
            m.makespan = m.makespan.max(arrival);
        }
        m
    }
}

/// The cell of `path` at time `t`: past its end the agent rests on its last cell. The path
/// must not be empty.
#[inline(always)]
pub fn cell_at(path: &[Cell], t: usize) -> Cell {
    path[t.min(path.len() - 1)]
}

/// Removes the waits at the end of `path` (on its last cell): they change neither objective,
/// since an agent rests on its last cell anyway.
pub fn trim_final_waits(path: &mut Vec<Cell>) {
    while path.len() >= 2 && path[path.len() - 1] == path[path.len() - 2] {
        path.pop();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joint_states_transpose_into_paths() {
        let s = [[Cell(0), Cell(9)], [Cell(1), Cell(8)]];
        let plan = Plan::from_joint_states(&s);
        assert_eq!(
            plan.paths,
            vec![vec![Cell(0), Cell(1)], vec![Cell(9), Cell(8)]]
        );
        assert_eq!(plan.at(1, 7), Cell(8));
        assert_eq!(plan.horizon(), 1);
    }
}
