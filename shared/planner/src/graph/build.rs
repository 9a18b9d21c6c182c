//! Edges of the manipulation graph by 3-D dominance (section 3.2.3, Figure 14).
//!
//! Edge s → s′ (same bottom, s ≠ s′) when the pose of s lies in the closed maximal ICS
//! of s′: θ_s in the range of orientations of s′ at δ*′ and C′_i(x_s, y_s, θ_s, δ*′) ≥ 0.
//! For a pair of layers (A holds the points, B the triangles) θ = θ_A is fixed, the
//! edge normals N_i(θ_A) of B are common to all its grasps, so each pose maps to
//! (x, y)·N_i and each triangle to its thresholds y_i: inside ⇔ dominance.

use super::csr::{Csr, CsrError};
use super::nodes::{Layer, NodeSet, node_pose};
use crate::dominance::dominance_pairs;
use crate::grasp::Grasp;
use crate::ics::{Ics, POSE_EPS};
use rayon::prelude::*;

/// Edges from the points of layer `a` to the triangles of the layers `family` (layers
/// of one bottom and one face triple: their edge normals are the same), appended to
/// `out`: one dominance problem for the whole family.
///
/// Shifting both nodes by the same vector changes neither side of the test, so whether
/// s = (g, σ) lies in the ICS of s′ = (g′, σ′) depends only on Δ = σ − σ′. The points
/// are therefore the grasps of `a` at every relative shift Δ ∈ [−(K−1), K−1]², the
/// thresholds the grasps of the family at their prototype placement, and every
/// dominance pair ((g, Δ), g′) stands for the block of node pairs (σ, σ − Δ) that fit
/// the plate: the dominance works on O(grasps·K²) items whatever the number of nodes.
pub fn layer_family_edges(
    grasps: &[Grasp],
    regions: &[Ics],
    nodes: &NodeSet,
    a: &Layer,
    family: &[&Layer],
    out: &mut Vec<(u32, u32)>,
) {
    let theta = grasps[a.grasps[0] as usize].theta;
    let normals = regions[family[0].grasps[0] as usize].edge_normals(theta);
    let k = nodes.k as i64;
    let mut tri_grasps: Vec<u32> = Vec::new();
    let mut thresholds: Vec<[f64; 3]> = Vec::new();
    for &g in family.iter().flat_map(|b| b.grasps.iter()) {
        let r = &regions[g as usize];
        if nodes.of_grasp(g).is_empty() || !r.range_contains(theta, r.delta_star) {
            continue;
        }
        // y_i = (q_i, r_i)·N_i + e_i − d_i δ* with the family's common normals (the
        // same value as `Ics::thresholds`, without recomputing the trigonometry).
        let base: [f64; 3] = std::array::from_fn(|i| {
            let l = &r.lines[i];
            if l.horizontal {
                l.level - r.delta_star
            } else {
                l.q * normals[i][0] + l.r * normals[i][1] + l.e - l.d * r.delta_star
            }
        });
        tri_grasps.push(g);
        thresholds.push(base.map(|y| y - POSE_EPS));
    }
    if thresholds.is_empty() {
        return;
    }
    let mut pt_keys: Vec<(u32, i64, i64)> = Vec::new();
    let mut points: Vec<[f64; 3]> = Vec::new();
    for &g in &a.grasps {
        if nodes.of_grasp(g).is_empty() {
            continue;
        }
        let gr = &grasps[g as usize];
        for dr in -(k - 1)..k {
            for dq in -(k - 1)..k {
                let (x, y) = (gr.x + dq as f64, gr.y + dr as f64);
                pt_keys.push((g, dq, dr));
                points.push(normals.map(|nr| x * nr[0] + y * nr[1]));
            }
        }
    }
    // Only a point above the smallest threshold in every coordinate can dominate one.
    let lo = thresholds.iter().fold([f64::INFINITY; 3], |m, t| {
        std::array::from_fn(|i| m[i].min(t[i]))
    });
    let mut kept_keys: Vec<(u32, i64, i64)> = Vec::with_capacity(points.len());
    let mut kept: Vec<[f64; 3]> = Vec::with_capacity(points.len());
    for (key, p) in pt_keys.iter().zip(&points) {
        if (0..3).all(|i| p[i] >= lo[i]) {
            kept_keys.push(*key);
            kept.push(*p);
        }
    }
    // And only a threshold below the largest point in every coordinate is dominated.
    let hi = kept.iter().fold([f64::NEG_INFINITY; 3], |m, p| {
        std::array::from_fn(|i| m[i].max(p[i]))
    });
    let mut tri_kept: Vec<u32> = Vec::with_capacity(thresholds.len());
    let mut thr_kept: Vec<[f64; 3]> = Vec::with_capacity(thresholds.len());
    for (g, t) in tri_grasps.iter().zip(&thresholds) {
        if (0..3).all(|i| t[i] <= hi[i]) {
            tri_kept.push(*g);
            thr_kept.push(*t);
        }
    }
    let mut pairs = Vec::new();
    dominance_pairs(&kept, &thr_kept, &mut pairs);
    for (p, t) in pairs {
        let (g, dq, dr) = kept_keys[p as usize];
        let h = tri_kept[t as usize];
        let (wg, hg) = grasps[g as usize].extent();
        let (wh, hh) = grasps[h as usize].extent();
        let (wg, hg, wh, hh) = (wg as i64, hg as i64, wh as i64, hh as i64);
        // σ valid for g: [0, K−1−W_g]; σ − Δ valid for h: [Δ, K−1−W_h+Δ].
        let q0 = dq.max(0);
        let q1 = (k - 1 - wg).min(k - 1 - wh + dq);
        let r0 = dr.max(0);
        let r1 = (k - 1 - hg).min(k - 1 - hh + dr);
        for sr in r0..=r1 {
            for sq in q0..=q1 {
                if g == h && dq == 0 && dr == 0 {
                    continue;
                }
                let s = nodes.at(g, wg as u32, sq as u32, sr as u32);
                let t = nodes.at(h, wh as u32, (sq - dq) as u32, (sr - dr) as u32);
                out.push((s, t));
            }
        }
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
    let chunks: Vec<Vec<(u32, u32)>> = nodes
        .layers
        .par_iter()
        .map(|a| {
            let mut out = Vec::new();
            for (_, fam) in fams.iter().filter(|(b, _)| *b == a.bottom) {
                layer_family_edges(grasps, regions, nodes, a, fam, &mut out);
            }
            out
        })
        .collect();
    Csr::from_edge_chunks(nodes.nodes.len() as u32, &chunks)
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
