//! Compressed sparse row adjacency: the manipulation graph's storage.
//!
//! Node `u`'s successors are `targets[offsets[u]..offsets[u + 1]]`, sorted increasingly
//! and without duplicates. Every constructor produces this canonical form, so two graphs
//! with the same edge set are equal (`==`, and byte for byte once serialized) however
//! they were built: sequentially, in parallel, or loaded from disk.
//!
//! ```
//! use pingrip_planner::Csr;
//!
//! let mut edges = vec![(0, 2), (0, 1), (2, 0), (0, 1)];
//! let g = Csr::from_edges(3, &mut edges)?;
//! assert_eq!(g.neighbors(0), &[1, 2]);
//! assert_eq!(g.num_edges(), 3);
//! assert_eq!(g.transpose().neighbors(0), &[2]);
//! # Ok::<(), pingrip_planner::CsrError>(())
//! ```

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Why a graph could not be built or loaded.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CsrError {
    /// An edge names a node outside `0..nodes`.
    #[error("edge ({from}, {to}) leaves the graph of {nodes} nodes")]
    NodeOutOfRange {
        /// Tail of the offending edge.
        from: u32,
        /// Head of the offending edge.
        to: u32,
        /// Number of nodes of the graph being built.
        nodes: u32,
    },
    /// More distinct edges than a `u32` offset can address.
    #[error("more than {} distinct edges", u32::MAX)]
    TooManyEdges,
    /// Raw parts (from [`Csr::from_parts`] or deserialization) break an invariant.
    #[error("malformed CSR arrays: {reason}")]
    Malformed {
        /// The invariant that does not hold.
        reason: &'static str,
    },
}

/// A directed graph on nodes `0..num_nodes()` in compressed sparse row form.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "CsrParts")]
pub struct Csr {
    /// `num_nodes() + 1` non-decreasing offsets into `targets`, from 0 to `targets.len()`.
    offsets: Vec<u32>,
    /// Concatenated successor lists, each sorted and duplicate-free.
    targets: Vec<u32>,
}

/// Unvalidated serialized form; deserialization goes through [`Csr::from_parts`].
#[derive(Deserialize)]
#[serde(rename = "Csr", deny_unknown_fields)]
struct CsrParts {
    offsets: Vec<u32>,
    targets: Vec<u32>,
}

impl TryFrom<CsrParts> for Csr {
    type Error = CsrError;

    fn try_from(parts: CsrParts) -> Result<Self, CsrError> {
        Csr::from_parts(parts.offsets, parts.targets)
    }
}

impl Csr {
    /// Builds the graph on `nodes` nodes from an edge list, sorting `edges` in place and
    /// ignoring repeated edges. `O(E log E)`.
    ///
    /// # Errors
    ///
    /// [`CsrError::NodeOutOfRange`] for the smallest edge with an endpoint `>= nodes`,
    /// [`CsrError::TooManyEdges`] beyond `u32::MAX` distinct edges.
    pub fn from_edges(nodes: u32, edges: &mut [(u32, u32)]) -> Result<Self, CsrError> {
        edges.sort_unstable();
        Self::from_sorted(nodes, edges)
    }

    /// The parallel twin of [`Csr::from_edges`]: `chunks` are per-worker edge lists (in
    /// any order, overlapping or not); they are concatenated and sorted with rayon. The
    /// result is identical to `from_edges` on the concatenation.
    ///
    /// # Errors
    ///
    /// As [`Csr::from_edges`].
    ///
    /// ```
    /// use pingrip_planner::Csr;
    ///
    /// let chunks = vec![vec![(1, 0), (0, 1)], vec![(0, 1), (1, 1)]];
    /// let g = Csr::from_edge_chunks(2, &chunks)?;
    /// assert_eq!(g, Csr::from_edges(2, &mut chunks.concat())?);
    /// # Ok::<(), pingrip_planner::CsrError>(())
    /// ```
    pub fn from_edge_chunks<C>(nodes: u32, chunks: &[C]) -> Result<Self, CsrError>
    where
        C: AsRef<[(u32, u32)]> + Sync,
    {
        // Counting sort by source (O(V + E)), then each successor list sorted and
        // deduplicated in parallel: the same result as sorting all edges.
        let n = nodes as usize;
        let mut counts = vec![0usize; n + 1];
        for chunk in chunks {
            for &(source, target) in chunk.as_ref() {
                if source >= nodes || target >= nodes {
                    return Err(CsrError::NodeOutOfRange {
                        from: source,
                        to: target,
                        nodes,
                    });
                }
                counts[source as usize + 1] += 1;
            }
        }
        for u in 0..n {
            counts[u + 1] += counts[u];
        }
        let mut next = counts.clone();
        let mut raw = vec![0u32; counts[n]];
        for chunk in chunks {
            for &(source, target) in chunk.as_ref() {
                raw[next[source as usize]] = target;
                next[source as usize] += 1;
            }
        }
        let mut rows: Vec<&mut [u32]> = Vec::with_capacity(n);
        let mut rest: &mut [u32] = &mut raw;
        for u in 0..n {
            let (row, tail) = rest.split_at_mut(counts[u + 1] - counts[u]);
            rows.push(row);
            rest = tail;
        }
        let kept: Vec<usize> = rows
            .into_par_iter()
            .map(|row| {
                row.sort_unstable();
                let mut w = 0;
                for r in 0..row.len() {
                    if r == 0 || row[r] != row[w - 1] {
                        row[w] = row[r];
                        w += 1;
                    }
                }
                w
            })
            .collect();
        let total: usize = kept.iter().sum();
        if total > u32::MAX as usize {
            return Err(CsrError::TooManyEdges);
        }
        let mut offsets = vec![0u32; n + 1];
        let mut targets = Vec::with_capacity(total);
        for u in 0..n {
            targets.extend_from_slice(&raw[counts[u]..counts[u] + kept[u]]);
            offsets[u + 1] = targets.len() as u32;
        }
        Ok(Self { offsets, targets })
    }

    /// A CSR from arrays already canonical (the planner's own concatenation).
    pub(crate) fn from_canonical(offsets: Vec<u32>, targets: Vec<u32>) -> Self {
        Self { offsets, targets }
    }

    /// Builds from lexicographically sorted edges, skipping repeats.
    fn from_sorted(nodes: u32, edges: &[(u32, u32)]) -> Result<Self, CsrError> {
        let mut offsets = vec![0u32; nodes as usize + 1];
        let mut targets = Vec::with_capacity(edges.len());
        let mut last = None;
        for &(source, target) in edges {
            if last == Some((source, target)) {
                continue;
            }
            last = Some((source, target));
            if source >= nodes || target >= nodes {
                return Err(CsrError::NodeOutOfRange {
                    from: source,
                    to: target,
                    nodes,
                });
            }
            if targets.len() == u32::MAX as usize {
                return Err(CsrError::TooManyEdges);
            }
            offsets[source as usize + 1] += 1;
            targets.push(target);
        }
        for u in 0..nodes as usize {
            offsets[u + 1] += offsets[u];
        }
        targets.shrink_to_fit();
        Ok(Self { offsets, targets })
    }

    /// Rebuilds a graph from the arrays of [`Csr::as_parts`] (e.g. loaded from an
    /// artifact), checking every invariant in `O(V + E)`.
    ///
    /// # Errors
    ///
    /// [`CsrError::Malformed`] naming the first invariant that fails.
    pub fn from_parts(offsets: Vec<u32>, targets: Vec<u32>) -> Result<Self, CsrError> {
        let malformed = |reason| Err(CsrError::Malformed { reason });
        let Some(nodes) = offsets.len().checked_sub(1) else {
            return malformed("offsets is empty");
        };
        if nodes > u32::MAX as usize {
            return malformed("more than u32::MAX nodes");
        }
        if offsets[0] != 0 || offsets[nodes] as usize != targets.len() {
            return malformed("offsets do not span targets");
        }
        for w in offsets.windows(2) {
            if w[0] > w[1] {
                return malformed("offsets decrease");
            }
            let list = &targets[w[0] as usize..w[1] as usize];
            if list.windows(2).any(|p| p[0] >= p[1]) {
                return malformed("a successor list is not strictly increasing");
            }
            if list.last().is_some_and(|&v| v as usize >= nodes) {
                return malformed("a target is not a node");
            }
        }
        Ok(Self { offsets, targets })
    }

    /// The raw `(offsets, targets)` arrays, for persistence; see [`Csr::from_parts`].
    pub fn as_parts(&self) -> (&[u32], &[u32]) {
        (&self.offsets, &self.targets)
    }

    /// Number of nodes.
    pub fn num_nodes(&self) -> u32 {
        (self.offsets.len() - 1) as u32
    }

    /// Number of (distinct) edges.
    pub fn num_edges(&self) -> usize {
        self.targets.len()
    }

    /// Successors of `u`, sorted increasingly.
    ///
    /// # Panics
    ///
    /// If `u >= self.num_nodes()`.
    pub fn neighbors(&self, u: u32) -> &[u32] {
        let u = u as usize;
        &self.targets[self.offsets[u] as usize..self.offsets[u + 1] as usize]
    }

    /// Whether the edge `u -> v` exists (`false` for nodes out of range). `O(log deg u)`.
    pub fn has_edge(&self, u: u32, v: u32) -> bool {
        u < self.num_nodes() && self.neighbors(u).binary_search(&v).is_ok()
    }

    /// All edges in lexicographic order.
    pub fn edges(&self) -> impl Iterator<Item = (u32, u32)> + '_ {
        (0..self.num_nodes()).flat_map(move |u| self.neighbors(u).iter().map(move |&v| (u, v)))
    }

    /// The reverse graph (every edge `u -> v` becomes `v -> u`), by counting sort in
    /// `O(V + E)`.
    pub fn transpose(&self) -> Self {
        let nodes = self.offsets.len() - 1;
        let mut offsets = vec![0u32; nodes + 1];
        for &v in &self.targets {
            offsets[v as usize + 1] += 1;
        }
        for v in 0..nodes {
            offsets[v + 1] += offsets[v];
        }
        let mut next = offsets[..nodes].to_vec();
        let mut targets = vec![0u32; self.targets.len()];
        // Sources are visited in increasing order, so every reversed list comes out sorted.
        for u in 0..self.num_nodes() {
            for &v in self.neighbors(u) {
                let slot = &mut next[v as usize];
                targets[*slot as usize] = u;
                *slot += 1;
            }
        }
        Self { offsets, targets }
    }

    /// Heap and inline bytes held by this graph (allocated capacity, not just length).
    pub fn memory_bytes(&self) -> usize {
        std::mem::size_of::<Self>()
            + (self.offsets.capacity() + self.targets.capacity()) * std::mem::size_of::<u32>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::concat::EdgeRows;
    use crate::graph::rows::RowBlock;
    use proptest::prelude::*;

    fn edge_lists() -> impl Strategy<Value = (u32, Vec<(u32, u32)>)> {
        (1u32..40).prop_flat_map(|n| (Just(n), prop::collection::vec((0..n, 0..n), 0..200)))
    }

    proptest! {
        #[test]
        fn round_trip_gives_the_sorted_distinct_edges((n, edges) in edge_lists()) {
            let g = Csr::from_edges(n, &mut edges.clone()).unwrap();
            let mut expected = edges;
            expected.sort_unstable();
            expected.dedup();
            prop_assert_eq!(g.edges().collect::<Vec<_>>(), expected.clone());
            prop_assert_eq!(g.num_edges(), expected.len());
            prop_assert_eq!(g.num_nodes(), n);
            let (offsets, targets) = g.as_parts();
            prop_assert_eq!(&Csr::from_parts(offsets.to_vec(), targets.to_vec()).unwrap(), &g);
            let json = serde_json::to_string(&g).unwrap();
            prop_assert_eq!(serde_json::from_str::<Csr>(&json).unwrap(), g);
        }

        #[test]
        fn transpose_reverses_and_twice_is_identity((n, mut edges) in edge_lists()) {
            let g = Csr::from_edges(n, &mut edges).unwrap();
            let t = g.transpose();
            let mut reversed: Vec<_> = g.edges().map(|(u, v)| (v, u)).collect();
            reversed.sort_unstable();
            prop_assert_eq!(t.edges().collect::<Vec<_>>(), reversed);
            prop_assert_eq!(t.transpose(), g);
        }

        #[test]
        fn parallel_equals_sequential((n, edges) in edge_lists(), cuts in prop::collection::vec(0usize..200, 0..6)) {
            let mut bounds: Vec<usize> = cuts.into_iter().map(|c| c.min(edges.len())).collect();
            bounds.extend([0, edges.len()]);
            bounds.sort_unstable();
            let chunks: Vec<Vec<(u32, u32)>> =
                bounds.windows(2).map(|w| edges[w[0]..w[1]].to_vec()).collect();
            let parallel = Csr::from_edge_chunks(n, &chunks).unwrap();
            let sequential = Csr::from_edges(n, &mut edges.clone()).unwrap();
            prop_assert_eq!(
                serde_json::to_string(&parallel).unwrap(),
                serde_json::to_string(&sequential).unwrap()
            );
            prop_assert_eq!(parallel, sequential);
        }
    }

    proptest! {
        #[test]
        fn row_blocks_equal_sequential((n, edges) in edge_lists(), owner in prop::collection::vec(0usize..4, 40)) {
            // Sources dealt to four blocks at random, each block with its own local order.
            let mut sources: Vec<Vec<u32>> = vec![Vec::new(); 4];
            for u in 0..n {
                sources[owner[u as usize]].push(u);
            }
            for (b, s) in sources.iter_mut().enumerate() {
                if b % 2 == 1 {
                    s.reverse();
                }
            }
            let blocks: Vec<RowBlock> = sources
                .into_iter()
                .map(|src| {
                    let local: Vec<(u32, u32)> = edges
                        .iter()
                        .filter_map(|&(u, v)| {
                            src.iter().position(|&s| s == u).map(|i| (i as u32, v))
                        })
                        .collect();
                    RowBlock::from_local_edges(src, &local)
                })
                .collect();
            let rows = Csr::from_row_blocks(n, &blocks).unwrap();
            let want = Csr::from_edges(n, &mut edges.clone()).unwrap();
            prop_assert_eq!(&rows, &want);
            // The same rows laid out by the build, then concatenated into the CSR.
            let er = EdgeRows::new(n, blocks).unwrap();
            prop_assert_eq!(er.offsets(), want.as_parts().0);
            prop_assert_eq!(er.into_csr(), want);
        }
    }

    #[test]
    fn bad_row_blocks_are_errors() {
        let twice = [
            RowBlock::from_local_edges(vec![0], &[(0, 1)]),
            RowBlock::from_local_edges(vec![0], &[]),
        ];
        assert!(matches!(
            Csr::from_row_blocks(2, &twice),
            Err(CsrError::Malformed { .. })
        ));
        let far = [RowBlock::from_local_edges(vec![1], &[(0, 5)])];
        assert_eq!(
            Csr::from_row_blocks(2, &far),
            Err(CsrError::NodeOutOfRange {
                from: 1,
                to: 5,
                nodes: 2
            })
        );
        let unsorted = [RowBlock {
            sources: vec![0],
            offsets: vec![0, 2],
            targets: vec![1, 0],
        }];
        assert!(matches!(
            Csr::from_row_blocks(2, &unsorted),
            Err(CsrError::Malformed { .. })
        ));
    }

    #[test]
    fn out_of_range_edge_is_an_error() {
        let err = Csr::from_edges(3, &mut [(0, 1), (2, 3)]).unwrap_err();
        assert_eq!(
            err,
            CsrError::NodeOutOfRange {
                from: 2,
                to: 3,
                nodes: 3
            }
        );
        assert!(Csr::from_edge_chunks(0, &[vec![(0, 0)]]).is_err());
    }

    #[test]
    fn empty_graphs() {
        let g = Csr::from_edges(0, &mut []).unwrap();
        assert_eq!((g.num_nodes(), g.num_edges()), (0, 0));
        let g = Csr::from_edges(5, &mut []).unwrap();
        assert!(g.neighbors(4).is_empty());
        assert!(!g.has_edge(4, 4) && !g.has_edge(9, 0));
        assert!(g.memory_bytes() >= 6 * 4);
    }

    #[test]
    fn malformed_parts_are_rejected() {
        for (offsets, targets) in [
            (vec![], vec![]),
            (vec![1, 1], vec![0]),
            (vec![0, 2, 1], vec![0, 1]),
            (vec![0, 2], vec![0, 0]),
            (vec![0, 1], vec![1]),
            (vec![0, 1], vec![0, 0]),
        ] {
            assert!(matches!(
                Csr::from_parts(offsets, targets),
                Err(CsrError::Malformed { .. })
            ));
        }
        let bad = r#"{"offsets":[0,1],"targets":[5]}"#;
        assert!(serde_json::from_str::<Csr>(bad).is_err());
    }
}
