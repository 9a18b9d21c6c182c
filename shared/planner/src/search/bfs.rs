//! Breadth-first search between two nodes.

use super::{NIL, trace_back};
use crate::graph::csr::Csr;
use std::collections::VecDeque;

/// A path with the fewest edges from `from` to `to`, as the node list `from ..= to`.
///
/// `from == to` gives `[from]`. `None` when `to` is unreachable or either node is out of
/// range. `O(V + E)` worst case, stopping as soon as `to` is discovered. Among shortest
/// paths the one found first is returned (successors in increasing id order).
///
/// ```
/// use pingrip_planner::Csr;
/// use pingrip_planner::search::bfs_path;
///
/// let g = Csr::from_edges(3, &mut vec![(0, 1), (1, 2), (2, 0)])?;
/// assert_eq!(bfs_path(&g, 2, 1), Some(vec![2, 0, 1]));
/// assert_eq!(bfs_path(&g, 1, 1), Some(vec![1]));
/// assert_eq!(bfs_path(&g, 0, 7), None);
/// # Ok::<(), pingrip_planner::CsrError>(())
/// ```
pub fn bfs_path(g: &Csr, from: u32, to: u32) -> Option<Vec<u32>> {
    let n = g.num_nodes();
    if from >= n || to >= n {
        return None;
    }
    if from == to {
        return Some(vec![from]);
    }
    let mut parent = vec![NIL; n as usize];
    parent[from as usize] = from;
    let mut queue = VecDeque::from([from]);
    while let Some(u) = queue.pop_front() {
        for &v in g.neighbors(u) {
            if parent[v as usize] != NIL {
                continue;
            }
            parent[v as usize] = u;
            if v == to {
                return Some(trace_back(&parent, from, to));
            }
            queue.push_back(v);
        }
    }
    None
}
