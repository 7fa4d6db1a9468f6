//! Shared helpers of the integration tests: the brute-force oracle and small random instances.

#![allow(dead_code)]

pub mod bundled;
#[cfg(feature = "cli")]
pub mod cli;
pub mod oracle;

use std::sync::Arc;

use marrt::rng::{below, rng_for};
use marrt::{Agent, Cell, Grid, Instance};

/// A small random instance: `w × h` grid with about `obstacles` of its cells blocked, `n`
/// agents with distinct starts and distinct goals (not necessarily reachable: some instances
/// are infeasible on purpose), separation `sep`. Deterministic in `seed`.
pub fn random_instance(seed: u64, w: u32, h: u32, n: usize, obstacles: f64, sep: f64) -> Instance {
    let mut rng = rng_for(seed, &[w as u64, h as u64, n as u64]);
    let len = (w * h) as usize;
    let blocked: Vec<bool> = (0..len)
        .map(|_| marrt::rng::chance(&mut rng, obstacles))
        .collect();
    let grid = Arc::new(Grid::new(w, h, |x, y| !blocked[(y * w + x) as usize]));
    loop {
        let free = grid.free_cells();
        assert!(free.len() >= 2 * n, "grid too blocked");
        let mut agents: Vec<Agent> = Vec::new();
        for _ in 0..n {
            loop {
                let s = free[below(&mut rng, free.len() as u64) as usize];
                let g = free[below(&mut rng, free.len() as u64) as usize];
                if agents.iter().all(|a| a.start != s && a.goal != g) {
                    agents.push(Agent { start: s, goal: g });
                    break;
                }
            }
        }
        // Starts or goals adjacent at a separation >= 1 are not allowed; draw again.
        if let Ok(inst) = Instance::new(
            format!("rand-{w}x{h}-n{n}-s{seed}"),
            grid.clone(),
            agents,
            sep,
        ) {
            return inst;
        }
    }
}

/// The standard small benchmark of the test suite: `count` instances of sizes 5–12 with 1–4
/// agents, separations 0.5 and 0.8 alternating, 15 % obstacles.
pub fn small_instances(count: usize, seed: u64) -> Vec<Instance> {
    (0..count)
        .map(|k| {
            let mut rng = rng_for(seed, &[k as u64]);
            let w = 5 + below(&mut rng, 8) as u32;
            let h = 5 + below(&mut rng, 8) as u32;
            let n = 1 + below(&mut rng, 4) as usize;
            let sep = if k % 2 == 0 { 0.5 } else { 0.8 };
            random_instance(seed.wrapping_mul(1_000_003) + k as u64, w, h, n, 0.15, sep)
        })
        .collect()
}

/// Whether two unit-time straight motions come within `sep`: the closest approach of
/// `r + s·v` over `s ∈ [0, 1]`, in plain floating point (not the library's table).
pub fn too_close(g: &marrt::Grid, a0: Cell, a1: Cell, b0: Cell, b1: Cell, sep: f64) -> bool {
    let p = |c: Cell| {
        let (x, y) = g.xy(c);
        (x as f64, y as f64)
    };
    let (a0, a1, b0, b1) = (p(a0), p(a1), p(b0), p(b1));
    let r = (a0.0 - b0.0, a0.1 - b0.1);
    let v = ((a1.0 - a0.0) - (b1.0 - b0.0), (a1.1 - a0.1) - (b1.1 - b0.1));
    let vv = v.0 * v.0 + v.1 * v.1;
    let s = if vv == 0.0 {
        0.0
    } else {
        (-(r.0 * v.0 + r.1 * v.1) / vv).clamp(0.0, 1.0)
    };
    let d = (r.0 + s * v.0, r.1 + s * v.1);
    d.0 * d.0 + d.1 * d.1 <= sep * sep + 1e-9
}
