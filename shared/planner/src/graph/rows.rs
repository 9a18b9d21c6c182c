//! Successor lists built by one worker for its own source nodes.
//!
//! Each layer's edges have sources among that layer's nodes only, so a worker can sort
//! its edges into rows locally (cache-sized)
//! and [`super::csr::Csr::from_row_blocks`] only has to concatenate the rows: no global
//! pass over the edge list, no global sort.

use super::csr::CsrError;

/// The rows of the source nodes `sources`: row i (of node `sources[i]`) is
/// `targets[offsets[i]..offsets[i + 1]]`, sorted increasingly and without repeats.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct RowBlock {
    /// Global ids of the block's source nodes.
    pub sources: Vec<u32>,
    /// `sources.len() + 1` offsets into `targets`.
    pub offsets: Vec<u32>,
    /// Concatenated rows.
    pub targets: Vec<u32>,
}

impl RowBlock {
    /// Sorts `edges` = (local source index, global target) into canonical rows.
    ///
    /// # Panics
    ///
    /// If a local index is not below `sources.len()` (a bug of the caller, not input).
    ///
    /// ```
    /// use pingrip_planner::twins::RowBlock;
    /// let b = RowBlock::from_local_edges(vec![7, 3], &[(1, 5), (0, 2), (1, 4), (1, 5)]);
    /// assert_eq!((b.offsets, b.targets), (vec![0, 1, 3], vec![2, 4, 5]));
    /// ```
    pub fn from_local_edges(sources: Vec<u32>, edges: &[(u32, u32)]) -> RowBlock {
        let n = sources.len();
        let mut start = vec![0u32; n + 1];
        for &(s, _) in edges {
            start[s as usize + 1] += 1;
        }
        for i in 0..n {
            start[i + 1] += start[i];
        }
        let mut next = start.clone();
        let mut raw = vec![0u32; edges.len()];
        for &(s, t) in edges {
            raw[next[s as usize] as usize] = t;
            next[s as usize] += 1;
        }
        let mut offsets = Vec::with_capacity(n + 1);
        offsets.push(0u32);
        let mut w = 0usize;
        for i in 0..n {
            let (a, b) = (start[i] as usize, start[i + 1] as usize);
            raw[a..b].sort_unstable();
            for r in a..b {
                if r == a || raw[r] != raw[r - 1] {
                    raw[w] = raw[r];
                    w += 1;
                }
            }
            offsets.push(w as u32);
        }
        raw.truncate(w);
        RowBlock {
            sources,
            offsets,
            targets: raw,
        }
    }

    /// Whether the block is well formed for a graph of `nodes` nodes: offsets matching the
    /// rows, every row sorted and distinct, every node id below `nodes`.
    ///
    /// # Errors
    ///
    /// [`CsrError::NodeOutOfRange`] for the first edge leaving the graph,
    /// [`CsrError::Malformed`] for the other violations.
    pub fn check(&self, nodes: u32) -> Result<(), CsrError> {
        if self.offsets.len() != self.sources.len() + 1
            || self.offsets.windows(2).any(|w| w[0] > w[1])
            || self.offsets.last().copied().unwrap_or(0) as usize != self.targets.len()
        {
            return Err(CsrError::Malformed {
                reason: "a row block's offsets do not match its rows",
            });
        }
        for (i, &s) in self.sources.iter().enumerate() {
            let row = self.row(i);
            if row.windows(2).any(|w| w[0] >= w[1]) {
                return Err(CsrError::Malformed {
                    reason: "a row block's row is not sorted and distinct",
                });
            }
            // Sorted: the last target is the largest.
            let last = row.last().copied().unwrap_or(0);
            if s >= nodes || last >= nodes {
                return Err(CsrError::NodeOutOfRange {
                    from: s,
                    to: last,
                    nodes,
                });
            }
        }
        Ok(())
    }

    /// Row `i` (of node `sources[i]`).
    pub fn row(&self, i: usize) -> &[u32] {
        &self.targets[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }
}
