//! The concatenation of row blocks into the graph's CSR arrays ([`super::csr::Csr`]),
//! from the rows the build leaves ([`EdgeRows`]).

use super::csr::{Csr, CsrError};
use super::rows::RowBlock;
use rayon::prelude::*;

/// (block, row) of a node in no block.
const NONE: (u32, u32) = (u32::MAX, 0);

/// Where each node's row is, and the CSR offsets of the concatenation.
#[derive(Debug, Clone)]
pub(crate) struct Layout {
    /// (block, row) of each node; [`NONE`] for a node in no block.
    row_of: Vec<(u32, u32)>,
    /// `nodes + 1` offsets.
    pub(crate) offsets: Vec<u32>,
}

impl Layout {
    /// The layout of checked blocks on `nodes` nodes.
    pub(crate) fn new(nodes: u32, blocks: &[RowBlock]) -> Result<Layout, CsrError> {
        let n = nodes as usize;
        let mut row_of = vec![NONE; n];
        for (b, block) in blocks.iter().enumerate() {
            for (i, &s) in block.sources.iter().enumerate() {
                if row_of[s as usize] != NONE {
                    return Err(CsrError::Malformed {
                        reason: "a node is the source of two row blocks",
                    });
                }
                row_of[s as usize] = (b as u32, i as u32);
            }
        }
        let mut offsets = Vec::with_capacity(n + 1);
        offsets.push(0u32);
        let mut total = 0usize;
        for r in &row_of {
            total += row(blocks, *r).len();
            if total > u32::MAX as usize {
                return Err(CsrError::TooManyEdges);
            }
            offsets.push(total as u32);
        }
        Ok(Layout { row_of, offsets })
    }

    /// Number of edges.
    pub(crate) fn num_edges(&self) -> usize {
        self.offsets.last().copied().unwrap_or(0) as usize
    }

    /// Writes the rows of every node, in node order, into `dst` (`num_edges` long) with
    /// `put`, in parallel: node ranges of about 64 K targets, each its own slice.
    pub(crate) fn copy_rows<T: Send>(
        &self,
        blocks: &[RowBlock],
        dst: &mut [T],
        put: impl Fn(&mut T, u32) + Sync,
    ) {
        debug_assert_eq!(dst.len(), self.num_edges());
        let (offsets, n) = (&self.offsets, self.row_of.len());
        let mut pieces: Vec<(std::ops::Range<usize>, &mut [T])> = Vec::new();
        let mut rest: &mut [T] = dst;
        let mut u0 = 0usize;
        while u0 < n {
            let mut u1 = u0 + 1;
            while u1 < n && (offsets[u1] - offsets[u0]) < (1 << 16) {
                u1 += 1;
            }
            let (piece, tail) = rest.split_at_mut((offsets[u1] - offsets[u0]) as usize);
            pieces.push((u0..u1, piece));
            rest = tail;
            u0 = u1;
        }
        pieces.into_par_iter().for_each(|(nodes, piece)| {
            let mut at = 0;
            for r in &self.row_of[nodes] {
                let src = row(blocks, *r);
                for (d, s) in piece[at..at + src.len()].iter_mut().zip(src) {
                    put(d, *s);
                }
                at += src.len();
            }
        });
    }
}

fn row(blocks: &[RowBlock], (b, i): (u32, u32)) -> &[u32] {
    if b == u32::MAX {
        &[]
    } else {
        blocks[b as usize].row(i as usize)
    }
}

/// A graph's edges as the build leaves them: the canonical rows of each worker's
/// sources, laid out in node order but not yet concatenated.
#[derive(Debug, Clone)]
pub struct EdgeRows {
    blocks: Vec<RowBlock>,
    layout: Layout,
}

impl EdgeRows {
    /// The rows of checked `blocks` on `nodes` nodes.
    pub(crate) fn new(nodes: u32, blocks: Vec<RowBlock>) -> Result<EdgeRows, CsrError> {
        let layout = Layout::new(nodes, &blocks)?;
        Ok(EdgeRows { blocks, layout })
    }

    /// The CSR offsets: `nodes + 1` of them, from 0 to [`EdgeRows::num_edges`].
    pub fn offsets(&self) -> &[u32] {
        &self.layout.offsets
    }

    /// Number of edges.
    pub fn num_edges(&self) -> usize {
        self.layout.num_edges()
    }

    /// The graph's own CSR, the same as [`Csr::from_row_blocks`] on the blocks.
    pub fn into_csr(self) -> Csr {
        let mut targets = vec![0u32; self.num_edges()];
        self.layout
            .copy_rows(&self.blocks, &mut targets, |d, s| *d = s);
        Csr::from_canonical(self.layout.offsets, targets)
    }
}

impl Csr {
    /// Concatenates rows built by workers ([`RowBlock`]), each block holding the
    /// canonical rows of its own source nodes. Nodes in no block have no successors. The
    /// result is identical to [`Csr::from_edges`] on all the blocks' edges.
    ///
    /// # Errors
    ///
    /// [`CsrError::NodeOutOfRange`] for an edge with an endpoint `>= nodes`,
    /// [`CsrError::Malformed`] if a node is the source of two blocks' rows or a block is
    /// not canonical, [`CsrError::TooManyEdges`] beyond `u32::MAX` edges.
    ///
    /// ```
    /// use pingrip_planner::{Csr, twins::RowBlock};
    /// let blocks = [
    ///     RowBlock::from_local_edges(vec![2], &[(0, 0), (0, 1)]),
    ///     RowBlock::from_local_edges(vec![0], &[(0, 2)]),
    /// ];
    /// let g = Csr::from_row_blocks(3, &blocks)?;
    /// assert_eq!(g, Csr::from_edges(3, &mut vec![(2, 0), (2, 1), (0, 2)])?);
    /// # Ok::<(), pingrip_planner::CsrError>(())
    /// ```
    pub fn from_row_blocks(nodes: u32, blocks: &[RowBlock]) -> Result<Self, CsrError> {
        blocks.par_iter().try_for_each(|b| b.check(nodes))?;
        Self::concat_row_blocks(nodes, blocks)
    }

    /// The rows of checked blocks, in node order. Nodes in no block get none.
    fn concat_row_blocks(nodes: u32, blocks: &[RowBlock]) -> Result<Self, CsrError> {
        let layout = Layout::new(nodes, blocks)?;
        let mut targets = vec![0u32; layout.num_edges()];
        layout.copy_rows(blocks, &mut targets, |d, s| *d = s);
        Ok(Self::from_canonical(layout.offsets, targets))
    }
}
