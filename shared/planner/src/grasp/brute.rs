//! The brute-force reference enumerator: every pin-position triple in the window and
//! every height combination, tested with Lemma 1 directly. No pruning at all; used to
//! show the pruned planner is lossless. It walks all `C(n, 3)` face triples of every
//! bottom: for small parts only.

use super::enumerate::to_grasp;
use super::lemma1;
use super::quadruple::{Found, for_each_window_candidate};
use super::units::{Quadruple, all_quadruples, unit_index};
use super::{Grasp, GraspSet};
use crate::equilibrium::{EquilibriumMap, positive_mu};
use crate::gripper::Gripper;
use crate::prepared::PreparedPart;
use rayon::prelude::*;

/// Every Lemma-1 grasp by exhaustive search (same order and fields as the planner).
pub fn enumerate_brute(prep: &PreparedPart, gripper: &Gripper, paper: bool) -> GraspSet {
    let k = gripper.grid;
    let top = gripper.height_levels as i64 - 1;
    let step = gripper.step();
    let quads: Vec<Quadruple> = all_quadruples(prep).collect();
    let per_quad: Vec<Vec<Grasp>> = quads
        .par_iter()
        .map(|q| {
            let unit = unit_index(prep, *q);
            let bottom = &prep.bottoms[q.bottom as usize];
            let faces = q.faces.map(|f| &bottom.pin_faces[f as usize]);
            let Some(mu) = positive_mu(faces) else {
                return Vec::new();
            };
            let map = EquilibriumMap::new(faces, mu);
            let mut out = Vec::new();
            for_each_window_candidate(k, |d2, d3| {
                let pos = [(0, 0), d2, d3];
                let qf = pos.map(|(a, b)| [a as f64, b as f64]);
                let Some(o) = lemma1::orientation(faces, mu, qf) else {
                    return;
                };
                for h2 in -top..=top {
                    for h3 in -top..=top {
                        if 0.max(h2).max(h3) - 0.min(h2).min(h3) > top {
                            continue;
                        }
                        let h = [0.0, h2 as f64 * step, h3 as f64 * step];
                        if let Ok(sol) = lemma1::check(faces, &bottom.support_edges, &map, &o, h) {
                            let f = Found {
                                pos,
                                steps: [0, h2, h3],
                                theta: o.theta,
                                sol,
                            };
                            out.push(to_grasp(prep, bottom, gripper, *q, unit, mu, &f, paper));
                        }
                    }
                }
            });
            out
        })
        .collect();
    GraspSet {
        grasps: per_quad.into_iter().flatten().collect(),
        per_bottom: Vec::new(),
        partial: None,
    }
}

/// The paper's walk: every face quadruple of every bottom, in lexicographic order, each
/// run with `pruning` alone (no pair test, no angular listing), and the per-bottom
/// counts summed over all of them. The enumeration must give the same grasps, in the
/// same order, and the same counts. `C(n, 3)` per bottom: small and mid-size parts only.
pub fn enumerate_every_triple(
    prep: &PreparedPart,
    gripper: &Gripper,
    pruning: super::Pruning,
    paper: bool,
) -> GraspSet {
    let d = super::quadruple::Discrete {
        k: gripper.grid,
        levels: gripper.height_levels,
        step: gripper.step(),
    };
    let mut per_bottom = super::BottomSummary::blank(prep);
    let mut grasps = Vec::new();
    // One first face at a time: memory holds one face's quadruples, not the part's.
    for (b, bottom) in prep.bottoms.iter().enumerate() {
        let n = bottom.pin_faces.len() as u32;
        for i in 0..n {
            let quads: Vec<Quadruple> = (i + 1..n)
                .flat_map(|j| (j + 1..n).map(move |k| [i, j, k]))
                .map(|faces| Quadruple {
                    bottom: b as u32,
                    faces,
                })
                .collect();
            let found: Vec<_> = quads
                .par_iter()
                .map(|&q| {
                    let r = super::quadruple::run(prep, q, d, pruning);
                    let mu = r.mu.unwrap_or_default();
                    let unit = unit_index(prep, q);
                    let g: Vec<Grasp> = r
                        .found
                        .iter()
                        .map(|f| to_grasp(prep, bottom, gripper, q, unit, mu, f, paper))
                        .collect();
                    (r.candidates, r.rejections, g)
                })
                .collect();
            let s = &mut per_bottom[b];
            for (c, r, g) in found {
                s.candidates.add(&c);
                s.rejections.add(&r);
                s.grasps += g.len() as u64;
                s.feasible_grasps += g.iter().filter(|x| x.feasible()).count() as u64;
                grasps.extend(g);
            }
        }
    }
    super::BottomSummary::count_prototypes(&mut per_bottom, &grasps);
    GraspSet {
        grasps,
        per_bottom,
        partial: None,
    }
}
