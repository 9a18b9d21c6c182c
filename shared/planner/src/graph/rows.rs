//! Successor lists built by one worker for its own source nodes.
//!
//! Each layer's edges have sources among that layer's nodes only, so a worker can sort
//! its edges into rows locally (a counting sort over the layer's nodes, cache-sized)
//! and [`super::csr::Csr::from_row_blocks`] only has to concatenate the rows: no global
//! pass over the edge list, no global sort.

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
    /// use pingrip_planner::graph::rows::RowBlock;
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

    /// Row `i` (of node `sources[i]`).
    pub fn row(&self, i: usize) -> &[u32] {
        &self.targets[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }
}
