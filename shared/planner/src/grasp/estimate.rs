//! What an enumeration will cost, estimated before it runs: the work plan's counts, and
//! grasps, time and memory extrapolated from a sample of the units.
//!
//! The sample is every m-th unit, m chosen so the sample holds about one unit in
//! [`SAMPLE_SHARE`] (one unit at least); it runs on the calling thread. Grasps and time per unit of
//! cost in the sample, times the total cost, give the estimate (time divided by the
//! threads). A rough figure for a progress line and for admission, not a bound.

use super::EnumerateOptions;
use super::budget::{Budget, GRASP_BYTES};
use super::enumerate::Enumeration;
use super::units::WorkPlan;
use crate::gripper::Gripper;
use crate::prepared::PreparedPart;
use std::time::Instant;

/// The sample is about one unit in this many.
pub const SAMPLE_SHARE: u64 = 64;

/// The sample stops after this long (or 2 % of the time budget, if less).
pub const SAMPLE_SECONDS: f64 = 5.0;

/// An enumeration's estimated size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Work units (bottom, first pin face).
    pub units: u64,
    /// Pin faces summed over the bottoms.
    pub pin_faces: u64,
    /// Face triples of the paper's enumeration (`C(n, 3)` per bottom).
    pub quadruples: u64,
    /// Positively spanning triples (from the normals).
    pub spanning: u64,
    /// Estimated cost (partner pairs the units look at).
    pub cost: u64,
    /// Grasps, extrapolated.
    pub grasps: u64,
    /// Wall time on `threads` threads (s), extrapolated.
    pub seconds: f64,
    /// Bytes of the grasps and the prepared part.
    pub bytes: u64,
}

impl Estimate {
    /// The first limit of `budget` the estimate exceeds, in words.
    pub fn exceeds(&self, budget: &Budget) -> Option<String> {
        if let Some(m) = budget.max_seconds.filter(|&m| self.seconds > m) {
            return Some(format!("about {:.0} s, over {m:.0} s", self.seconds));
        }
        if let Some(m) = budget.max_grasps.filter(|&m| self.grasps > m) {
            return Some(format!("about {} grasps, over {m}", self.grasps));
        }
        if let Some(m) = budget.max_memory.filter(|&m| self.bytes > m) {
            return Some(format!(
                "about {} MiB, over {} MiB",
                self.bytes >> 20,
                m >> 20
            ));
        }
        None
    }
}

/// Estimates the enumeration of `prep` over `plan` with `opts`, as the run will do it, on
/// `threads` threads.
///
/// ```
/// use pingrip_planner::{EnumerateOptions, Gripper, PreparedPart, WorkPlan, enumerate, estimate};
/// use pingrip_geometry::mesh::{LoadOptions, load_part};
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../deploy/parts/tetrahedron.obj");
/// let part = load_part(path.as_ref(), &LoadOptions::default()).unwrap();
/// let gripper = Gripper { grid: 4, ..Gripper::default() };
/// let prep = PreparedPart::new(&part, &gripper);
/// let plan = WorkPlan::new(&prep, gripper.grid);
/// let opts = EnumerateOptions::default();
/// let e = estimate(&prep, &gripper, &plan, &opts, 1);
/// assert_eq!(e.units as usize, plan.units.len());
/// assert!(e.exceeds(&opts.budget).is_none()); // no limit set
/// assert!(e.grasps > 0 && enumerate(&prep, &gripper, &opts).grasps.len() > 0);
/// ```
pub fn estimate(
    prep: &PreparedPart,
    gripper: &Gripper,
    plan: &WorkPlan,
    opts: &EnumerateOptions,
    threads: usize,
) -> Estimate {
    let run = Enumeration::new(prep, gripper, plan, opts);
    let units = run.units();
    let cost: u64 = units.iter().map(|&u| plan.units[u].cost).sum();
    let samples = (units.len() as u64).div_ceil(SAMPLE_SHARE).max(1);
    let stride = (units.len() as u64 / samples).max(1) as usize;
    let t = Instant::now();
    let cap = opts
        .budget
        .max_seconds
        .map_or(SAMPLE_SECONDS, |s| (s * 0.02).min(SAMPLE_SECONDS));
    let (mut sampled_cost, mut sampled_grasps) = (0u64, 0u64);
    for &u in units.iter().skip(stride / 2).step_by(stride) {
        sampled_cost += plan.units[u].cost;
        sampled_grasps += run.unit_grasps(u).len() as u64;
        if t.elapsed().as_secs_f64() > cap {
            break; // a rougher estimate, from the units sampled so far
        }
    }
    let scale = cost as f64 / sampled_cost.max(1) as f64;
    let grasps = (sampled_grasps as f64 * scale).round() as u64;
    let seconds = t.elapsed().as_secs_f64() * scale / threads.max(1) as f64;
    let pin_faces: u64 = plan.bottoms.iter().map(|b| b.len() as u64).sum();
    let quadruples = plan
        .bottoms
        .iter()
        .map(|b| {
            let n = b.len() as u64;
            n * n.saturating_sub(1) * n.saturating_sub(2) / 6
        })
        .sum();
    Estimate {
        units: units.len() as u64,
        pin_faces,
        quadruples,
        spanning: plan.bottoms.iter().map(|b| b.spanning_count()).sum(),
        cost,
        grasps,
        seconds,
        bytes: prep.approx_bytes() + grasps * GRASP_BYTES,
    }
}
