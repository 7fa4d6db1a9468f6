//! The group search around other groups' fixed paths (ID's and OA's building block), checked
//! against an independent time-expanded Dijkstra written here.

mod common;

use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use marrt::search::joint::{Budget, Expansion, GroupOutcome, GroupQuery, GroupSearch};
use marrt::search::spacetime::PathTable;
use marrt::{Cell, Instance, Plan, Problem, Settings, SolveContext, validate};

use common::too_close;

/// The optimal cost of moving `group` from its starts to its goals without conflicting with
/// `fixed` paths, by Dijkstra over (cells, time clamped to when the fixed paths end).
fn reference(inst: &Instance, group: &[usize], fixed: &[Vec<Cell>]) -> Option<u64> {
    let g = inst.grid();
    let sep = inst.separation();
    let horizon = fixed.iter().map(|p| p.len() - 1).max().unwrap_or(0);
    let at = |p: &Vec<Cell>, t: usize| p[t.min(p.len() - 1)];
    let goals: Vec<Cell> = group.iter().map(|&a| inst.agents()[a].goal).collect();
    let start: Vec<Cell> = group.iter().map(|&a| inst.agents()[a].start).collect();
    let mut dist: HashMap<(Vec<Cell>, usize), u64> = HashMap::new();
    let mut heap = BinaryHeap::new();
    dist.insert((start.clone(), 0), 0);
    heap.push(Reverse((0u64, start, 0usize)));
    while let Some(Reverse((c, cells, t))) = heap.pop() {
        if dist[&(cells.clone(), t)] < c {
            continue;
        }
        if t == horizon && cells == goals {
            return Some(c);
        }
        let k = cells.len();
        'joint: for code in 0..5usize.pow(k as u32) {
            let mut next = Vec::new();
            let mut cost = 0;
            let mut code = code;
            for i in 0..k {
                let m = marrt::Move::ALL[code % 5];
                code /= 5;
                let Some(to) = g.step(cells[i], m) else {
                    continue 'joint;
                };
                cost += u64::from(!(cells[i] == goals[i] && to == goals[i]));
                next.push(to);
            }
            for i in 0..k {
                for j in 0..i {
                    if too_close(g, cells[i], next[i], cells[j], next[j], sep) {
                        continue 'joint;
                    }
                }
                for p in fixed {
                    if too_close(g, cells[i], next[i], at(p, t), at(p, t + 1), sep) {
                        continue 'joint;
                    }
                }
            }
            let key = (next, (t + 1).min(horizon));
            if dist.get(&key).is_none_or(|&d| c + cost < d) {
                dist.insert(key.clone(), c + cost);
                heap.push(Reverse((c + cost, key.0, key.1)));
            }
        }
    }
    None
}

fn settings() -> Settings {
    Settings {
        time_limit: Duration::from_secs(5),
        ..Settings::default()
    }
}

/// Plans `group` around the other agents' shortest paths (which may conflict among
/// themselves — they are only constraints) and checks the answer.
fn check(inst: &Instance, group: &[usize], expansion: Expansion) -> Option<u64> {
    let problem = Problem::new(inst.clone());
    if problem.is_trivially_infeasible() {
        return None;
    }
    let others: Vec<usize> = (0..inst.num_agents())
        .filter(|a| !group.contains(a))
        .collect();
    let fixed: Vec<Vec<Cell>> = others
        .iter()
        .map(|&a| {
            problem
                .distance(a)
                .shortest_path(inst.grid(), problem.start(a))
                .unwrap()
        })
        .collect();
    let mut hard = PathTable::new(problem.grid(), problem.rule());
    for (k, p) in fixed.iter().enumerate() {
        hard.insert(k, p);
    }
    let soft = PathTable::new(problem.grid(), problem.rule());
    let ctx = SolveContext::new(&problem, &settings(), Arc::new(AtomicBool::new(false)));
    let mut budget = Budget::new(&ctx, None);
    let mut search = GroupSearch::new(&problem);
    let query = GroupQuery {
        agents: group,
        expansion,
        cost_cap: None,
        node_cap: 1_000_000,
    };
    let outcome = search.search(&query, &hard, &soft, &mut budget);
    let expected = reference(inst, group, &fixed);
    match outcome {
        GroupOutcome::Found(f) => {
            assert_eq!(Some(f.cost), expected, "{} group {group:?}", inst.name());
            // The group's paths with the fixed ones form a plan the validator accepts, as
            // far as the group is concerned: check each group agent against everything.
            let mut paths = vec![Vec::new(); inst.num_agents()];
            for (j, &a) in group.iter().enumerate() {
                paths[a] = f.paths[j].clone();
            }
            for (p, &a) in fixed.iter().zip(&others) {
                paths[a] = p.clone();
            }
            let plan = Plan::new(paths);
            let horizon = plan.horizon();
            for &a in group {
                for b in 0..inst.num_agents() {
                    if a == b || (group.contains(&b) && b < a) {
                        continue;
                    }
                    for t in 0..horizon {
                        assert!(
                            !too_close(
                                inst.grid(),
                                plan.at(a, t),
                                plan.at(a, t + 1),
                                plan.at(b, t),
                                plan.at(b, t + 1),
                                inst.separation()
                            ),
                            "{}: agents {a} and {b} conflict at {t}",
                            inst.name()
                        );
                    }
                }
            }
            // Alone, the group's plan is valid and costs what the search says.
            let sub = Instance::new(
                "sub",
                inst.grid_arc().clone(),
                group.iter().map(|&a| inst.agents()[a]).collect(),
                inst.separation(),
            )
            .unwrap();
            let m = validate(&sub, &Plan::new(f.paths.clone())).unwrap();
            assert_eq!(m.cost, f.cost);
            Some(f.cost)
        }
        GroupOutcome::Exhausted => {
            assert_eq!(expected, None, "{} group {group:?}", inst.name());
            None
        }
        other => panic!("{}: {other:?}", inst.name()),
    }
}

#[test]
fn one_agent_around_fixed_paths_matches_time_expanded_dijkstra() {
    let mut found = 0;
    let mut detours = 0;
    for inst in common::small_instances(80, 21) {
        if inst.num_agents() < 2 {
            continue;
        }
        let p = Problem::new(inst.clone());
        for expansion in [Expansion::Decomposed, Expansion::Joint] {
            if let Some(c) = check(&inst, &[0], expansion) {
                found += 1;
                detours += (c > p.distance(0).get(p.start(0)) as u64) as usize;
            }
        }
    }
    eprintln!("{found} plans, {detours} longer than the shortest path");
    assert!(
        found >= 40 && detours >= 4,
        "{found} plans, {detours} detours"
    );
}

#[test]
fn two_agents_around_fixed_paths_match_time_expanded_dijkstra() {
    let mut found = 0;
    for inst in common::small_instances(120, 33) {
        if inst.num_agents() < 3 || inst.grid().free_cells().len() > 50 {
            continue;
        }
        for expansion in [Expansion::Decomposed, Expansion::Joint] {
            found += check(&inst, &[0, 2], expansion).is_some() as usize;
        }
    }
    eprintln!("{found} group plans");
    assert!(found >= 10, "{found} group plans");
}

#[test]
fn a_hard_path_through_the_goal_forces_a_step_aside() {
    // Agent 0 starts on its goal in the middle of a corridor with one pocket below it; agent
    // 1's fixed path runs along the corridor and is on the goal at t = 2.
    //   . . . . .
    //   @ @ . @ @
    let g = Arc::new(marrt::Grid::new(5, 2, |x, y| y == 0 || x == 2));
    let agents = [([2, 0], [2, 0]), ([0, 0], [4, 0])];
    // At 0.5, right-angle passes are allowed: agent 0 waits on its goal (free), steps into
    // the pocket as agent 1 enters the goal cell, and steps back as it leaves: cost 2.
    let inst = Instance::from_coords("cross", g.clone(), &agents, 0.5).unwrap();
    assert_eq!(check(&inst, &[0], Expansion::Decomposed), Some(2));
    // At 0.8 they are not: agent 0 must be in the pocket before agent 1 enters and may
    // come back only after agent 1 is a full step away: down, wait, wait, up — cost 4.
    let inst = Instance::from_coords("cross", g, &agents, 0.8).unwrap();
    assert_eq!(check(&inst, &[0], Expansion::Decomposed), Some(4));
    assert_eq!(check(&inst, &[0], Expansion::Joint), Some(4));
}
