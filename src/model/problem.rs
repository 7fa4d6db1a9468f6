//! A [`Problem`]: an instance together with everything every solver derives from it once.
//!
//! The per-instance precomputation (the tabulated separation rule, one BFS
//! distance table per agent, the lower bound, whether some goal is unreachable) is done once
//! when the problem is built and then shared, read-only, by every solver, every restart and
//! every thread. It is what OMPL calls the problem definition.

use super::distance::DistanceTable;
use super::grid::{Cell, Grid};
use super::instance::Instance;
use super::separation::SeparationRule;

/// An instance with its derived tables. Immutable, `Send + Sync`.
#[derive(Clone, Debug)]
pub struct Problem {
    instance: Instance,
    rule: SeparationRule,
    distances: Vec<DistanceTable>,
    lower_bound: Option<u64>,
    unreachable: Option<usize>,
}

impl Problem {
    /// Derives the tables of `instance`: one BFS per agent.
    pub fn new(instance: Instance) -> Problem {
        let grid = instance.grid();
        let distances: Vec<DistanceTable> = instance
            .agents()
            .iter()
            .map(|a| DistanceTable::new(grid, a.goal))
            .collect();
        let unreachable = instance
            .agents()
            .iter()
            .zip(&distances)
            .position(|(a, d)| !d.reaches(a.start));
        let lower_bound = match unreachable {
            Some(_) => None,
            None => Some(
                instance
                    .agents()
                    .iter()
                    .zip(&distances)
                    .map(|(a, d)| d.get(a.start) as u64)
                    .sum(),
            ),
        };
        Problem {
            rule: SeparationRule::new(instance.separation()),
            instance,
            distances,
            lower_bound,
            unreachable,
        }
    }

    /// The instance.
    pub fn instance(&self) -> &Instance {
        &self.instance
    }

    /// The map.
    pub fn grid(&self) -> &Grid {
        self.instance.grid()
    }

    /// Number of agents.
    pub fn num_agents(&self) -> usize {
        self.instance.num_agents()
    }

    /// Agent `i`'s start.
    #[inline]
    pub fn start(&self, i: usize) -> Cell {
        self.instance.agents()[i].start
    }

    /// Agent `i`'s goal.
    #[inline]
    pub fn goal(&self, i: usize) -> Cell {
        self.instance.agents()[i].goal
    }

    /// The tabulated separation rule.
    pub fn rule(&self) -> &SeparationRule {
        &self.rule
    }

    /// Agent `i`'s distance-to-goal table.
    #[inline]
    pub fn distance(&self, i: usize) -> &DistanceTable {
        &self.distances[i]
    }

    /// All agents' distance-to-goal tables.
    pub fn distances(&self) -> &[DistanceTable] {
        &self.distances
    }

    /// The lower bound (see [the costs](crate::model#costs)): the sum of the agents' single-agent distances. `None` when the
    /// problem is infeasible.
    pub fn lower_bound(&self) -> Option<u64> {
        self.lower_bound
    }

    /// The first agent whose goal cannot be reached from its start, if any: then no plan
    /// exists and every solver answers `infeasible` at once.
    pub fn unreachable_agent(&self) -> Option<usize> {
        self.unreachable
    }

    /// Whether some agent's goal is unreachable.
    pub fn is_trivially_infeasible(&self) -> bool {
        self.unreachable.is_some()
    }
}
