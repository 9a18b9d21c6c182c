//! Edges of the manipulation graph by 3-D dominance (section 3.2.3, Figure 14).
//!
//! Edge s → s′ (same bottom, s ≠ s′) when the pose of s lies in the closed maximal ICS
//! of s′: θ_s in the range of orientations of s′ at δ*′ and C′_i(x_s, y_s, θ_s, δ*′) ≥ 0.
//! For a pair of layers (A holds the points, B the triangles) θ = θ_A is fixed, the
//! edge normals N_i(θ_A) of B are common to all its grasps, so each pose maps to
//! (x, y)·N_i and each triangle to its thresholds y_i: inside ⇔ dominance.

use super::budget::{GraphBuildError, GraphMeter};
use super::concat::EdgeRows;
use super::csr::{Csr, CsrError};
use super::hits::{Hit, rows_from_hits};
use super::nodes::{Layer, NodeSet, node_pose};
use super::rows::RowBlock;
use crate::dominance::dominance_pairs;
use crate::grasp::Grasp;
use crate::grasp::budget::Budget;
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

/// What the edges need of one region grasp of a family, packed: its range test at δ* and
/// its threshold constants, y_i = q_i N_i,x + r_i N_i,y + c_i with c_i = e_i − d_i δ*
/// (c_i = level_i − δ* and N_i = 0 for a horizontal face, as in `Ics::thresholds`).
#[derive(Debug, Clone, Copy)]
struct RegionItem {
    grasp: u32,
    top: TopRange,
    q: [f64; 3],
    r: [f64; 3],
    c: [f64; 3],
}

impl RegionItem {
    fn new(grasp: u32, r: &Ics) -> RegionItem {
        let l = &r.lines;
        RegionItem {
            grasp,
            top: TopRange::new(r),
            q: l.map(|l| l.q),
            r: l.map(|l| l.r),
            c: l.map(|l| {
                if l.horizontal {
                    l.level - r.delta_star
                } else {
                    l.e - l.d * r.delta_star
                }
            }),
        }
    }
}

/// The layers of one bottom and face triple (their edge normals are the same) and their
/// region grasps that have nodes.
#[derive(Debug)]
struct Family<'a> {
    bottom: u32,
    layers: Vec<&'a Layer>,
    items: Vec<RegionItem>,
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

/// What the edges of one point layer need.
struct GraphInput<'a> {
    grasps: &'a [Grasp],
    regions: &'a [Ics],
    nodes: &'a NodeSet,
}

/// Edges from the points of layer `a` to the triangles of the layers `family` (layers
/// of one bottom and one face triple: their edge normals are the same), appended to
/// `sc.hits` as dominance pairs: one dominance problem for the whole family.
///
/// Shifting both nodes by the same vector changes neither side of the test, so whether
/// s = (g, σ) lies in the ICS of s′ = (g′, σ′) depends only on Δ = σ − σ′. The points
/// are therefore the grasps of `a` at every relative shift Δ ∈ [−(K−1), K−1]², the
/// thresholds the grasps of the family at their prototype placement, and every
/// dominance pair ((g, Δ), g′) stands for the block of node pairs (σ, σ − Δ) that fit
/// the plate: the dominance works on O(grasps·K²) items whatever the number of nodes.
fn layer_family_edges(input: &GraphInput<'_>, a: &Layer, family: &Family<'_>, sc: &mut Scratch) {
    let GraphInput {
        grasps,
        regions,
        nodes,
    } = *input;
    let theta = grasps[a.grasps[0] as usize].theta;
    let dir = {
        let (s, c) = theta.sin_cos();
        [c, s]
    };
    let normals = regions[family.layers[0].grasps[0] as usize].edge_normals(theta);
    let k = nodes.k as i64;
    sc.tri_grasps.clear();
    sc.thresholds.clear();
    for item in family.items.iter().filter(|it| it.top.contains(dir)) {
        // The same value as `Ics::thresholds`, with the family's common normals.
        let y: [f64; 3] = std::array::from_fn(|i| {
            item.q[i] * normals[i][0] + item.r[i] * normals[i][1] + item.c[i] - POSE_EPS
        });
        sc.tri_grasps.push(item.grasp);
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
        let (gx, gy) = (grasps[g as usize].x, grasps[g as usize].y);
        for dr in -(k - 1)..k {
            let Some((q0, q1)) = shift_window(gx, gy + dr as f64, &normals, lo, k) else {
                continue;
            };
            for dq in q0..=q1 {
                let (x, y) = (gx + dq as f64, gy + dr as f64);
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

/// The rows of every node of layer `a`: its edges to the layers of its bottom.
fn layer_rows(
    input: &GraphInput<'_>,
    fams: &[Family<'_>],
    a: &Layer,
    sc: &mut Scratch,
) -> RowBlock {
    let sources: Vec<u32> = a
        .grasps
        .iter()
        .flat_map(|&g| input.nodes.of_grasp(g))
        .collect();
    sc.hits.clear();
    for fam in fams.iter().filter(|f| f.bottom == a.bottom) {
        layer_family_edges(input, a, fam, sc);
    }
    rows_from_hits(input.grasps, input.nodes, a, sources, &mut sc.hits)
}

/// A family key: bottom and face triple.
type FamilyKey = (u32, [u32; 3]);

/// Layers grouped by bottom and face triple, with their region grasps.
fn families<'a>(grasps: &[Grasp], regions: &[Ics], nodes: &'a NodeSet) -> Vec<Family<'a>> {
    let mut keyed: Vec<(FamilyKey, &Layer)> = nodes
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
    out.into_iter()
        .map(|((bottom, _), layers)| {
            let items = layers
                .iter()
                .flat_map(|l| l.grasps.iter())
                .filter(|&&g| !nodes.of_grasp(g).is_empty())
                .map(|&g| RegionItem::new(g, &regions[g as usize]))
                .collect();
            Family {
                bottom,
                layers,
                items,
            }
        })
        .collect()
}

/// Every edge of the graph, in parallel over point layers: each layer's canonical rows,
/// laid out in node order ([`EdgeRows`], then concatenated into the graph's CSR).
pub fn build_rows(
    grasps: &[Grasp],
    regions: &[Ics],
    nodes: &NodeSet,
    meter: &GraphMeter,
) -> Result<EdgeRows, GraphBuildError> {
    let fams = families(grasps, regions, nodes);
    let input = GraphInput {
        grasps,
        regions,
        nodes,
    };
    let blocks: Vec<Option<RowBlock>> = nodes
        .layers
        .par_iter()
        .map_init(Scratch::default, |sc, a| {
            if !meter.add_edges(0) {
                return None; // past the budget: the build ends with its error
            }
            let block = layer_rows(&input, &fams, a, sc);
            meter.add_edges(block.targets.len() as u64);
            Some(block)
        })
        .collect();
    if let Some(over) = meter.verdict() {
        return Err(over.into());
    }
    let blocks: Vec<RowBlock> = blocks.into_iter().flatten().collect();
    let n = nodes.nodes.len() as u32;
    // The planner's own blocks are canonical: checked in debug builds only (so in the
    // tests, which also compare them with the brute force).
    if cfg!(debug_assertions) {
        blocks.par_iter().try_for_each(|b| b.check(n))?;
    }
    Ok(EdgeRows::new(n, blocks)?)
}

/// Every edge of the graph, in parallel over point layers; deterministic CSR.
pub fn build_edges(grasps: &[Grasp], regions: &[Ics], nodes: &NodeSet) -> Result<Csr, CsrError> {
    let unlimited = GraphMeter::new(Budget::UNLIMITED);
    match build_rows(grasps, regions, nodes, &unlimited) {
        Ok(rows) => Ok(rows.into_csr()),
        Err(GraphBuildError::Csr(e)) => Err(e),
        Err(e) => unreachable!("no limit to pass: {e}"),
    }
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
