//! The objective a solver minimises, and the one place its step cost is defined.
//!
//! Both objectives are sums over agents of per-step costs, so every search, tree and metric
//! asks [`Objective::step_cost`] for one agent-step and [`Objective::path_cost`] for a
//! path; nothing else in the crate writes the cost rule.
//!
//! - **`cost`** (the paper's): the total time agents spend outside their destinations. Every
//!   agent-step costs 1, except a wait on the agent's own destination, which is free — also
//!   when the agent leaves the destination again later.
//! - **`soc`** (the classic sum of costs): for each agent, the time from which it stays on
//!   its destination for good. Every step up to that time costs 1, including waits on the
//!   destination before the agent leaves it again.

use super::grid::Cell;

/// What a solver minimises.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Objective {
    /// The paper's cost: time spent outside the destination.
    #[default]
    Cost,
    /// The classic sum of arrival times. Only solvers that say so support it.
    Soc,
}

crate::choice::choices!(Objective, "an objective", { Cost => "cost", Soc => "soc" });

impl Objective {
    /// The cost of one agent-step `from → to` for an agent whose destination is `goal`.
    ///
    /// Under `soc` a step costs 1 whatever it is; the free trailing waits on the destination
    /// are the ones a path does not contain (paths end on arrival, see [`Objective::path_cost`]).
    #[inline(always)]
    pub fn step_cost(self, goal: Cell, from: Cell, to: Cell) -> u32 {
        match self {
            Objective::Cost => u32::from(!(from == goal && to == goal)),
            Objective::Soc => 1,
        }
    }

    /// One agent's share of the objective for `path` (one cell per second; the agent rests on
    /// its last cell afterwards, which is its destination in a valid plan).
    pub fn path_cost(self, path: &[Cell], goal: Cell) -> u64 {
        match self {
            Objective::Cost => path
                .windows(2)
                .map(|w| u64::from(self.step_cost(goal, w[0], w[1])))
                .sum(),
            Objective::Soc => match path.iter().rposition(|&c| c != goal) {
                Some(t) => t as u64 + 1,
                None => 0,
            },
        }
    }

    /// The objective of a whole plan: the sum of [`Objective::path_cost`] over agents.
    pub fn plan_cost<P: AsRef<[Cell]>>(self, paths: &[P], goals: &[Cell]) -> u64 {
        paths
            .iter()
            .zip(goals)
            .map(|(p, &g)| self.path_cost(p.as_ref(), g))
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wait_on_the_goal_is_free_only_under_cost() {
        let g = Cell(5);
        // Arrive at t=2, wait twice, step off and back, wait.
        let p = [Cell(3), Cell(4), g, g, g, Cell(6), g, g];
        assert_eq!(Objective::Cost.path_cost(&p, g), 4);
        assert_eq!(Objective::Soc.path_cost(&p, g), 6);
        assert_eq!(Objective::Cost.path_cost(&[Cell(1), Cell(1), g], g), 2);
        assert_eq!(Objective::Soc.path_cost(&[g], g), 0);
        assert_eq!(Objective::Cost.step_cost(g, g, g), 0);
        assert_eq!(Objective::Soc.step_cost(g, g, g), 1);
    }

    #[test]
    fn names_round_trip() {
        for o in Objective::ALL {
            assert_eq!(o.name().parse::<Objective>(), Ok(o));
        }
        assert!("makespan".parse::<Objective>().is_err());
    }
}
