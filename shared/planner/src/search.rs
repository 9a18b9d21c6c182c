//! Shortest manipulation plans and reachability on a [`Csr`](crate::graph::csr::Csr)
//! graph.
//!
//! * [`bfs_path`]: fewest edges between two nodes.
//! * [`GoalTree`]: one breadth-first search *towards* a goal (on the reverse graph) that
//!   answers "shortest plan from any start" in time proportional to the plan;
//!   [`TreeCache`] keeps the trees of the last few goals.
//! * [`dijkstra_path`]: cheapest path for non-negative edge costs.
//! * [`lazy_path`]: cheapest path through edges that pass a costly check, checking
//!   only the edges of candidate paths.
//! * [`components`] (weak connectivity) and [`reachable_from`].
//!
//! All results are deterministic: successor lists are sorted, and ties are broken by
//! discovery order, itself fixed by node ids.
//!
//! ```
//! use pingrip_planner::Csr;
//! use pingrip_planner::search::{TreeCache, bfs_path};
//!
//! let g = Csr::from_edges(4, &mut vec![(0, 1), (1, 2), (0, 2), (2, 3)])?;
//! assert_eq!(bfs_path(&g, 0, 3), Some(vec![0, 2, 3]));
//! let mut cache = TreeCache::new(&g, 4);
//! assert_eq!(cache.path(1, 3), Some(vec![1, 2, 3]));
//! assert_eq!(cache.path(3, 0), None);
//! # Ok::<(), pingrip_planner::CsrError>(())
//! ```

mod bfs;
mod components;
mod dijkstra;
mod goal_tree;
mod lazy;
#[cfg(test)]
mod reference;
#[cfg(test)]
mod tests;
mod tree_cache;

pub use bfs::bfs_path;
pub use components::{components, reachable_from};
pub use dijkstra::dijkstra_path;
pub use goal_tree::GoalTree;
pub use lazy::{LazyPath, lazy_path};
pub use tree_cache::TreeCache;

/// "No node": unvisited, or no predecessor.
const NIL: u32 = u32::MAX;

/// The path `from ..= to` read backwards through `parent` (`parent[from]` is ignored).
fn trace_back(parent: &[u32], from: u32, to: u32) -> Vec<u32> {
    let mut path = vec![to];
    let mut v = to;
    while v != from {
        v = parent[v as usize];
        path.push(v);
    }
    path.reverse();
    path
}
