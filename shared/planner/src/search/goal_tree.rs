//! A breadth-first tree towards one goal.

use super::NIL;
use crate::graph::csr::Csr;
use std::collections::VecDeque;

/// Shortest-path tree of every node that can reach a fixed goal: its distance (in edges)
/// and its next hop on one shortest path. Built by one breadth-first search from the goal
/// on the reverse graph in `O(V + E)`; afterwards [`GoalTree::path_from`] costs
/// `O(path length)`.
///
/// ```
/// use pingrip_planner::Csr;
/// use pingrip_planner::search::GoalTree;
///
/// let g = Csr::from_edges(4, &mut vec![(0, 1), (1, 3), (2, 1)])?;
/// let tree = GoalTree::new(&g.transpose(), 3).expect("3 is a node");
/// assert_eq!(tree.path_from(2), Some(vec![2, 1, 3]));
/// assert_eq!(tree.distance(0), Some(2));
/// assert_eq!(tree.path_from(3), Some(vec![3]));
/// # Ok::<(), pingrip_planner::CsrError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GoalTree {
    goal: u32,
    /// Edges to the goal, `NIL` if the goal is unreachable.
    dist: Vec<u32>,
    /// Successor on a shortest path; `NIL` at the goal and for unreachable nodes.
    next: Vec<u32>,
}

impl GoalTree {
    /// The tree towards `goal`, given the **reverse** graph (`g.transpose()`, computed
    /// once and shared by all goals). `None` if `goal` is not a node.
    pub fn new(reverse: &Csr, goal: u32) -> Option<Self> {
        let n = reverse.num_nodes();
        if goal >= n {
            return None;
        }
        let mut dist = vec![NIL; n as usize];
        let mut next = vec![NIL; n as usize];
        dist[goal as usize] = 0;
        let mut queue = VecDeque::from([goal]);
        while let Some(v) = queue.pop_front() {
            let d = dist[v as usize] + 1;
            for &u in reverse.neighbors(v) {
                if dist[u as usize] == NIL {
                    dist[u as usize] = d;
                    next[u as usize] = v;
                    queue.push_back(u);
                }
            }
        }
        Some(Self { goal, dist, next })
    }

    /// The goal this tree leads to.
    pub fn goal(&self) -> u32 {
        self.goal
    }

    /// Fewest edges from `start` to the goal; `None` if unreachable or out of range.
    pub fn distance(&self, start: u32) -> Option<u32> {
        self.dist.get(start as usize).copied().filter(|&d| d != NIL)
    }

    /// The node after `node` on its shortest path; `None` at the goal, for unreachable
    /// nodes and out of range.
    pub fn next_hop(&self, node: u32) -> Option<u32> {
        self.next.get(node as usize).copied().filter(|&v| v != NIL)
    }

    /// A shortest path `start ..= goal`, or `None` if the goal is unreachable from
    /// `start`. `O(path length)`.
    pub fn path_from(&self, start: u32) -> Option<Vec<u32>> {
        let len = self.distance(start)? as usize + 1;
        let mut path = Vec::with_capacity(len);
        let mut v = start;
        path.push(v);
        while v != self.goal {
            v = self.next[v as usize];
            path.push(v);
        }
        Some(path)
    }

    /// Heap and inline bytes held by this tree.
    pub fn memory_bytes(&self) -> usize {
        std::mem::size_of::<Self>()
            + (self.dist.capacity() + self.next.capacity()) * std::mem::size_of::<u32>()
    }
}
