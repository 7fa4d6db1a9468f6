//! A brute-force oracle, written independently of every solver: Dijkstra over joint states.
//!
//! It enumerates all 5^n joint moves, checks each against the separation rule by computing
//! the smallest distance of every pair of segments with plain floating-point geometry (not
//! the project's separation table), and prices steps by the cost rule (both defined in
//! `marrt::model`). Only for tiny instances.

#![allow(dead_code)]

use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};

use marrt::Instance;

/// The objective the oracle minimises.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OracleObjective {
    /// The paper's cost: every step costs 1 except a wait on one's goal.
    Cost,
    /// Sum of arrival times: an agent pays 1 per step until it is finished for good.
    Soc,
}

fn min_dist_sq(a0: (f64, f64), a1: (f64, f64), b0: (f64, f64), b1: (f64, f64)) -> f64 {
    // Sample-free closed form, recomputed here independently of the library.
    let (rx, ry) = (a0.0 - b0.0, a0.1 - b0.1);
    let (vx, vy) = ((a1.0 - a0.0) - (b1.0 - b0.0), (a1.1 - a0.1) - (b1.1 - b0.1));
    let vv = vx * vx + vy * vy;
    let mut best = rx * rx + ry * ry;
    let end = (rx + vx) * (rx + vx) + (ry + vy) * (ry + vy);
    best = best.min(end);
    if vv > 0.0 {
        let s = -(rx * vx + ry * vy) / vv;
        if s > 0.0 && s < 1.0 {
            let (x, y) = (rx + s * vx, ry + s * vy);
            best = best.min(x * x + y * y);
        }
    }
    best
}

/// The optimal objective value of `instance`, or `None` when no plan exists. Panics when the
/// search grows past `max_states` (the instance is too big for an oracle).
pub fn optimum(instance: &Instance, objective: OracleObjective, max_states: usize) -> Option<u64> {
    let g = instance.grid();
    let n = instance.num_agents();
    let d2 = instance.separation() * instance.separation();
    let xy = |c: u32| {
        let w = g.width();
        ((c % w) as f64, (c / w) as f64)
    };
    let goals: Vec<u32> = instance.agents().iter().map(|a| a.goal.0).collect();
    let free = |x: i64, y: i64| {
        x >= 0 && y >= 0 && (x as u32) < g.width() && (y as u32) < g.height() && {
            let c = marrt::Cell(y as u32 * g.width() + x as u32);
            g.is_free(c)
        }
    };
    // State: cells, plus (for soc) a bit per agent that is finished for good.
    type State = (Vec<u32>, u32);
    let start: Vec<u32> = instance.agents().iter().map(|a| a.start.0).collect();
    let mut dist: HashMap<State, u64> = HashMap::new();
    let mut heap = BinaryHeap::new();
    let push_start = |mask: u32, dist: &mut HashMap<State, u64>, heap: &mut BinaryHeap<_>| {
        dist.insert((start.clone(), mask), 0);
        heap.push(Reverse((0u64, start.clone(), mask)));
    };
    match objective {
        OracleObjective::Cost => push_start(0, &mut dist, &mut heap),
        OracleObjective::Soc => {
            // Agents starting on their goals may be finished from time 0.
            let can: u32 = (0..n)
                .filter(|&i| start[i] == goals[i])
                .fold(0, |m, i| m | 1 << i);
            let mut sub = can;
            loop {
                push_start(sub, &mut dist, &mut heap);
                if sub == 0 {
                    break;
                }
                sub = (sub - 1) & can;
            }
        }
    }
    let all = (1u32 << n) - 1;
    let deltas = [(0i64, 0i64), (0, -1), (0, 1), (-1, 0), (1, 0)];
    while let Some(Reverse((c, cells, mask))) = heap.pop() {
        if dist.get(&(cells.clone(), mask)).is_some_and(|&d| d < c) {
            continue;
        }
        let done = match objective {
            OracleObjective::Cost => cells == goals,
            OracleObjective::Soc => mask == all,
        };
        if done {
            return Some(c);
        }
        assert!(dist.len() <= max_states, "oracle: instance too large");
        let total = 5usize.pow(n as u32);
        'joint: for code in 0..total {
            let mut next = Vec::with_capacity(n);
            let mut k = code;
            let mut step_cost = 0;
            for i in 0..n {
                let m = k % 5;
                k /= 5;
                let finished = mask & (1 << i) != 0;
                if finished && m != 0 {
                    continue 'joint;
                }
                let (x, y) = xy(cells[i]);
                let (nx, ny) = (x as i64 + deltas[m].0, y as i64 + deltas[m].1);
                if !free(nx, ny) {
                    continue 'joint;
                }
                let nc = ny as u32 * g.width() + nx as u32;
                step_cost += match objective {
                    OracleObjective::Cost => u64::from(!(cells[i] == goals[i] && nc == goals[i])),
                    OracleObjective::Soc => u64::from(!finished),
                };
                next.push(nc);
            }
            for j in 0..n {
                for i in 0..j {
                    if min_dist_sq(xy(cells[i]), xy(next[i]), xy(cells[j]), xy(next[j]))
                        <= d2 + 1e-12
                    {
                        continue 'joint;
                    }
                }
            }
            let nc = c + step_cost;
            let masks: Vec<u32> = match objective {
                OracleObjective::Cost => vec![0],
                OracleObjective::Soc => {
                    let can: u32 = (0..n)
                        .filter(|&i| next[i] == goals[i] && mask & (1 << i) == 0)
                        .fold(0, |m, i| m | 1 << i);
                    let mut out = Vec::new();
                    let mut sub = can;
                    loop {
                        out.push(mask | sub);
                        if sub == 0 {
                            break;
                        }
                        sub = (sub - 1) & can;
                    }
                    out
                }
            };
            for m2 in masks {
                let key = (next.clone(), m2);
                if dist.get(&key).is_none_or(|&d| nc < d) {
                    dist.insert(key.clone(), nc);
                    heap.push(Reverse((nc, key.0, m2)));
                }
            }
        }
    }
    None
}
