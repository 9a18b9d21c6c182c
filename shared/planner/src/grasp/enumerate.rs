//! Every immobilizing grasp of a prepared part: all bottoms, all unordered face triples,
//! in parallel over face quadruples, in a deterministic order.

use super::feasibility::{self, PinsForCheck};
use super::quadruple::{self, Discrete, Found};
use super::{BottomSummary, EnumerateOptions, Grasp, GraspSet, Pin};
use crate::gripper::Gripper;
use crate::prepared::{Bottom, PreparedPart};
use nalgebra::Vector3;
use rayon::prelude::*;
use std::sync::atomic::{AtomicU64, Ordering};

/// One face quadruple: a bottom and three of its pin faces (indices into
/// `Bottom::pin_faces`, increasing).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Quadruple {
    /// Bottom index.
    pub bottom: u32,
    /// Pin-face indices within the bottom.
    pub faces: [u32; 3],
}

/// Every quadruple of the part in the canonical order (bottom, then lexicographic).
pub fn quadruples(prep: &PreparedPart) -> Vec<Quadruple> {
    let mut out = Vec::new();
    for (b, bottom) in prep.bottoms.iter().enumerate() {
        let n = bottom.pin_faces.len() as u32;
        for i in 0..n {
            for j in i + 1..n {
                for k in j + 1..n {
                    out.push(Quadruple {
                        bottom: b as u32,
                        faces: [i, j, k],
                    });
                }
            }
        }
    }
    out
}

/// Enumerates the grasps, in parallel over the quadruples on the current rayon pool.
/// `progress`, when given, counts finished quadruples.
pub fn enumerate(
    prep: &PreparedPart,
    gripper: &Gripper,
    opts: &EnumerateOptions,
    paper: bool,
    progress: Option<&AtomicU64>,
) -> GraspSet {
    enumerate_with(prep, gripper, opts, paper, progress, true)
}

/// [`enumerate`] on the calling thread alone, without handing the work to a rayon pool
/// (a grasp-enum instance that has one core's share of the machine). The same grasps in
/// the same order.
pub fn enumerate_here(
    prep: &PreparedPart,
    gripper: &Gripper,
    opts: &EnumerateOptions,
    paper: bool,
    progress: Option<&AtomicU64>,
) -> GraspSet {
    enumerate_with(prep, gripper, opts, paper, progress, false)
}

fn enumerate_with(
    prep: &PreparedPart,
    gripper: &Gripper,
    opts: &EnumerateOptions,
    paper: bool,
    progress: Option<&AtomicU64>,
    parallel: bool,
) -> GraspSet {
    let picked = shard_quadruples(prep, opts);
    let examine = |&qi: &usize| {
        let (q, r, grasps) = examine_quadruple(prep, gripper, opts.pruning, qi, paper);
        if let Some(p) = progress {
            p.fetch_add(1, Ordering::Relaxed);
        }
        (q, r.candidates, r.rejections, grasps)
    };
    let results: Vec<_> = if parallel {
        picked.par_iter().map(examine).collect()
    } else {
        picked.iter().map(examine).collect()
    };
    let mut per_bottom: Vec<BottomSummary> = prep
        .bottoms
        .iter()
        .enumerate()
        .map(|(i, b)| BottomSummary {
            bottom: i as u32,
            kind: b.kind,
            normal: [b.normal.x, b.normal.y, b.normal.z],
            grasps: 0,
            feasible_grasps: 0,
            prototypes: 0,
            candidates: Default::default(),
            rejections: Default::default(),
        })
        .collect();
    let mut grasps = Vec::new();
    for (q, cand, rej, gs) in results {
        let s = &mut per_bottom[q.bottom as usize];
        s.candidates.add(&cand);
        s.rejections.add(&rej);
        s.grasps += gs.len() as u64;
        s.feasible_grasps += gs.iter().filter(|g| g.feasibility.feasible).count() as u64;
        grasps.extend(gs);
    }
    for s in &mut per_bottom {
        let mut protos: Vec<_> = grasps
            .iter()
            .filter(|g| g.bottom == s.bottom)
            .map(|g| g.prototype())
            .collect();
        protos.sort_unstable();
        protos.dedup();
        s.prototypes = protos.len() as u64;
    }
    GraspSet { grasps, per_bottom }
}

/// The quadruples (indices into `prep.quadruples`) that `opts.shard` selects, in the
/// order [`enumerate`] lists their grasps.
pub fn shard_quadruples(prep: &PreparedPart, opts: &EnumerateOptions) -> Vec<usize> {
    (0..prep.quadruples.len())
        .filter(|i| opts.shard.is_none_or(|(s, n)| n == 0 || *i as u32 % n == s))
        .collect()
}

/// The grasps of quadruple `qi` alone, as [`enumerate`] lists them. The grasps of each
/// quadruple of [`shard_quadruples`], one after the other, are [`enumerate`]'s, in its
/// order: for a caller that enumerates a shard step by step (grasp-enum's loop, which
/// must keep heartbeating).
pub fn quadruple_grasps(
    prep: &PreparedPart,
    gripper: &Gripper,
    pruning: super::Pruning,
    qi: usize,
    paper: bool,
) -> Vec<Grasp> {
    examine_quadruple(prep, gripper, pruning, qi, paper).2
}

/// Runs quadruple `qi` and converts what it found.
fn examine_quadruple(
    prep: &PreparedPart,
    gripper: &Gripper,
    pruning: super::Pruning,
    qi: usize,
    paper: bool,
) -> (Quadruple, quadruple::QuadrupleResult, Vec<Grasp>) {
    let d = Discrete {
        k: gripper.grid,
        levels: gripper.height_levels,
        step: gripper.step(),
    };
    let q = prep.quadruples[qi];
    let bottom = &prep.bottoms[q.bottom as usize];
    let r = quadruple::run(prep, qi, d, pruning);
    let grasps = r
        .found
        .iter()
        .map(|f| {
            to_grasp(
                prep,
                bottom,
                gripper,
                q,
                qi as u32,
                r.mu.unwrap_or_default(),
                f,
                paper,
            )
        })
        .collect();
    (q, r, grasps)
}

/// Normalises a found combination (min q = min r = 0, min h = 0) into a [`Grasp`].
#[allow(clippy::too_many_arguments)] // every argument is a distinct input of the conversion
pub(crate) fn to_grasp(
    prep: &PreparedPart,
    bottom: &Bottom,
    gripper: &Gripper,
    q: Quadruple,
    qi: u32,
    mu: [f64; 3],
    f: &Found,
    paper: bool,
) -> Grasp {
    let min_q = f.pos.iter().map(|p| p.0).min().unwrap_or(0);
    let min_r = f.pos.iter().map(|p| p.1).min().unwrap_or(0);
    let min_h = f.steps.iter().copied().min().unwrap_or(0);
    let delta = f.sol.xyd[2] - min_h as f64 * gripper.step();
    let pins: [Pin; 3] = std::array::from_fn(|i| {
        let pf = &bottom.pin_faces[q.faces[i] as usize];
        let c = f.sol.centres[i];
        let contact = bottom
            .frame
            .to_mesh(&(Vector3::new(c[0], c[1], c[2]) + pf.n * prep.rho));
        Pin {
            q: (f.pos[i].0 - min_q) as i32,
            r: (f.pos[i].1 - min_r) as i32,
            h: (f.steps[i] - min_h) as i32,
            face: pf.face as u32,
            centre: c,
            contact: [contact.x, contact.y, contact.z],
        }
    });
    let check = PinsForCheck {
        centres: pins.map(|p| p.centre),
        steps: pins.map(|p| p.h),
        delta,
    };
    Grasp {
        bottom: q.bottom,
        quadruple: qi,
        pins,
        mu,
        theta: f.theta,
        x: f.sol.xyd[0] - min_q as f64,
        y: f.sol.xyd[1] - min_r as f64,
        delta,
        cop: f.sol.cop,
        feasibility: feasibility::assess(prep, bottom, gripper, &check, paper),
    }
}
