//! Reachability: weakly connected components and the forward closure of one node.

use crate::graph::csr::Csr;

/// Weakly connected components (edge directions ignored): `(count, label)` with
/// `label[v]` in `0..count`. Labels are numbered by smallest member, so node 0 is in
/// component 0 and the labelling is canonical. Union–find with path halving,
/// `O((V + E) log V)` worst case and close to linear in practice, `O(V)` extra space.
///
/// ```
/// use pingrip_planner::Csr;
/// use pingrip_planner::search::components;
///
/// let g = Csr::from_edges(5, &mut vec![(1, 0), (3, 2)])?;
/// assert_eq!(components(&g), (3, vec![0, 0, 1, 1, 2]));
/// # Ok::<(), pingrip_planner::CsrError>(())
/// ```
pub fn components(g: &Csr) -> (u32, Vec<u32>) {
    let n = g.num_nodes();
    let mut parent: Vec<u32> = (0..n).collect();
    for u in 0..n {
        for &v in g.neighbors(u) {
            let (a, b) = (find(&mut parent, u), find(&mut parent, v));
            // The smaller root wins: trees stay shallow enough with path halving.
            match a.cmp(&b) {
                std::cmp::Ordering::Less => parent[b as usize] = a,
                std::cmp::Ordering::Greater => parent[a as usize] = b,
                std::cmp::Ordering::Equal => {}
            }
        }
    }
    let mut label = vec![0u32; n as usize];
    let mut count = 0;
    for v in 0..n {
        let root = find(&mut parent, v);
        label[v as usize] = if root == v {
            count += 1;
            count - 1
        } else {
            // The root is the smallest member, so it was labelled already.
            label[root as usize]
        };
    }
    (count, label)
}

/// Root of `v`'s set, halving the path on the way.
fn find(parent: &mut [u32], mut v: u32) -> u32 {
    while parent[v as usize] != v {
        let grand = parent[parent[v as usize] as usize];
        parent[v as usize] = grand;
        v = grand;
    }
    v
}

/// Every node reachable from `start` along edges (including `start`), sorted
/// increasingly; empty if `start` is not a node. `O(V + E)`.
///
/// ```
/// use pingrip_planner::Csr;
/// use pingrip_planner::search::reachable_from;
///
/// let g = Csr::from_edges(4, &mut vec![(2, 0), (0, 3), (1, 2)])?;
/// assert_eq!(reachable_from(&g, 2), vec![0, 2, 3]);
/// # Ok::<(), pingrip_planner::CsrError>(())
/// ```
pub fn reachable_from(g: &Csr, start: u32) -> Vec<u32> {
    if start >= g.num_nodes() {
        return Vec::new();
    }
    let mut seen = vec![false; g.num_nodes() as usize];
    seen[start as usize] = true;
    let mut stack = vec![start];
    let mut found = vec![start];
    while let Some(u) = stack.pop() {
        for &v in g.neighbors(u) {
            if !seen[v as usize] {
                seen[v as usize] = true;
                stack.push(v);
                found.push(v);
            }
        }
    }
    found.sort_unstable();
    found
}
