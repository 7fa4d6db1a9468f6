//! The neighbour index: nearest, k-nearest and radius queries under the joint distance
//! `D(u, x) = Σ_i manhattan(u_i, x_i)`.
//!
//! `D` is at least the L1 distance between the two states' *coordinate sums*
//! `(Σ_i x_i, Σ_i y_i)` (the triangle inequality, agent by agent), so a 2-D spatial hash
//! over that projection bounds `D` from below for a whole bucket at once. A query visits
//! buckets in rings of growing bound and stops when the bound exceeds the current answer, and
//! filters single vertices by their own projection before computing `D`. The bound prunes
//! only — it never decides — so the answers are exactly those of a linear scan, ties broken
//! by the lowest vertex id; [`Index::linear`] is that scan, kept as the reference and for
//! small trees. Coordinates are stored as `u16` pairs, `2N` contiguous per vertex.
//!
//! The hash pays only for few agents: the projection keeps 2 of the state's `2N`
//! dimensions, and in the 10–20 dimensions of 5–10 agents its bound prunes almost nothing,
//! so the packed scan is as fast or faster. Measured, the hash is faster only for at most two
//! agents, from about 3 000 vertices on (`docs/reports/2026-12-16-marrt-ismarrt/`, "The
//! neighbour index"), hence `index=auto` takes it up to
//! [`AUTO_HASH_MAX_AGENTS`](super::config::AUTO_HASH_MAX_AGENTS) agents.

use crate::model::Grid;

/// The neighbour index of one tree.
pub struct Index {
    dims: usize,
    hashed: bool,
    /// `2N` coordinates per vertex: `x_0, y_0, x_1, y_1, …`.
    xy: Vec<u16>,
    /// Per vertex, the projection `(Σ x, Σ y)`.
    proj: Vec<(u32, u32)>,
    bucket: u32,
    bw: usize,
    bh: usize,
    buckets: Vec<Vec<u32>>,
    q: Vec<u16>,
    best: Vec<(u32, u32)>,
}

/// Coordinates are padded with zeros to a multiple of this, so that [`dist`] runs on whole
/// SIMD-sized chunks.
const LANES: usize = 8;

/// Below this many vertices the hashed index scans linearly too: the ring walk over mostly
/// empty buckets costs more than the scan (measured with `benches/rrt.rs`, `knn_query`).
pub const LINEAR_BELOW: usize = 256;

/// The joint distance between two padded coordinate vectors.
#[inline]
fn dist(a: &[u16], b: &[u16]) -> u32 {
    let mut acc = [0u32; LANES];
    for (ca, cb) in a.chunks_exact(LANES).zip(b.chunks_exact(LANES)) {
        for k in 0..LANES {
            acc[k] += ca[k].abs_diff(cb[k]) as u32;
        }
    }
    acc.iter().sum()
}

impl Index {
    /// An index for `n` agents on `grid`; `hashed` selects the spatial hash, else a scan.
    pub fn new(grid: &Grid, n: usize, hashed: bool) -> Index {
        // Bucket side in projection units: N cells of sum per bucket keeps the bucket grid
        // about as fine as the map itself.
        let bucket = n.max(1) as u32;
        let dims = (2 * n).div_ceil(LANES) * LANES;
        let bw = (n as u32 * (grid.width() - 1)) / bucket + 1;
        let bh = (n as u32 * (grid.height() - 1)) / bucket + 1;
        Index {
            dims,
            hashed,
            xy: Vec::new(),
            proj: Vec::new(),
            bucket,
            bw: bw as usize,
            bh: bh as usize,
            buckets: if hashed {
                vec![Vec::new(); bw as usize * bh as usize]
            } else {
                Vec::new()
            },
            q: vec![0; dims],
            best: Vec::new(),
        }
    }

    /// A linear-scan index (the reference).
    pub fn linear(grid: &Grid, n: usize) -> Index {
        Index::new(grid, n, false)
    }

    /// Empties the index, keeping its memory.
    pub fn reset(&mut self) {
        self.xy.clear();
        self.proj.clear();
        for b in &mut self.buckets {
            b.clear();
        }
    }

    /// Number of vertices indexed.
    pub fn len(&self) -> usize {
        self.proj.len()
    }

    /// Whether nothing is indexed.
    pub fn is_empty(&self) -> bool {
        self.proj.is_empty()
    }

    fn load(grid: &Grid, cells: &[u32], out: &mut [u16]) -> (u32, u32) {
        let (mut sx, mut sy) = (0, 0);
        for (k, &c) in cells.iter().enumerate() {
            let (x, y) = grid.xy(crate::model::Cell(c));
            out[2 * k] = x as u16;
            out[2 * k + 1] = y as u16;
            sx += x;
            sy += y;
        }
        (sx, sy)
    }

    /// Indexes the next vertex (ids are consecutive from 0) with joint state `cells`.
    pub fn insert(&mut self, grid: &Grid, cells: &[u32]) {
        let id = self.proj.len() as u32;
        let base = self.xy.len();
        self.xy.resize(base + self.dims, 0);
        let p = Self::load(grid, cells, &mut self.xy[base..]);
        self.proj.push(p);
        if self.hashed {
            let b = self.bucket_of(p);
            self.buckets[b].push(id);
        }
    }

    #[inline]
    fn bucket_of(&self, (sx, sy): (u32, u32)) -> usize {
        (sy / self.bucket) as usize * self.bw + (sx / self.bucket) as usize
    }

    #[inline]
    fn coords(&self, v: u32) -> &[u16] {
        let i = v as usize * self.dims;
        &self.xy[i..i + self.dims]
    }

    /// The `k` vertices nearest to `cells`, as `(D, id)` sorted by distance then id, into
    /// `out`. With `k = 1` this is the nearest vertex.
    pub fn knn(&mut self, grid: &Grid, cells: &[u32], k: usize, out: &mut Vec<(u32, u32)>) {
        out.clear();
        if k == 0 || self.is_empty() {
            return;
        }
        let mut q = std::mem::take(&mut self.q);
        let qp = Self::load(grid, cells, &mut q);
        let mut best = std::mem::take(&mut self.best);
        best.clear();
        let consider = |best: &mut Vec<(u32, u32)>, key: (u32, u32)| {
            if best.len() < k {
                let pos = best.partition_point(|&e| e < key);
                best.insert(pos, key);
            } else if key < best[k - 1] {
                best.pop();
                let pos = best.partition_point(|&e| e < key);
                best.insert(pos, key);
            }
        };
        let bound = |best: &Vec<(u32, u32)>| {
            if best.len() < k {
                u32::MAX
            } else {
                best[k - 1].0
            }
        };
        if self.hashed && self.len() >= LINEAR_BELOW {
            self.rings(qp, |this, id_list_bucket| {
                let t = bound(&best);
                for &v in &this.buckets[id_list_bucket] {
                    let p = this.proj[v as usize];
                    if p.0.abs_diff(qp.0) + p.1.abs_diff(qp.1) > t {
                        continue;
                    }
                    let d = dist(this.coords(v), &q);
                    if d <= bound(&best) {
                        consider(&mut best, (d, v));
                    }
                }
                bound(&best)
            });
        } else {
            for v in 0..self.len() as u32 {
                let d = dist(self.coords(v), &q);
                if d <= bound(&best) {
                    consider(&mut best, (d, v));
                }
            }
        }
        out.extend_from_slice(&best);
        self.best = best;
        self.q = q;
    }

    /// The nearest vertex to `cells` (lowest id among equals). The index must not be empty.
    pub fn nearest(&mut self, grid: &Grid, cells: &[u32], out: &mut Vec<(u32, u32)>) -> u32 {
        self.knn(grid, cells, 1, out);
        out[0].1
    }

    /// Every vertex within distance `r` of `cells`, as `(D, id)` sorted by distance then id.
    pub fn radius(&mut self, grid: &Grid, cells: &[u32], r: u32, out: &mut Vec<(u32, u32)>) {
        out.clear();
        let mut q = std::mem::take(&mut self.q);
        let qp = Self::load(grid, cells, &mut q);
        if self.hashed && self.len() >= LINEAR_BELOW {
            self.rings(qp, |this, b| {
                for &v in &this.buckets[b] {
                    let p = this.proj[v as usize];
                    if p.0.abs_diff(qp.0) + p.1.abs_diff(qp.1) > r {
                        continue;
                    }
                    let d = dist(this.coords(v), &q);
                    if d <= r {
                        out.push((d, v));
                    }
                }
                r
            });
        } else {
            for v in 0..self.len() as u32 {
                let d = dist(self.coords(v), &q);
                if d <= r {
                    out.push((d, v));
                }
            }
        }
        out.sort_unstable();
        self.q = q;
    }

    /// Visits the buckets around projection `qp` ring by ring; `visit` scans one bucket and
    /// returns the current bound (a bucket whose lower bound exceeds it is skipped, and the
    /// walk stops when a whole ring does).
    fn rings(&self, qp: (u32, u32), mut visit: impl FnMut(&Self, usize) -> u32) {
        let b = self.bucket as i64;
        let (bx, by) = ((qp.0 / self.bucket) as i64, (qp.1 / self.bucket) as i64);
        let (bw, bh) = (self.bw as i64, self.bh as i64);
        let axis_lb = |q: u32, i: i64| -> u32 {
            let lo = (i * b) as u32;
            let hi = lo + self.bucket - 1;
            lo.saturating_sub(q) + q.saturating_sub(hi)
        };
        let mut bound = visit(self, (by * bw + bx) as usize);
        let mut cell = |x: i64, y: i64, ly: u32, bound: &mut u32| {
            if x >= 0 && x < bw && ly + axis_lb(qp.0, x) <= *bound {
                *bound = visit(self, (y * bw + x) as usize);
            }
        };
        for r in 1..=bw.max(bh) {
            if ((r - 1) * b + 1) as u64 > bound as u64 {
                return;
            }
            let (x0, x1, y0, y1) = (bx - r, bx + r, by - r, by + r);
            for y in y0.max(0)..=y1.min(bh - 1) {
                let ly = axis_lb(qp.1, y);
                if ly > bound {
                    continue;
                }
                if y == y0 || y == y1 {
                    for x in x0.max(0)..=x1.min(bw - 1) {
                        cell(x, y, ly, &mut bound);
                    }
                } else {
                    // Inner rows of the ring: only its two end columns.
                    cell(x0, y, ly, &mut bound);
                    cell(x1, y, ly, &mut bound);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{below, rng_for};

    #[test]
    fn hash_answers_exactly_as_the_scan() {
        for (case, &(w, h, n)) in [(10u32, 10u32, 1usize), (30, 20, 3), (9, 9, 8), (50, 50, 5)]
            .iter()
            .enumerate()
        {
            let grid = Grid::new(w, h, |x, y| (x * 7 + y * 3) % 11 != 0);
            let free = grid.free_cells();
            let mut rng = rng_for(42, &[case as u64]);
            let mut hash = Index::new(&grid, n, true);
            let mut scan = Index::linear(&grid, n);
            let mut state = vec![0u32; n];
            let (mut a, mut b) = (Vec::new(), Vec::new());
            for step in 0..1500 {
                // Clustered states produce many equal distances: the tie rule matters.
                let spread = if step % 3 == 0 { free.len() as u64 } else { 6 };
                let base = below(&mut rng, free.len() as u64);
                for s in state.iter_mut() {
                    let off = below(&mut rng, spread);
                    *s = free[((base + off) % free.len() as u64) as usize].0;
                }
                if step % 2 == 0 {
                    hash.insert(&grid, &state);
                    scan.insert(&grid, &state);
                    continue;
                }
                let k = 1 + below(&mut rng, 12) as usize;
                hash.knn(&grid, &state, k, &mut a);
                scan.knn(&grid, &state, k, &mut b);
                assert_eq!(a, b, "knn k={k} at step {step}");
                let r = below(&mut rng, 4 * n as u64 + 1) as u32;
                hash.radius(&grid, &state, r, &mut a);
                scan.radius(&grid, &state, r, &mut b);
                assert_eq!(a, b, "radius r={r} at step {step}");
            }
        }
    }
}
