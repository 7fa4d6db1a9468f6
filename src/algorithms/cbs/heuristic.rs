//! The CG heuristic's core: a minimum vertex cover of a small graph.
//!
//! After Felner et al., ICAPS 2018: each cardinal conflict forces at least one of its
//! two agents to pay one more, so a minimum set of agents touching every cardinal conflict is
//! an admissible bound on what the node's cost must still rise. The graphs are small (the
//! agents with cardinal conflicts), so the cover is exact by branching on the busiest vertex,
//! with a work budget beyond which a maximal matching (also admissible) is used instead.

use rustc_hash::FxHashMap;

/// The size of a minimum vertex cover of the graph with these edges, or a lower bound on it
/// (a maximal matching) when the graph is too large to solve exactly.
pub fn min_vertex_cover(edges: &[(u32, u32)]) -> usize {
    if edges.is_empty() {
        return 0;
    }
    let mut ids: FxHashMap<u32, usize> = FxHashMap::default();
    for &(a, b) in edges {
        let n = ids.len();
        ids.entry(a).or_insert(n);
        let n = ids.len();
        ids.entry(b).or_insert(n);
    }
    if ids.len() > 64 {
        return matching(edges);
    }
    let mut adj = vec![0u64; ids.len()];
    for &(a, b) in edges {
        let (a, b) = (ids[&a], ids[&b]);
        if a != b {
            adj[a] |= 1 << b;
            adj[b] |= 1 << a;
        }
    }
    let all = if ids.len() == 64 {
        u64::MAX
    } else {
        (1u64 << ids.len()) - 1
    };
    let mut budget = 20_000u32;
    match cover(&adj, all, &mut budget) {
        Some(k) => k,
        None => matching(edges),
    }
}

/// Exact cover of the subgraph induced by `alive`; `None` when the budget runs out.
fn cover(adj: &[u64], alive: u64, budget: &mut u32) -> Option<usize> {
    if *budget == 0 {
        return None;
    }
    *budget -= 1;
    // The busiest vertex of what is left.
    let (mut best, mut deg, mut total) = (0, 0, 0);
    let mut rest = alive;
    while rest != 0 {
        let v = rest.trailing_zeros() as usize;
        rest &= rest - 1;
        let d = (adj[v] & alive).count_ones();
        total += d;
        if d > deg {
            deg = d;
            best = v;
        }
    }
    if deg <= 1 {
        // No edges, or disjoint edges: one vertex each.
        return Some(total as usize / 2);
    }
    // Either the busiest vertex is in the cover, or all its neighbours are.
    let with_v = 1 + cover(adj, alive & !(1 << best), budget)?;
    let nb = adj[best] & alive;
    let without = nb.count_ones() as usize + cover(adj, alive & !nb & !(1 << best), budget)?;
    Some(with_v.min(without))
}

fn matching(edges: &[(u32, u32)]) -> usize {
    let mut used = rustc_hash::FxHashSet::default();
    let mut m = 0;
    for &(a, b) in edges {
        if !used.contains(&a) && !used.contains(&b) {
            used.insert(a);
            used.insert(b);
            m += 1;
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn covers_known_graphs() {
        assert_eq!(min_vertex_cover(&[]), 0);
        assert_eq!(min_vertex_cover(&[(1, 2)]), 1);
        // A star needs only its centre; a triangle needs two; a path of 4 edges needs two.
        assert_eq!(min_vertex_cover(&[(0, 1), (0, 2), (0, 3)]), 1);
        assert_eq!(min_vertex_cover(&[(0, 1), (1, 2), (2, 0)]), 2);
        assert_eq!(min_vertex_cover(&[(0, 1), (1, 2), (2, 3), (3, 4)]), 2);
        // Two disjoint triangles.
        let e = [(0, 1), (1, 2), (2, 0), (5, 6), (6, 7), (7, 5)];
        assert_eq!(min_vertex_cover(&e), 4);
    }
}
