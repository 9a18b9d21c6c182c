//! The last few goal trees, so repeated queries to one goal skip the search.

use super::GoalTree;
use crate::graph::csr::Csr;
use std::sync::Arc;

/// A small least-recently-used cache of [`GoalTree`]s of one graph, keyed by goal.
///
/// It owns the reverse graph (transposed once at construction). A hit costs a scan of
/// at most `capacity` entries plus the walk along the path, i.e. microseconds; a miss
/// costs one `O(V + E)` search and evicts the least recently used tree when full.
/// Trees are handed out as [`Arc`]s so a caller may keep one while the cache moves on.
///
/// ```
/// use pingrip_planner::Csr;
/// use pingrip_planner::search::TreeCache;
///
/// let g = Csr::from_edges(3, &mut vec![(0, 1), (1, 2)])?;
/// let mut cache = TreeCache::new(&g, 2);
/// assert_eq!(cache.path(0, 2), Some(vec![0, 1, 2]));
/// assert_eq!(cache.path(1, 2), Some(vec![1, 2])); // same goal: a hit
/// assert_eq!((cache.hits(), cache.misses()), (1, 1));
/// # Ok::<(), pingrip_planner::CsrError>(())
/// ```
#[derive(Debug, Clone)]
pub struct TreeCache {
    reverse: Csr,
    capacity: usize,
    /// Most recently used first.
    trees: Vec<Arc<GoalTree>>,
    hits: u64,
    misses: u64,
}

impl TreeCache {
    /// A cache for `graph` holding up to `capacity` trees (`0` disables caching).
    pub fn new(graph: &Csr, capacity: usize) -> Self {
        Self::from_reverse(graph.transpose(), capacity)
    }

    /// As [`TreeCache::new`], given the already transposed graph.
    pub fn from_reverse(reverse: Csr, capacity: usize) -> Self {
        Self {
            reverse,
            capacity,
            trees: Vec::with_capacity(capacity),
            hits: 0,
            misses: 0,
        }
    }

    /// The tree towards `goal`, from the cache or freshly built; `None` if `goal` is not a
    /// node.
    pub fn tree(&mut self, goal: u32) -> Option<Arc<GoalTree>> {
        if let Some(i) = self.trees.iter().position(|t| t.goal() == goal) {
            self.hits += 1;
            self.trees[..=i].rotate_right(1);
            return Some(Arc::clone(&self.trees[0]));
        }
        let tree = Arc::new(GoalTree::new(&self.reverse, goal)?);
        self.misses += 1;
        if self.capacity > 0 {
            self.trees.truncate(self.capacity - 1);
            self.trees.insert(0, Arc::clone(&tree));
        }
        Some(tree)
    }

    /// A shortest path `start ..= goal`; `None` if unreachable or out of range.
    pub fn path(&mut self, start: u32, goal: u32) -> Option<Vec<u32>> {
        self.tree(goal)?.path_from(start)
    }

    /// Goals currently cached, most recently used first.
    pub fn goals(&self) -> Vec<u32> {
        self.trees.iter().map(|t| t.goal()).collect()
    }

    /// Maximum number of cached trees.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Queries answered from the cache.
    pub fn hits(&self) -> u64 {
        self.hits
    }

    /// Queries that had to build a tree (valid goals only).
    pub fn misses(&self) -> u64 {
        self.misses
    }

    /// Drops every cached tree (counters are kept).
    pub fn clear(&mut self) {
        self.trees.clear();
    }
}
