//! From dominance pairs to rows: each pair (a point grasp shifted by Δ, a region grasp)
//! stands for a block of edges, one per shift σ that puts both nodes on the plate.

use super::nodes::{Layer, NodeSet};
use super::rows::RowBlock;
use crate::grasp::Grasp;

/// A dominance pair: the grasp at position `pos` of the point layer, shifted by
/// Δ = (dq, dr) relative to grasp `h`, lies in the ICS of `h`. It stands for the edges
/// (g, σ) → (h, σ − Δ) of every σ that fits both on the plate.
#[derive(Debug, Clone, Copy)]
pub(super) struct Hit {
    pub(super) h: u32,
    pub(super) dq: i32,
    pub(super) dr: i32,
    pub(super) pos: u32,
}

/// The edges of one hit: target(σ) = `target0 + σr·stride + σq` for σq in `q`, σr in `r`
/// (the shifts for which both nodes fit the plate; inclusive bounds).
#[derive(Debug, Clone, Copy)]
struct Block {
    target0: i64,
    stride: i64,
    q: (i64, i64),
    r: (i64, i64),
}

impl Block {
    /// The block of `hit` for the point grasp `g`, `None` for the self-loop (same grasp,
    /// Δ = 0) and for blocks without a shift.
    fn new(grasps: &[Grasp], nodes: &NodeSet, g: u32, hit: &Hit) -> Option<Block> {
        let k = nodes.k as i64;
        let (dq, dr) = (hit.dq as i64, hit.dr as i64);
        if g == hit.h && dq == 0 && dr == 0 {
            return None;
        }
        let (wg, hg) = grasps[g as usize].extent();
        let (wh, hh) = grasps[hit.h as usize].extent();
        let (wg, hg, wh, hh) = (wg as i64, hg as i64, wh as i64, hh as i64);
        // σ valid for g: [0, K−1−W_g]; σ − Δ valid for h: [Δ, K−1−W_h+Δ]. Node
        // (h, σ − Δ) is first[h] + (σr − Δr)(K − W_h) + σq − Δq.
        let b = Block {
            target0: nodes.first[hit.h as usize] as i64 - dr * (k - wh) - dq,
            stride: k - wh,
            q: (dq.max(0), (k - 1 - wg).min(k - 1 - wh + dq)),
            r: (dr.max(0), (k - 1 - hg).min(k - 1 - hh + dr)),
        };
        (b.q.0 <= b.q.1 && b.r.0 <= b.r.1).then_some(b)
    }

    fn target(&self, sq: i64, sr: i64) -> Option<u32> {
        let inside = self.q.0 <= sq && sq <= self.q.1 && self.r.0 <= sr && sr <= self.r.1;
        inside.then(|| (self.target0 + sr * self.stride + sq) as u32)
    }
}

/// The rows of the nodes `sources` of layer `a` (grasp by grasp, each grasp's nodes in
/// its own order: σr major, then σq) from the layer's dominance pairs. Sorts `hits`.
///
/// Sorted by (pos, h, −Δr, −Δq), the hits of one point grasp give each of its nodes its
/// targets in increasing order (h first, then σ − Δ row-major), and two hits never give
/// the same edge (h and Δ fix the target of a source). So each row is written once, in
/// order, node after node: no counting pass, no scatter, no sort of the rows.
pub(super) fn rows_from_hits(
    grasps: &[Grasp],
    nodes: &NodeSet,
    a: &Layer,
    sources: Vec<u32>,
    hits: &mut [Hit],
) -> RowBlock {
    hits.sort_unstable_by_key(|h| (h.pos, h.h, -h.dr, -h.dq));
    let k = nodes.k as i64;
    let mut offsets = Vec::with_capacity(sources.len() + 1);
    offsets.push(0u32);
    let mut targets: Vec<u32> = Vec::with_capacity(4 * hits.len());
    let mut blocks: Vec<Block> = Vec::new();
    let mut rest: &[Hit] = hits;
    for (pos, &g) in a.grasps.iter().enumerate() {
        let mine = rest.partition_point(|h| h.pos as usize <= pos);
        let (of_g, tail) = rest.split_at(mine);
        rest = tail;
        if nodes.of_grasp(g).is_empty() {
            continue;
        }
        blocks.clear();
        blocks.extend(of_g.iter().filter_map(|h| Block::new(grasps, nodes, g, h)));
        let (wg, hg) = grasps[g as usize].extent();
        for sr in 0..=(k - 1 - hg as i64) {
            for sq in 0..=(k - 1 - wg as i64) {
                targets.extend(blocks.iter().filter_map(|b| b.target(sq, sr)));
                offsets.push(targets.len() as u32);
            }
        }
    }
    debug_assert_eq!(offsets.len(), sources.len() + 1);
    RowBlock {
        sources,
        offsets,
        targets,
    }
}
