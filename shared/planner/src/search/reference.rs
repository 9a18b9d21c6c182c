//! Slow, obviously correct references for the search tests.

use crate::graph::csr::Csr;
use proptest::prelude::*;

/// Unreachable in the reference tables.
pub const INF: u32 = u32::MAX;

/// A random graph on 1..14 nodes with up to 40 (possibly repeated) edges, self loops
/// included.
pub fn graphs() -> impl Strategy<Value = Csr> {
    (1u32..14)
        .prop_flat_map(|n| (Just(n), prop::collection::vec((0..n, 0..n), 0..40)))
        .prop_map(|(n, mut edges)| Csr::from_edges(n, &mut edges).unwrap())
}

/// All-pairs fewest-edge distances (Floyd–Warshall).
pub fn floyd_warshall(g: &Csr) -> Vec<Vec<u32>> {
    let n = g.num_nodes() as usize;
    let mut d = vec![vec![INF; n]; n];
    for (u, row) in d.iter_mut().enumerate() {
        row[u] = 0;
    }
    for (u, v) in g.edges() {
        if u != v {
            d[u as usize][v as usize] = 1;
        }
    }
    for k in 0..n {
        for i in 0..n {
            for j in 0..n {
                let through = d[i][k].saturating_add(d[k][j]);
                if through < d[i][j] {
                    d[i][j] = through;
                }
            }
        }
    }
    d
}

/// Single-source cheapest costs by Bellman–Ford relaxation (`inf` if unreachable).
pub fn bellman_ford(g: &Csr, from: u32, cost: impl Fn(u32, u32) -> f64) -> Vec<f64> {
    let n = g.num_nodes() as usize;
    let mut d = vec![f64::INFINITY; n];
    d[from as usize] = 0.0;
    for _ in 0..n {
        for (u, v) in g.edges() {
            let candidate = d[u as usize] + cost(u, v);
            if candidate < d[v as usize] {
                d[v as usize] = candidate;
            }
        }
    }
    d
}

/// Asserts `path` walks edges of `g` from `from` to `to`.
pub fn assert_walk(g: &Csr, path: &[u32], from: u32, to: u32) {
    assert_eq!(path.first(), Some(&from));
    assert_eq!(path.last(), Some(&to));
    for w in path.windows(2) {
        assert!(
            g.has_edge(w[0], w[1]),
            "{} -> {} is not an edge",
            w[0],
            w[1]
        );
    }
}
