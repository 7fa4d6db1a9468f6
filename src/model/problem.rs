//! A [`Problem`]: an instance together with everything every solver derives from it.
//!
//! The derived data — the tabulated separation rule, one BFS distance table per agent, the
//! lower bound, whether some goal is unreachable — is shared, read-only, by every solver,
//! every restart and every thread; it is what OMPL calls the problem definition. Building it
//! is cheap up front (the rule and one labelling of the map's connected components, linear in
//! the map); each distance table is allocated the first time a solver asks for it and its BFS
//! grows only as far as the solvers read (see [`DistanceTable::lazy`]), so at a thousand
//! agents that work happens inside the timed solve, and only as much of it as the solve needs.

use std::sync::OnceLock;

use super::distance::DistanceTable;
use super::grid::{Cell, Grid, Halt, Halted};
use super::instance::Instance;
use super::separation::SeparationRule;

/// An instance with its derived tables. Logically immutable once built (tables appear and
/// grow on read, but a value once read never changes), `Send + Sync`.
#[derive(Clone, Debug)]
pub struct Problem {
    instance: Instance,
    rule: SeparationRule,
    distances: Vec<OnceLock<DistanceTable>>,
    lower_bound: OnceLock<Option<u64>>,
    unreachable: Option<usize>,
}

impl Problem {
    /// Derives what every solver needs of `instance`; the distance tables come later, on
    /// first read.
    pub fn new(instance: Instance) -> Problem {
        Problem::new_until(instance, Halt::NEVER).expect("never halted")
    }

    /// [`Problem::new`], polling `halt` while it labels the map's components.
    pub fn new_until(instance: Instance, halt: Halt<'_>) -> Result<Problem, Halted> {
        let comp = instance.grid().components_until(halt)?;
        let unreachable = instance
            .agents()
            .iter()
            .position(|a| comp[a.start.index()] != comp[a.goal.index()]);
        Ok(Problem {
            rule: SeparationRule::new(instance.separation()),
            distances: (0..instance.num_agents())
                .map(|_| OnceLock::new())
                .collect(),
            lower_bound: OnceLock::new(),
            instance,
            unreachable,
        })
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

    /// Agent `i`'s distance-to-goal table, allocated on the first call and grown by its reads
    /// (a lazy search from the goal aimed at the agent's start, where the lower bound and the
    /// solvers read first: [`DistanceTable::lazy_toward`]). Hot loops should hold on to the
    /// reference.
    #[inline]
    pub fn distance(&self, i: usize) -> &DistanceTable {
        self.distances[i].get_or_init(|| {
            let grid = self.instance.grid_arc().clone();
            DistanceTable::lazy_toward(grid, self.goal(i), self.start(i))
        })
    }

    /// Whether agent `i`'s table has been asked for yet.
    pub fn has_distance(&self, i: usize) -> bool {
        self.distances[i].get().is_some()
    }

    /// All agents' distance-to-goal tables, allocating those not asked for yet.
    pub fn distances(&self) -> Vec<&DistanceTable> {
        (0..self.num_agents()).map(|i| self.distance(i)).collect()
    }

    /// The lower bound (see [the costs](crate::model#costs)): the sum of the agents'
    /// single-agent distances (grows every table as far as its agent's start on the first
    /// call). `None` when the problem is infeasible.
    pub fn lower_bound(&self) -> Option<u64> {
        *self.lower_bound.get_or_init(|| match self.unreachable {
            Some(_) => None,
            None => Some(
                (0..self.num_agents())
                    .map(|i| self.distance(i).get(self.start(i)) as u64)
                    .sum(),
            ),
        })
    }

    /// [`Problem::lower_bound`], unless `stop` says so first: growing a thousand tables on a
    /// large map can outlast a short time limit, and a solve must end on time. `stop` is
    /// polled before each table and every [`crate::model::distance::GROW_CHUNK`] cells of a
    /// table's growth ([`DistanceTable::get_unless`]), so one table across a 4096×4096 map
    /// does not outlast it either; a solve passes its termination check. `None` when it said
    /// stop (nothing is cached then; the tables grown so far stay grown).
    pub fn lower_bound_unless(&self, mut stop: impl FnMut() -> bool) -> Option<Option<u64>> {
        if let Some(&lb) = self.lower_bound.get() {
            return Some(lb);
        }
        if self.unreachable.is_none() {
            for i in 0..self.num_agents() {
                self.distance(i).get_unless(self.start(i), &mut stop)?;
            }
        }
        Some(self.lower_bound())
    }

    /// The lower bound if it has been computed, without computing it.
    pub fn known_lower_bound(&self) -> Option<Option<u64>> {
        self.lower_bound.get().copied()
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Agent;

    #[test]
    fn tables_appear_on_first_read_and_agree_with_a_fresh_bfs() {
        // . . @ .
        // . . @ .
        let grid = Grid::new(4, 2, |x, _| x != 2);
        let c = |x, y| grid.cell_at(x, y).unwrap();
        let agents = vec![
            Agent {
                start: c(0, 0),
                goal: c(1, 1),
            },
            Agent {
                start: c(1, 0),
                goal: c(0, 1),
            },
        ];
        let p = Problem::new(
            Instance::new("t", std::sync::Arc::new(grid.clone()), agents, 0.8).unwrap(),
        );
        assert!(!p.has_distance(0) && !p.has_distance(1));
        assert_eq!(p.distance(1), &DistanceTable::new(&grid, c(0, 1)));
        assert!(!p.has_distance(0) && p.has_distance(1));
        assert_eq!(p.lower_bound(), Some(2 + 2));
        assert!(p.has_distance(0));
        assert_eq!(p.unreachable_agent(), None);
    }

    #[test]
    fn the_lower_bound_gives_up_when_told_to_stop_and_is_then_unknown() {
        let grid = Grid::new(3, 3, |_, _| true);
        let c = |x, y| grid.cell_at(x, y).unwrap();
        let agents = vec![Agent {
            start: c(0, 0),
            goal: c(2, 2),
        }];
        let p = Problem::new(Instance::new("t", std::sync::Arc::new(grid), agents, 0.8).unwrap());
        assert_eq!(p.lower_bound_unless(|| true), None);
        assert_eq!(p.known_lower_bound(), None);
        assert_eq!(p.lower_bound_unless(|| false), Some(Some(4)));
        assert_eq!(p.known_lower_bound(), Some(Some(4)));
        // Once known it is not given up again.
        assert_eq!(p.lower_bound_unless(|| true), Some(Some(4)));
    }

    #[test]
    fn a_goal_in_another_component_is_unreachable_without_any_bfs() {
        let grid = Grid::new(4, 1, |x, _| x != 2);
        let c = |x| grid.cell_at(x, 0).unwrap();
        let agents = vec![
            Agent {
                start: c(0),
                goal: c(1),
            },
            Agent {
                start: c(1),
                goal: c(3),
            },
        ];
        let p = Problem::new(Instance::new("t", std::sync::Arc::new(grid), agents, 0.8).unwrap());
        assert_eq!(p.unreachable_agent(), Some(1));
        assert!(!p.has_distance(0) && !p.has_distance(1));
        assert_eq!(p.lower_bound(), None);
    }

    #[test]
    fn the_lower_bound_polls_its_stop_inside_one_tables_growth() {
        // One agent at the two ends of a 512×512 serpentine (walls on the odd rows, each with
        // one gap, at alternate ends): its table's search to the start expands every cell,
        // far more than one chunk, so `stop` is polled between chunks, not only between
        // tables (an open map no longer does: the search aimed at the start goes straight).
        let grid = Grid::new(512, 512, |x, y| {
            y % 2 == 0 || (y % 4 == 1 && x == 511) || (y % 4 == 3 && x == 0)
        });
        let c = |x, y| grid.cell_at(x, y).unwrap();
        let agents = vec![Agent {
            start: c(0, 510),
            goal: c(0, 0),
        }];
        let bound = DistanceTable::new(&grid, c(0, 0)).get(c(0, 510));
        assert!(bound as usize > 8 * crate::model::distance::GROW_CHUNK);
        let p = Problem::new(Instance::new("t", std::sync::Arc::new(grid), agents, 0.8).unwrap());
        let mut polls = 0;
        assert_eq!(
            p.lower_bound_unless(|| {
                polls += 1;
                polls == 3
            }),
            None
        );
        assert_eq!(polls, 3, "stopped at the third poll, inside the table");
        assert!(!p.distance(0).is_complete());
        let mut polls = 0;
        assert_eq!(
            p.lower_bound_unless(|| {
                polls += 1;
                false
            }),
            Some(Some(u64::from(bound)))
        );
        assert!(
            polls >= bound as usize / crate::model::distance::GROW_CHUNK - 3,
            "{polls}"
        );
    }
}
