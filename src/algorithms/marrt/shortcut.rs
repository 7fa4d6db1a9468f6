//! Per-agent shortcutting of a joint plan under the separation rule: the post-processing
//! step applied to every new best plan of MA-RRT\* (`shortcut=true`), reported separately in
//! `stats` (`shortcut_gain`, `shortcut_ms`).
//!
//! Greedy joint steering makes agents detour (each agent walks towards its component of a
//! random sample) and loop back. With the other agents' paths fixed, one agent's path is
//! shortened in two ways: it *heads home* from some time `a` — its path up to `a`, then
//! greedily downhill on its BFS table to its goal, waiting a second where every downhill step
//! would break the separation, then rest — or it *cuts a loop* — from a cell it visits again
//! at time `b`, it skips to what it did after `b`, the rest of its path moved earlier.
//! Candidates go cheapest lower bound first; each is checked against every other agent for
//! every second under the separation rule (an agent rests on its last cell), and the cheapest
//! that passes replaces the path. Agents are visited in turn until a whole pass changes nothing. A plan
//! only ever gets cheaper and stays valid, so the tree can take it back as a branch.

use crate::model::{Cell, Objective, Plan, Problem, cell_at, trim_final_waits};
use crate::search::conflicts::separated_from_all;

/// Passes over the agents at most: a pass that changes nothing ends it sooner.
const MAX_PASSES: usize = 8;

/// A cheaper candidate for one agent's path.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Cut {
    /// Up to time `a`, then a shortest path home.
    Home(usize),
    /// Up to time `a`, then what followed time `b` (`path[a] == path[b]`).
    Loop(usize, usize),
}

/// The shortened plan, or `None` when no agent's path could be shortened.
pub fn shortcut(problem: &Problem, plan: &Plan) -> Option<Plan> {
    let n = problem.num_agents();
    let mut paths: Vec<Vec<Cell>> = (0..n)
        .map(|i| {
            let mut p: Vec<Cell> = (0..=plan.horizon()).map(|t| plan.at(i, t)).collect();
            trim_final_waits(&mut p);
            p
        })
        .collect();
    let mut changed = false;
    let mut cands: Vec<(u64, Cut)> = Vec::new();
    let mut q: Vec<Cell> = Vec::new();
    for _ in 0..MAX_PASSES {
        let mut pass = false;
        for i in 0..n {
            if improve(problem, &mut paths, i, &mut cands, &mut q) {
                pass = true;
            }
        }
        changed |= pass;
        if !pass {
            break;
        }
    }
    changed.then(|| Plan::new(paths))
}

/// Replaces agent `i`'s path by its cheapest candidate that keeps the separation; true if so.
fn improve(
    problem: &Problem,
    paths: &mut [Vec<Cell>],
    i: usize,
    cands: &mut Vec<(u64, Cut)>,
    q: &mut Vec<Cell>,
) -> bool {
    let goal = problem.goal(i);
    let dist = problem.distance(i);
    let p = &paths[i];
    let cost = Objective::Cost.path_cost(p, goal);
    if cost == u64::from(dist.get(p[0])) {
        return false;
    }
    // prefix[t]: the cost of p[..=t].
    let mut prefix = Vec::with_capacity(p.len());
    prefix.push(0u64);
    for w in p.windows(2) {
        let last = *prefix.last().unwrap();
        prefix.push(last + u64::from(Objective::Cost.step_cost(goal, w[0], w[1])));
    }
    cands.clear();
    for a in 0..p.len() {
        let c = prefix[a] + u64::from(dist.get(p[a]));
        if c < cost {
            cands.push((c, Cut::Home(a)));
        }
        // The last later visit of the same cell: the longest loop from `a`.
        if let Some(b) = p.iter().rposition(|&x| x == p[a]).filter(|&b| b > a) {
            let c = cost - (prefix[b] - prefix[a]);
            if c < cost {
                cands.push((c, Cut::Loop(a, b)));
            }
        }
    }
    cands.sort_unstable();
    let mut best = cost;
    let mut best_path: Option<Vec<Cell>> = None;
    for &(lb, cut) in cands.iter() {
        if lb >= best {
            break;
        }
        q.clear();
        match cut {
            Cut::Home(a) => {
                q.extend_from_slice(&p[..=a]);
                if !walk_home(problem, paths, i, q, prefix[a], best) {
                    continue;
                }
            }
            Cut::Loop(a, b) => {
                q.extend_from_slice(&p[..=a]);
                q.extend_from_slice(&p[b + 1..]);
            }
        }
        trim_final_waits(q);
        let c = Objective::Cost.path_cost(q, goal);
        if c < best && separated_from_all(problem.grid(), problem.rule(), q, paths, i) {
            best = c;
            best_path = Some(q.clone());
        }
    }
    match best_path {
        Some(b) => {
            paths[i] = b;
            true
        }
        None => false,
    }
}

/// Extends `q` (agent `i`'s path so far, of cost `cost`) greedily downhill to the goal: at each
/// second the first downhill step in [`crate::model::Move::ALL`] order that keeps the separation
/// with every other agent, else a wait, else failure. Fails too once its cost so far plus the
/// distance left reaches `beat`.
fn walk_home(
    problem: &Problem,
    paths: &[Vec<Cell>],
    i: usize,
    q: &mut Vec<Cell>,
    cost: u64,
    beat: u64,
) -> bool {
    let grid = problem.grid();
    let rule = problem.rule();
    let goal = problem.goal(i);
    let dist = problem.distance(i);
    let mut cost = cost;
    let mut c = *q.last().unwrap();
    let clear = |t: usize, from: Cell, to: Cell| {
        paths.iter().enumerate().all(|(j, pj)| {
            j == i || !rule.conflict(grid, from, to, cell_at(pj, t), cell_at(pj, t + 1))
        })
    };
    while c != goal {
        let d = dist.get(c);
        if cost + u64::from(d) >= beat {
            return false;
        }
        let t = q.len() - 1;
        let next = grid
            .neighbors(c)
            .filter(|&x| dist.get(x) + 1 == d)
            .find(|&x| clear(t, c, x));
        match next {
            Some(x) => c = x,
            None if clear(t, c, c) => {}
            None => return false,
        }
        cost += 1;
        q.push(c);
    }
    true
}
