//! Every immobilizing grasp of a prepared part: every bottom, every face triple that can
//! hold a grasp ([`super::triples`]), unit by unit ([`super::units`]), in parallel, in a
//! deterministic order, within a [`Budget`].
//!
//! Memory is the part, the per-bottom search data and the grasps: nothing is kept per
//! face triple. The grasps come out in unit order, within a unit by triple (in
//! lexicographic face order) and then in candidate order: the order of a walk over every
//! quadruple in lexicographic order.

use super::budget::{Budget, Meter, Partial};
use super::feasibility::{self, PinsForCheck};
use super::quadruple::{self, Discrete, Found, Radii, window_triples};
use super::units::{Quadruple, WorkPlan};
use super::{BottomSummary, Candidates, EnumerateOptions, Grasp, GraspSet, Pin, Rejections};
use crate::gripper::Gripper;
use crate::prepared::{Bottom, PreparedPart};
use nalgebra::Vector3;
use rayon::prelude::*;
use std::collections::HashMap;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// Every grasp of `prep` on `gripper` with `opts`, in parallel over the units on the
/// current rayon pool, in a deterministic order. [`Enumeration`] runs the same with a
/// progress counter, a cancel flag, on one thread or unit by unit.
///
/// ```
/// use pingrip_geometry::mesh::{LoadOptions, load_part};
/// use pingrip_planner::{EnumerateOptions, Gripper, PreparedPart, enumerate};
///
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../deploy/parts/tetrahedron.obj");
/// let part = load_part(path.as_ref(), &LoadOptions::default()).unwrap();
/// let gripper = Gripper { grid: 4, ..Gripper::default() };
/// let prep = PreparedPart::new(&part, &gripper);
/// let set = enumerate(&prep, &gripper, &EnumerateOptions::default());
/// assert!(set.partial.is_none());
/// assert!(set.feasible() > 0 && set.feasible() <= set.grasps.len());
/// // The paper's model skips the physical checks: every grasp is feasible.
/// let paper = enumerate(&prep, &gripper, &EnumerateOptions::paper());
/// assert_eq!(paper.feasible(), paper.grasps.len());
/// ```
pub fn enumerate(prep: &PreparedPart, gripper: &Gripper, opts: &EnumerateOptions) -> GraspSet {
    let plan = WorkPlan::new(prep, gripper.grid);
    Enumeration::new(prep, gripper, &plan, opts).run(true)
}

/// One enumeration: the part, the gripper, the work plan and what watches the run.
#[derive(Debug, Clone, Copy)]
pub struct Enumeration<'a> {
    prep: &'a PreparedPart,
    gripper: &'a Gripper,
    plan: &'a WorkPlan,
    opts: &'a EnumerateOptions,
    progress: Option<&'a AtomicU64>,
    cancel: Option<&'a AtomicBool>,
}

/// What one unit gave: its grasps and its tallies ([`Enumeration::run_unit`]), to hand
/// back to [`Enumeration::run_with_known`] so that the unit is not run twice.
#[derive(Debug, Clone, Default)]
pub struct UnitRun(UnitResult);

impl UnitRun {
    /// The unit's grasps, in the enumeration's order.
    pub fn grasps(&self) -> &[Grasp] {
        &self.0.grasps
    }
}

/// What one unit gave.
#[derive(Debug, Clone, Default)]
struct UnitResult {
    bottom: u32,
    candidates: Candidates,
    rejections: Rejections,
    /// Triples examined that passed the μ test.
    spanning: u64,
    grasps: Vec<Grasp>,
}

impl<'a> Enumeration<'a> {
    /// An enumeration of `prep` on `gripper` over `plan` (made for `gripper.grid`).
    pub fn new(
        prep: &'a PreparedPart,
        gripper: &'a Gripper,
        plan: &'a WorkPlan,
        opts: &'a EnumerateOptions,
    ) -> Self {
        Enumeration {
            prep,
            gripper,
            plan,
            opts,
            progress: None,
            cancel: None,
        }
    }

    /// Counts each finished unit's cost in `progress` (a unit run before and handed in
    /// as known counts when its result is taken).
    pub fn progress(mut self, progress: Option<&'a AtomicU64>) -> Self {
        self.progress = progress;
        self
    }

    /// Stops the run (as [`super::budget::Limit::Cancelled`]) once `cancel` is set.
    pub fn cancel(mut self, cancel: Option<&'a AtomicBool>) -> Self {
        self.cancel = cancel;
        self
    }

    /// The units of this run's shard (indices into the plan), in order.
    pub fn units(&self) -> Vec<usize> {
        self.plan.shard(self.opts.shard)
    }

    /// Runs every unit of the shard, on the rayon pool when `parallel`.
    pub fn run(&self, parallel: bool) -> GraspSet {
        self.run_with_known(parallel, Vec::new())
    }

    /// [`Self::run`], with some units already run: `known[i]`, when there, is what
    /// [`Self::run_unit`] gave for `self.units()[i]` (an admission's sample, say). Those
    /// units are not run again; their grasps and tallies take their place, and their
    /// grasps count against the budget. The result is [`Self::run`]'s.
    pub fn run_with_known(&self, parallel: bool, known: Vec<Option<UnitRun>>) -> GraspSet {
        let known = self.by_unit(known);
        let units = self.units();
        let total = units.len() as u64;
        let mut whole = Some(units);
        let mut set = self.run_chunks(parallel, known, || whole.take());
        if let Some(p) = set.partial.as_mut() {
            p.units_total = total;
        }
        set
    }

    /// Units already run, given by their place in [`Self::units`] (as
    /// [`Self::run_with_known`] takes them), keyed by unit index instead (as
    /// [`Self::run_chunks`] takes them).
    pub fn by_unit(&self, known: Vec<Option<UnitRun>>) -> Vec<(usize, UnitRun)> {
        self.units()
            .into_iter()
            .zip(known)
            .filter_map(|(u, k)| k.map(|k| (u, k)))
            .collect()
    }

    /// Runs the units `next` hands out, a chunk (unit indices into the plan) at a time,
    /// until it hands out none or the budget stops the run; each chunk on the rayon
    /// pool when `parallel`. `known` holds units already run, by unit index: those are
    /// not run again when a chunk holds them (the others are dropped). The grasps come
    /// out in unit order, whatever the order of the chunks: the chunks of every shard
    /// together give [`Self::run`] on the whole plan. `next` is not called once the run
    /// has stopped, so a chunk it hands out is either run or the result is partial (its
    /// `units_total` counts the units handed out).
    pub fn run_chunks(
        &self,
        parallel: bool,
        known: Vec<(usize, UnitRun)>,
        mut next: impl FnMut() -> Option<Vec<usize>> + Send,
    ) -> GraspSet {
        let meter = Meter::new(self.opts.budget, self.prep.approx_bytes(), self.cancel);
        let known: Mutex<HashMap<usize, UnitResult>> =
            Mutex::new(known.into_iter().map(|(u, UnitRun(r))| (u, r)).collect());
        let work = |u: usize, k: Option<UnitResult>| match k {
            Some(r) => {
                if let Some(p) = self.progress {
                    p.fetch_add(self.plan.units[u].cost, Ordering::Relaxed);
                }
                meter.add_grasps(r.grasps.len() as u64).then_some(r)
            }
            None => self.unit(u, &meter),
        };
        let take_known = |chunk: &[usize]| -> Vec<Option<UnitResult>> {
            let mut k = known.lock().unwrap_or_else(|e| e.into_inner());
            chunk.iter().map(|u| k.remove(u)).collect()
        };
        let source = std::iter::from_fn(|| if meter.should_stop() { None } else { next() });
        // In parallel a thread asks for the next chunk as it runs out of work, and each
        // chunk's units are spread over the pool too.
        let mut results: Vec<(usize, Option<UnitResult>)> = if parallel {
            source
                .par_bridge()
                .flat_map(|chunk| {
                    let mine = take_known(&chunk);
                    chunk
                        .into_par_iter()
                        .zip(mine)
                        .map(|(u, k)| (u, work(u, k)))
                })
                .collect()
        } else {
            source
                .flat_map(|chunk| {
                    let mine = take_known(&chunk);
                    let got: Vec<_> = chunk
                        .into_iter()
                        .zip(mine)
                        .map(|(u, k)| (u, work(u, k)))
                        .collect();
                    got
                })
                .collect()
        };
        results.sort_by_key(|&(u, _)| u);
        let done = results.iter().filter(|(_, r)| r.is_some()).count() as u64;
        let partial = meter.limit().map(|limit| Partial {
            limit,
            units_done: done,
            units_total: results.len() as u64,
            seconds: meter.seconds(),
        });
        let mut set = self.combine(results.into_iter().filter_map(|(_, r)| r).collect());
        set.partial = partial;
        set
    }

    /// The grasps of unit `u` alone, in [`enumerate`]'s order: the grasps of each unit of
    /// [`Self::units`], one after the other, are the shard's (for a caller that must
    /// keep heartbeating between steps). Empty if the budget ran out.
    pub fn unit_grasps(&self, u: usize) -> Vec<Grasp> {
        self.run_unit(u).map(|r| r.0.grasps).unwrap_or_default()
    }

    /// Unit `u` alone, with its tallies (for [`Self::run_with_known`]); `None` if the run
    /// was cancelled first.
    pub fn run_unit(&self, u: usize) -> Option<UnitRun> {
        let meter = Meter::new(Budget::UNLIMITED, 0, self.cancel);
        self.unit(u, &meter).map(UnitRun)
    }

    /// Runs unit `u`; `None` when the meter stopped the run before it finished.
    fn unit(&self, u: usize, meter: &Meter) -> Option<UnitResult> {
        if meter.should_stop() {
            return None;
        }
        let unit = self.plan.units[u];
        let bottom = &self.prep.bottoms[unit.bottom as usize];
        let search = &self.plan.bottoms[unit.bottom as usize];
        let triples = search.triples_of(&self.plan.reach, unit.first as usize, || {
            meter.should_stop()
        });
        let d = Discrete {
            k: self.gripper.grid,
            levels: self.gripper.height_levels,
            step: self.gripper.step(),
        };
        let mut out = UnitResult {
            bottom: unit.bottom,
            ..UnitResult::default()
        };
        // The distance ranges from the unit's first face, once per partner face.
        let first = &bottom.pin_faces[unit.first as usize].polygon;
        let mut row: Vec<Option<Radii>> = vec![None; bottom.pin_faces.len()];
        let mut radii_to = |f: u32| {
            *row[f as usize].get_or_insert_with(|| {
                quadruple::radii(first, &bottom.pin_faces[f as usize].polygon)
            })
        };
        for (n, &(j, k)) in triples.iter().enumerate() {
            if n % 16 == 0 && meter.should_stop() {
                return None;
            }
            let q = Quadruple {
                bottom: unit.bottom,
                faces: [unit.first, j, k],
            };
            let radii = [radii_to(j), radii_to(k)];
            let r = quadruple::run_with(self.prep, q, d, self.opts.pruning, Some(radii));
            out.candidates.add(&r.candidates);
            out.rejections.add(&r.rejections);
            out.spanning += u64::from(r.mu.is_some());
            let mu = r.mu.unwrap_or_default();
            let before = out.grasps.len();
            out.grasps.extend(r.found.iter().map(|f| {
                to_grasp(
                    self.prep,
                    bottom,
                    self.gripper,
                    q,
                    u as u32,
                    mu,
                    f,
                    self.opts.paper,
                )
            }));
            if !meter.add_grasps((out.grasps.len() - before) as u64) {
                return None;
            }
        }
        if meter.should_stop() {
            return None;
        }
        if let Some(p) = self.progress {
            p.fetch_add(unit.cost, Ordering::Relaxed);
        }
        Some(out)
    }

    /// The per-bottom summary of the units' results. The candidates of column N and the
    /// triple tallies count every triple of the bottom (from the normals alone), also the
    /// triples no unit had to examine.
    fn combine(&self, results: Vec<UnitResult>) -> GraspSet {
        let mut per_bottom = BottomSummary::blank(self.prep);
        let mut examined_spanning = vec![0u64; per_bottom.len()];
        let mut grasps = Vec::new();
        for r in results {
            let s = &mut per_bottom[r.bottom as usize];
            s.candidates.add(&r.candidates);
            s.rejections.add(&r.rejections);
            s.grasps += r.grasps.len() as u64;
            s.feasible_grasps += r.grasps.iter().filter(|g| g.feasible()).count() as u64;
            examined_spanning[r.bottom as usize] += r.spanning;
            grasps.extend(r.grasps);
        }
        let per_triple = window_triples(self.gripper.grid);
        for (s, search) in per_bottom.iter_mut().zip(&self.plan.bottoms) {
            let n = search.len() as u64;
            let all = n * n.saturating_sub(1) * n.saturating_sub(2) / 6;
            let spanning = search.spanning_count();
            // The examined triples counted themselves; the rest are counted here: those
            // that do not span, and those whose pairs fit no pin offset (no shell
            // candidate: the grid is too small for them).
            s.candidates.none = spanning * per_triple;
            s.rejections.triples = all;
            s.rejections.not_spanning = all.saturating_sub(spanning);
            let skipped = spanning.saturating_sub(examined_spanning[s.bottom as usize]);
            s.rejections.grid_too_small += skipped;
        }
        BottomSummary::count_prototypes(&mut per_bottom, &grasps);
        GraspSet {
            grasps,
            per_bottom,
            partial: None,
        }
    }
}

/// Normalises a found combination (min q = min r = 0, min h = 0) into a [`Grasp`].
#[allow(clippy::too_many_arguments)] // every argument is a distinct input of the conversion
pub(crate) fn to_grasp(
    prep: &PreparedPart,
    bottom: &Bottom,
    gripper: &Gripper,
    q: Quadruple,
    unit: u32,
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
        quadruple: unit,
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
