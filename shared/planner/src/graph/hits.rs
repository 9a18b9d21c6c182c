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

/// The point layer whose rows are being built: `base[p]` is the local index of the first
/// node of `a.grasps[p]`.
#[derive(Clone, Copy)]
struct Ctx<'a> {
    grasps: &'a [Grasp],
    nodes: &'a NodeSet,
    a: &'a Layer,
    base: &'a [u32],
}

/// The rows of the nodes `sources` of layer `a` (grasp by grasp, `base` giving each
/// grasp's first local index) from the layer's dominance pairs. Sorts `hits`.
pub(super) fn rows_from_hits(
    grasps: &[Grasp],
    nodes: &NodeSet,
    a: &Layer,
    sources: Vec<u32>,
    base: &[u32],
    hits: &mut [Hit],
) -> RowBlock {
    hits.sort_unstable_by_key(|h| (h.h, -h.dr, -h.dq));
    let ctx = Ctx {
        grasps,
        nodes,
        a,
        base,
    };
    let blocks: Vec<Block> = hits
        .iter()
        .filter_map(|h| hit_block(&ctx, h))
        .filter(|b| b.q.0 <= b.q.1 && b.r.0 <= b.r.1)
        .collect();
    // Row lengths first: a hit adds one edge to each source of its block, a run of
    // consecutive local indices per plate row, so a difference array counts them in
    // O(rows of the block). Then the rows are written in place.
    let n = sources.len();
    let mut diff = vec![0i64; n + 1];
    for_each_block_row(&blocks, |s0, s1| {
        diff[s0] += 1;
        diff[s1] -= 1;
    });
    let mut offsets = Vec::with_capacity(n + 1);
    offsets.push(0u32);
    let (mut len, mut total) = (0i64, 0i64);
    for d in &diff[..n] {
        len += d;
        total += len;
        offsets.push(total as u32);
    }
    let mut next = offsets.clone();
    let mut targets = vec![0u32; offsets[sources.len()] as usize];
    for_each_edge(&blocks, |s, t| {
        targets[next[s] as usize] = t;
        next[s] += 1;
    });
    RowBlock {
        sources,
        offsets,
        targets,
    }
}

/// The block of a hit: its source (local index) and target (node id) as affine functions
/// of the shift σ, and the σ ranges (σq in `q`, σr in `r`) for which both nodes fit the
/// plate. `None` for the self-loop (same grasp, Δ = 0).
fn hit_block(ctx: &Ctx<'_>, hit: &Hit) -> Option<Block> {
    let Ctx {
        grasps,
        nodes,
        a,
        base,
    } = *ctx;
    let k = nodes.k as i64;
    let g = a.grasps[hit.pos as usize];
    let (dq, dr) = (hit.dq as i64, hit.dr as i64);
    if g == hit.h && dq == 0 && dr == 0 {
        return None;
    }
    let (wg, hg) = grasps[g as usize].extent();
    let (wh, hh) = grasps[hit.h as usize].extent();
    let (wg, hg, wh, hh) = (wg as i64, hg as i64, wh as i64, hh as i64);
    // σ valid for g: [0, K−1−W_g]; σ − Δ valid for h: [Δ, K−1−W_h+Δ].
    Some(Block {
        source0: base[hit.pos as usize] as i64,
        source_stride: k - wg,
        target0: nodes.first[hit.h as usize] as i64 - dr * (k - wh) - dq,
        target_stride: k - wh,
        q: (dq.max(0), (k - 1 - wg).min(k - 1 - wh + dq)),
        r: (dr.max(0), (k - 1 - hg).min(k - 1 - hh + dr)),
    })
}

/// See [`hit_block`]: source (σ) = `source0 + σr·source_stride + σq`, target likewise.
#[derive(Debug, Clone, Copy)]
struct Block {
    source0: i64,
    source_stride: i64,
    target0: i64,
    target_stride: i64,
    q: (i64, i64),
    r: (i64, i64),
}

/// Calls `run(first, end)` for each plate row of each (non-empty) block: the local sources
/// `first..end` (consecutive) each get one edge.
fn for_each_block_row(blocks: &[Block], mut run: impl FnMut(usize, usize)) {
    for b in blocks {
        for sr in b.r.0..=b.r.1 {
            let s = b.source0 + sr * b.source_stride;
            run((s + b.q.0) as usize, (s + b.q.1 + 1) as usize);
        }
    }
}

/// Calls `edge(local source, target)` for every edge of the blocks. From hits sorted by
/// (h, −Δr, −Δq), the blocks give every source its targets in increasing order: node
/// (h, σ − Δ) is `first[h] + (σr − Δr)(K − W_h) + σq − Δq`, and two hits never give the
/// same edge (h and Δ determine the target of a source).
fn for_each_edge(blocks: &[Block], mut edge: impl FnMut(usize, u32)) {
    for b in blocks {
        for sr in b.r.0..=b.r.1 {
            let s = b.source0 + sr * b.source_stride;
            let t = b.target0 + sr * b.target_stride;
            for sq in b.q.0..=b.q.1 {
                edge((s + sq) as usize, (t + sq) as u32);
            }
        }
    }
}
