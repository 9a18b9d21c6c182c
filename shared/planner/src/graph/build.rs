//! Edges of the manipulation graph by 3-D dominance (section 3.2.3, Figure 14).
//!
//! Edge s → s′ (same bottom, s ≠ s′) when the pose of s lies in the closed maximal ICS
//! of s′: θ_s in the range of orientations of s′ at δ*′ and C′_i(x_s, y_s, θ_s, δ*′) ≥ 0.
//! For a pair of layers (A holds the points, B the triangles) θ = θ_A is fixed, the
//! edge normals N_i(θ_A) of B are common to all its grasps, so each pose maps to
//! (x, y)·N_i and each triangle to its thresholds y_i: inside ⇔ dominance.

use super::csr::{Csr, CsrError};
use super::nodes::{Layer, NodeSet, node_pose};
use super::rows::RowBlock;
use crate::dominance::dominance_pairs;
use crate::grasp::Grasp;
use crate::ics::sinusoid::RANGE_EPS;
use crate::ics::{Ics, POSE_EPS};
use rayon::prelude::*;

/// [`Ics::range_contains`] at δ* for a known (cos θ, sin θ): E(δ*, θ) ≥ −ε ⇔
/// A cos α cos θ + A sin α sin θ ≤ δ* − B + ε, so a test costs two products instead of a
/// cosine (it runs for every triangle grasp against every point layer).
#[derive(Debug, Clone, Copy)]
struct TopRange {
    ac: f64,
    as_: f64,
    limit: f64,
}

impl TopRange {
    fn new(r: &Ics) -> TopRange {
        let s = &r.sinusoid;
        let (sa, ca) = s.alpha.sin_cos();
        TopRange {
            ac: s.amplitude * ca,
            as_: s.amplitude * sa,
            limit: r.delta_star - s.offset + RANGE_EPS,
        }
    }

    fn contains(&self, [c, s]: [f64; 2]) -> bool {
        self.ac * c + self.as_ * s <= self.limit
    }
}

/// Buffers one worker reuses for every (point layer, family) problem.
#[derive(Debug, Default)]
struct Scratch {
    tri_grasps: Vec<u32>,
    thresholds: Vec<[f64; 3]>,
    keys: Vec<(u32, i64, i64)>,
    points: Vec<[f64; 3]>,
    tri_kept: Vec<u32>,
    thr_kept: Vec<[f64; 3]>,
    pairs: Vec<(u32, u32)>,
    hits: Vec<Hit>,
}

/// A dominance pair: the grasp at position `pos` of the point layer, shifted by
/// Δ = (dq, dr) relative to grasp `h`, lies in the ICS of `h`. It stands for the edges
/// (g, σ) → (h, σ − Δ) of every σ that fits both on the plate.
#[derive(Debug, Clone, Copy)]
struct Hit {
    h: u32,
    dq: i32,
    dr: i32,
    pos: u32,
}

/// What the edges of one point layer need.
struct GraphInput<'a> {
    grasps: &'a [Grasp],
    regions: &'a [Ics],
    tops: &'a [TopRange],
    nodes: &'a NodeSet,
}

/// Edges from the points of layer `a` to the triangles of the layers `family` (layers
/// of one bottom and one face triple: their edge normals are the same), appended to
/// `out` as (local source, target): one dominance problem for the whole family. The
/// local index of node (a.grasps[p], σ) is `base[p]` + its index among the grasp's nodes.
///
/// Shifting both nodes by the same vector changes neither side of the test, so whether
/// s = (g, σ) lies in the ICS of s′ = (g′, σ′) depends only on Δ = σ − σ′. The points
/// are therefore the grasps of `a` at every relative shift Δ ∈ [−(K−1), K−1]², the
/// thresholds the grasps of the family at their prototype placement, and every
/// dominance pair ((g, Δ), g′) stands for the block of node pairs (σ, σ − Δ) that fit
/// the plate: the dominance works on O(grasps·K²) items whatever the number of nodes.
fn layer_family_edges(input: &GraphInput<'_>, a: &Layer, family: &[&Layer], sc: &mut Scratch) {
    let GraphInput {
        grasps,
        regions,
        tops,
        nodes,
    } = *input;
    let theta = grasps[a.grasps[0] as usize].theta;
    let dir = {
        let (s, c) = theta.sin_cos();
        [c, s]
    };
    let normals = regions[family[0].grasps[0] as usize].edge_normals(theta);
    let k = nodes.k as i64;
    sc.tri_grasps.clear();
    sc.thresholds.clear();
    for &g in family.iter().flat_map(|b| b.grasps.iter()) {
        let r = &regions[g as usize];
        if nodes.of_grasp(g).is_empty() || !tops[g as usize].contains(dir) {
            continue;
        }
        // y_i = (q_i, r_i)·N_i + e_i − d_i δ* with the family's common normals (the
        // same value as `Ics::thresholds`, without recomputing the trigonometry).
        let y: [f64; 3] = std::array::from_fn(|i| {
            let l = &r.lines[i];
            let y = if l.horizontal {
                l.level - r.delta_star
            } else {
                l.q * normals[i][0] + l.r * normals[i][1] + l.e - l.d * r.delta_star
            };
            y - POSE_EPS
        });
        sc.tri_grasps.push(g);
        sc.thresholds.push(y);
    }
    if sc.thresholds.is_empty() {
        return;
    }
    // Only a point above the smallest threshold in every coordinate can dominate one.
    let lo = sc.thresholds.iter().fold([f64::INFINITY; 3], |m, t| {
        std::array::from_fn(|i| m[i].min(t[i]))
    });
    sc.keys.clear();
    sc.points.clear();
    for (pos, &g) in a.grasps.iter().enumerate() {
        if nodes.of_grasp(g).is_empty() {
            continue;
        }
        let gr = &grasps[g as usize];
        for dr in -(k - 1)..k {
            let Some((q0, q1)) = shift_window(gr.x, gr.y + dr as f64, &normals, lo, k) else {
                continue;
            };
            for dq in q0..=q1 {
                let (x, y) = (gr.x + dq as f64, gr.y + dr as f64);
                let p = normals.map(|nr| x * nr[0] + y * nr[1]);
                if (0..3).all(|i| p[i] >= lo[i]) {
                    sc.keys.push((pos as u32, dq, dr));
                    sc.points.push(p);
                }
            }
        }
    }
    // And only a threshold below the largest point in every coordinate is dominated.
    let hi = sc.points.iter().fold([f64::NEG_INFINITY; 3], |m, p| {
        std::array::from_fn(|i| m[i].max(p[i]))
    });
    sc.tri_kept.clear();
    sc.thr_kept.clear();
    for (g, t) in sc.tri_grasps.iter().zip(&sc.thresholds) {
        if (0..3).all(|i| t[i] <= hi[i]) {
            sc.tri_kept.push(*g);
            sc.thr_kept.push(*t);
        }
    }
    sc.pairs.clear();
    dominance_pairs(&sc.points, &sc.thr_kept, &mut sc.pairs);
    for &(p, t) in &sc.pairs {
        let (pos, dq, dr) = sc.keys[p as usize];
        sc.hits.push(Hit {
            h: sc.tri_kept[t as usize],
            dq: dq as i32,
            dr: dr as i32,
            pos,
        });
    }
}

/// The shifts Δq that can put the point of (x + Δq, y) above `lo` in every coordinate: a
/// window one wider on each side than the real one (the points are then tested
/// exactly), within [−(K−1), K−1]; `None` when no shift can.
fn shift_window(
    x: f64,
    y: f64,
    normals: &[[f64; 2]; 3],
    lo: [f64; 3],
    k: i64,
) -> Option<(i64, i64)> {
    let (mut q0, mut q1) = (-(k - 1) as f64, (k - 1) as f64);
    for (nr, lo) in normals.iter().zip(lo) {
        // (x + Δq) n0 + y n1 ≥ lo ⇔ Δq n0 ≥ lo − x n0 − y n1.
        let c = lo - x * nr[0] - y * nr[1];
        if nr[0].abs() < 1e-6 {
            // Δq moves the point by at most (K−1)|n0| here: bound nothing (a division
            // would amplify rounding), unless no shift can reach lo.
            if c > (k - 1) as f64 * nr[0].abs() + 1e-9 {
                return None;
            }
        } else if nr[0] > 0.0 {
            q0 = q0.max((c / nr[0]).floor() - 1.0);
        } else {
            q1 = q1.min((c / nr[0]).ceil() + 1.0);
        }
    }
    (q0 <= q1).then_some((q0 as i64, q1 as i64))
}

/// The block of a hit: the point grasp, the local index of its node at σ = (0, 0) and its
/// row stride, the target grasp's node at σ − Δ = (0, 0) and stride, and the σ ranges
/// (σq in `q`, σr in `r`) for which both nodes fit the plate. `None` for the self-loop.
fn hit_block(input: &GraphInput<'_>, a: &Layer, base: &[u32], hit: &Hit) -> Option<Block> {
    let (grasps, nodes) = (input.grasps, input.nodes);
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

/// Calls `run(first, end)` for each plate row of each hit's block: the local sources
/// `first..end` (consecutive) each get one edge.
fn for_each_block_row(
    input: &GraphInput<'_>,
    a: &Layer,
    base: &[u32],
    hits: &[Hit],
    mut run: impl FnMut(usize, usize),
) {
    for b in hits.iter().filter_map(|h| hit_block(input, a, base, h)) {
        if b.q.0 > b.q.1 {
            continue;
        }
        for sr in b.r.0..=b.r.1 {
            let s = b.source0 + sr * b.source_stride;
            run((s + b.q.0) as usize, (s + b.q.1 + 1) as usize);
        }
    }
}

/// Calls `edge(local source, target)` for every edge of the hits. Sorted by
/// (h, −Δr, −Δq), the hits give every source its targets in increasing order: node
/// (h, σ − Δ) is `first[h] + (σr − Δr)(K − W_h) + σq − Δq`, and two hits never give the
/// same edge (h and Δ determine the target of a source).
fn for_each_edge(
    input: &GraphInput<'_>,
    a: &Layer,
    base: &[u32],
    hits: &[Hit],
    mut edge: impl FnMut(usize, u32),
) {
    for b in hits.iter().filter_map(|h| hit_block(input, a, base, h)) {
        for sr in b.r.0..=b.r.1 {
            let s = b.source0 + sr * b.source_stride;
            let t = b.target0 + sr * b.target_stride;
            for sq in b.q.0..=b.q.1 {
                edge((s + sq) as usize, (t + sq) as u32);
            }
        }
    }
}

/// The rows of every node of layer `a`: its edges to the layers of its bottom.
fn layer_rows(
    input: &GraphInput<'_>,
    fams: &[(u32, Vec<&Layer>)],
    a: &Layer,
    sc: &mut Scratch,
) -> RowBlock {
    let mut sources = Vec::new();
    let mut base = Vec::with_capacity(a.grasps.len());
    for &g in &a.grasps {
        base.push(sources.len() as u32);
        sources.extend(input.nodes.of_grasp(g));
    }
    sc.hits.clear();
    for (_, fam) in fams.iter().filter(|(b, _)| *b == a.bottom) {
        layer_family_edges(input, a, fam, sc);
    }
    sc.hits.sort_unstable_by_key(|h| (h.h, -h.dr, -h.dq));
    // Row lengths first: a hit adds one edge to each source of its block, a run of
    // consecutive local indices per plate row, so a difference array counts them in
    // O(rows of the block). Then the rows are written in place.
    let n = sources.len();
    let mut diff = vec![0i64; n + 1];
    for_each_block_row(input, a, &base, &sc.hits, |s0, s1| {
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
    for_each_edge(input, a, &base, &sc.hits, |s, t| {
        targets[next[s] as usize] = t;
        next[s] += 1;
    });
    RowBlock {
        sources,
        offsets,
        targets,
    }
}

/// Layers grouped by bottom and face triple (each group shares its edge normals).
/// A family key: bottom and face triple.
type FamilyKey = (u32, [u32; 3]);

fn families<'a>(grasps: &[Grasp], nodes: &'a NodeSet) -> Vec<(u32, Vec<&'a Layer>)> {
    let mut keyed: Vec<((u32, [u32; 3]), &Layer)> = nodes
        .layers
        .iter()
        .map(|l| {
            (
                (l.bottom, grasps[l.grasps[0] as usize].pins.map(|p| p.face)),
                l,
            )
        })
        .collect();
    keyed.sort_by_key(|(k, l)| (*k, l.grasps[0]));
    let mut out: Vec<(FamilyKey, Vec<&Layer>)> = Vec::new();
    for (k, l) in keyed {
        match out.last_mut() {
            Some((lk, v)) if *lk == k => v.push(l),
            _ => out.push((k, vec![l])),
        }
    }
    out.into_iter().map(|((b, _), v)| (b, v)).collect()
}

/// Every edge of the graph, in parallel over point layers; deterministic CSR.
pub fn build_edges(grasps: &[Grasp], regions: &[Ics], nodes: &NodeSet) -> Result<Csr, CsrError> {
    let fams = families(grasps, nodes);
    let tops: Vec<TopRange> = regions.iter().map(TopRange::new).collect();
    let input = GraphInput {
        grasps,
        regions,
        tops: &tops,
        nodes,
    };
    let blocks: Vec<RowBlock> = nodes
        .layers
        .par_iter()
        .map_init(Scratch::default, |sc, a| layer_rows(&input, &fams, a, sc))
        .collect();
    Csr::from_row_blocks(nodes.nodes.len() as u32, &blocks)
}

/// The brute-force reference: every ordered node pair of a bottom, tested with
/// [`Ics::contains_pose`] on the shifted region. O(V²); for tests at small K.
pub fn build_edges_brute(
    grasps: &[Grasp],
    regions: &[Ics],
    nodes: &NodeSet,
) -> Result<Csr, CsrError> {
    let n = nodes.nodes.len() as u32;
    let chunks: Vec<Vec<(u32, u32)>> = (0..n)
        .into_par_iter()
        .map(|t| {
            let tn = nodes.nodes[t as usize];
            let g = &grasps[tn.grasp as usize];
            let r = regions[tn.grasp as usize].shifted(tn.sq as f64, tn.sr as f64);
            let mut out = Vec::new();
            for s in 0..n {
                let sn = nodes.nodes[s as usize];
                if s == t || grasps[sn.grasp as usize].bottom != g.bottom {
                    continue;
                }
                let [x, y, th] = node_pose(grasps, &sn);
                if r.contains_pose(x, y, th, r.delta_star) {
                    out.push((s, t));
                }
            }
            out
        })
        .collect();
    Csr::from_edge_chunks(n, &chunks)
}
