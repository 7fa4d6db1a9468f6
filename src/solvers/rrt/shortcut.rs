//! Per-agent shortcutting of a joint plan under the separation rule: the post-processing
//! step applied to every new best plan of MA-RRT\* (`shortcut=true`), reported separately in
//! `stats` (`shortcut_gain`, `shortcut_ms`).
//!
//! Greedy joint steering makes agents detour (each agent walks towards its component of a
//! random sample) and loop back. With the other agents' paths fixed, one agent's path is
//! shortened in two ways: it *heads home* from some time `a` — its path up to `a`, then a
//! shortest path to its goal, then rest — or it *cuts a loop* — from a cell it visits again
//! at time `b`, it skips to what it did after `b`, the rest of its path moved earlier. Every
//! candidate that is cheaper is checked, cheapest first, against every other agent for every
//! second under the separation rule (an agent rests on its last cell); the first that passes
//! replaces the path. Agents are visited in turn until a whole pass changes nothing. A plan
//! only ever gets cheaper and stays valid, so the tree can take it back as a branch.

use crate::model::{Cell, Objective, Plan, Problem, cell_at, trim_final_waits};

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
    for &(_, cut) in cands.iter() {
        q.clear();
        match cut {
            Cut::Home(a) => {
                q.extend_from_slice(&p[..=a]);
                let grid = problem.grid();
                let mut c = p[a];
                while c != goal {
                    let d = dist.get(c);
                    c = grid
                        .neighbors(c)
                        .find(|&x| dist.get(x) + 1 == d)
                        .expect("a BFS table always has a downhill neighbour");
                    q.push(c);
                }
            }
            Cut::Loop(a, b) => {
                q.extend_from_slice(&p[..=a]);
                q.extend_from_slice(&p[b + 1..]);
            }
        }
        trim_final_waits(q);
        if separated(problem, paths, i, q) {
            paths[i].clone_from(q);
            return true;
        }
    }
    false
}

/// Whether `q` as agent `i`'s path keeps the separation with every other agent's path, at
/// every second until all have arrived and once more at rest.
fn separated(problem: &Problem, paths: &[Vec<Cell>], i: usize, q: &[Cell]) -> bool {
    let grid = problem.grid();
    let rule = problem.rule();
    for (j, pj) in paths.iter().enumerate() {
        if j == i {
            continue;
        }
        let horizon = q.len().max(pj.len());
        for t in 0..horizon {
            if rule.conflict(
                grid,
                cell_at(q, t),
                cell_at(q, t + 1),
                cell_at(pj, t),
                cell_at(pj, t + 1),
            ) {
                return false;
            }
        }
    }
    true
}
