//! PIBT's steps on hand-made configurations: refusing right-angle following below √½.

use std::sync::Arc;

use super::Pibt;
use crate::model::{Cell, DistanceTable, Grid, Instance, Problem, SeparationRule};
use crate::rng::rng_for;

/// On an empty 3 × 3 grid, agent 0 on the centre heads down and agent 1, left of it, heads
/// right through the centre. Agent 0 decides first and leaves downwards; under the classic
/// rule agent 1 follows it into the centre at a right angle, which from √½ on is refused;
/// with `follow_straight` it is refused under the classic rule too.
#[test]
fn follow_straight_refuses_to_enter_behind_an_agent_turning_away() {
    let grid = Arc::new(Grid::new(3, 3, |_, _| true));
    let agents = [([1, 1], [1, 2]), ([0, 1], [2, 1])];
    let p = Problem::new(Instance::from_coords("turn", grid.clone(), &agents, 0.5).unwrap());
    let classic = SeparationRule::new(0.5);
    let cell = |x, y| grid.cell_at(x, y).unwrap();
    let centre = cell(1, 1);
    let from = [centre, cell(0, 1)];
    let step = |straight: bool| {
        let dist = (0..2).map(|i| p.distance(i)).collect();
        let mut pibt = Pibt::new(&grid, &classic, dist, None, true).follow_straight(straight);
        let mut out = Vec::new();
        let mut rng = rng_for(1, &[0]);
        assert!(pibt.step(&from, &[0, 1], &[], &mut rng, &mut out));
        assert_eq!(out[0], cell(1, 2), "agent 0 takes its goal");
        out[1]
    };
    assert_eq!(
        step(false),
        centre,
        "the classic rule lets agent 1 follow round the turn"
    );
    let next = step(true);
    assert_ne!(next, centre, "agent 1 may not follow at a right angle");
    assert_ne!(next, Cell::NONE);
}

/// PIBT's kept copies of the agents' distances (`Around`) answer as the tables do, for
/// every agent and every cell, after steps that moved and rested agents, on a map with
/// obstacles where some cells are unreachable.
#[test]
fn kept_distances_answer_as_the_tables_do() {
    // (4, 4) is free but walled in: unreachable from everywhere else.
    let rows = ["..@..", ".@...", "...@.", "@...@", "..@@."];
    let grid = Arc::new(Grid::new(5, 5, |x, y| {
        rows[y as usize].as_bytes()[x as usize] == b'.'
    }));
    let agents = [
        ([0, 0], [3, 3]),
        ([4, 0], [0, 2]),
        ([2, 3], [3, 0]),
        ([1, 4], [4, 1]),
    ];
    let p = Problem::new(Instance::from_coords("kept", grid.clone(), &agents, 0.5).unwrap());
    let rule = SeparationRule::new(0.5);
    let dist: Vec<_> = (0..agents.len()).map(|i| p.distance(i)).collect();
    let mut pibt = Pibt::new(&grid, &rule, dist.clone(), None, false);
    let mut rng = rng_for(7, &[0]);
    let mut from: Vec<Cell> = (0..agents.len()).map(|i| p.start(i)).collect();
    let mut out = Vec::new();
    let order: Vec<u32> = (0..agents.len() as u32).collect();
    let mut moved = 0;
    for _ in 0..6 {
        assert!(pibt.step(&from, &order, &[], &mut rng, &mut out));
        moved += from.iter().zip(&out).filter(|(a, b)| a != b).count();
        for (i, d) in dist.iter().enumerate() {
            for c in (0..grid.len() as u32).map(Cell) {
                assert_eq!(pibt.dist_to_go(i, c), d.get(c), "agent {i}, cell {c:?}");
            }
        }
        from.clone_from(&out);
    }
    assert!(moved > 0, "the steps moved agents");
    let walled = grid.cell_at(4, 4).unwrap();
    assert_eq!(pibt.dist_to_go(0, walled), DistanceTable::UNREACHABLE);
}
