//! Cheapest path for non-negative edge costs.

use super::{NIL, trace_back};
use crate::graph::csr::Csr;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// A tentative distance in the heap; the heap pops the smallest cost, then the smallest
/// node id, which makes the whole search deterministic.
#[derive(Debug, Clone, Copy)]
struct Entry {
    cost: f64,
    node: u32,
}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .cost
            .total_cmp(&self.cost)
            .then(other.node.cmp(&self.node))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Entry {}

/// The cheapest path from `from` to `to` under `cost(u, v)` per edge `u -> v`, as
/// `(total cost, nodes from ..= to)`.
///
/// Dijkstra's algorithm with a binary heap, `O((V + E) log V)`, stopping when `to` is
/// settled. An edge whose cost is `+inf` or NaN is impassable. Ties are broken
/// deterministically: nodes are settled by (cost, id) and a node keeps the first
/// predecessor that reached its final cost. `from == to` gives `(0.0, [from])`; `None`
/// if `to` is unreachable or a node is out of range.
///
/// # Panics
///
/// If `cost` returns a negative value for an edge the search examines.
///
/// ```
/// use pingrip_planner::Csr;
/// use pingrip_planner::search::dijkstra_path;
///
/// let g = Csr::from_edges(3, &mut vec![(0, 1), (1, 2), (0, 2)])?;
/// let cost = |u: u32, v: u32| if (u, v) == (0, 2) { 5.0 } else { 1.0 };
/// assert_eq!(dijkstra_path(&g, 0, 2, cost), Some((2.0, vec![0, 1, 2])));
/// # Ok::<(), pingrip_planner::CsrError>(())
/// ```
pub fn dijkstra_path(
    g: &Csr,
    from: u32,
    to: u32,
    cost: impl Fn(u32, u32) -> f64,
) -> Option<(f64, Vec<u32>)> {
    let n = g.num_nodes();
    if from >= n || to >= n {
        return None;
    }
    let mut dist = vec![f64::INFINITY; n as usize];
    let mut parent = vec![NIL; n as usize];
    let mut settled = vec![false; n as usize];
    dist[from as usize] = 0.0;
    let mut heap = BinaryHeap::from([Entry {
        cost: 0.0,
        node: from,
    }]);
    while let Some(Entry { cost: d, node: u }) = heap.pop() {
        if settled[u as usize] {
            continue;
        }
        settled[u as usize] = true;
        if u == to {
            return Some((d, trace_back(&parent, from, to)));
        }
        for &v in g.neighbors(u) {
            let c = cost(u, v);
            assert!(
                c >= 0.0 || c.is_nan(),
                "dijkstra_path: negative cost {c} on edge {u} -> {v}"
            );
            let candidate = d + c;
            // NaN and +inf candidates fail this test: the edge is impassable.
            if candidate < dist[v as usize] && !settled[v as usize] {
                dist[v as usize] = candidate;
                parent[v as usize] = u;
                heap.push(Entry {
                    cost: candidate,
                    node: v,
                });
            }
        }
    }
    None
}
