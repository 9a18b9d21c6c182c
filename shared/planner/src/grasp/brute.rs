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
