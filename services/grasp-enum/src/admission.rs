//! Admission: before a job's share starts, estimate its work and memory and refuse it
//! when the estimate is over the cell's budget (`[jobs]` in the deployment file).
//!
//! The estimate is the planner's (`pingrip_planner::estimate`: the work plan's
//! cost, and grasps, time and memory extrapolated from the units sampled), with a
//! sample that goes on until the admission's time is used
//! ([`GraspEnumConfig::admission_sample_ms`](crate::GraspEnumConfig::admission_sample_ms)):
//! spread over the shard's units first (every 64th), then filling in between. The
//! planner's own sample, one unit in 64, is one unit for a small part, often one
//! without grasps (an estimate of 0); here a small job is enumerated whole and its
//! estimate is exact, and a large one is refused within the sample time plus the time
//! to prepare the part. The prepared part, the work plan and the units the sample ran
//! ([`Sample`]) are handed on to the enumeration, so an admitted job does none of them
//! twice.
use std::time::{Duration, Instant};

use pingrip_geometry::Part;
use pingrip_planner::Enumeration;
use pingrip_planner::WorkPlan;
use pingrip_planner::{Budget, GRASP_BYTES};
use pingrip_planner::{EnumerateOptions, Grasp, Gripper, PreparedPart, Pruning, UnitRun};
use pingrip_planner::{Estimate, SAMPLE_SHARE};

/// An admitted job's share: what the enumeration reuses, and the estimate.
#[derive(Debug, Clone)]
pub struct Admitted {
    /// The prepared part.
    pub prep: PreparedPart,
    /// The work plan for the gripper's grid.
    pub plan: WorkPlan,
    /// What the share is estimated to cost.
    pub estimate: Estimate,
    /// What the sample enumerated.
    pub sample: Sample,
    /// How long admission took.
    pub took: Duration,
}

/// What admission's sample enumerated of a share, handed on so that no unit is
/// enumerated twice.
#[derive(Debug, Clone)]
pub enum Sample {
    /// Every unit (a small job): the share's grasps, in the enumeration's order; nothing
    /// is left to enumerate.
    Whole(Vec<Grasp>),
    /// Some units: `Enumeration::run_with_known` runs the rest.
    Part(Vec<Option<UnitRun>>),
}

/// Why a job's share is refused before it starts.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Refusal {
    /// More convex faces than `jobs.max-faces`.
    #[error("over the job budget: {faces} convex faces, over {max} (jobs.max-faces)")]
    Faces {
        /// The part's convex faces.
        faces: u64,
        /// `jobs.max-faces`.
        max: u64,
    },
    /// The estimate is over a limit of the budget.
    #[error("over the job budget: {over} (estimate {grasps} grasps, {seconds:.1} s, {mib} MiB)")]
    Estimate {
        /// The limit exceeded, in words ([`Estimate::exceeds`]).
        over: String,
        /// Estimated grasps.
        grasps: u64,
        /// Estimated seconds.
        seconds: f64,
        /// Estimated memory (MiB).
        mib: u64,
    },
}

/// The bound checked before any estimate: the part's convex faces (the pin faces of
/// each bottom and their triples grow with them; preparing a part of thousands of
/// faces alone takes seconds).
pub fn check_faces(part: &Part, max_faces: u64) -> Result<(), Refusal> {
    let faces = part.faces.len() as u64;
    if faces > max_faces {
        return Err(Refusal::Faces {
            faces,
            max: max_faces,
        });
    }
    Ok(())
}

/// The enumeration options of shard `shard` of `shards` under `budget`.
pub fn options(shard: u32, shards: u32, budget: Budget) -> EnumerateOptions {
    EnumerateOptions {
        pruning: Pruning::ProjectionShell,
        shard: Some((shard, shards)),
        budget,
        paper: false,
    }
}

/// Estimates the enumeration of `opts`' shard of `prep` over `plan` on `threads`
/// threads, sampling its units for at most `sample` (at least one unit); with what the
/// sample enumerated.
pub fn estimate_within(
    prep: &PreparedPart,
    gripper: &Gripper,
    plan: &WorkPlan,
    opts: &EnumerateOptions,
    threads: usize,
    sample: Duration,
) -> (Estimate, Sample) {
    let run = Enumeration::new(prep, gripper, plan, opts);
    let units = run.units();
    let cost: u64 = units.iter().map(|&u| plan.units[u].cost).sum();
    let stride = (SAMPLE_SHARE as usize).min(units.len()).max(1);
    let t = Instant::now();
    let (mut sampled_cost, mut sampled_grasps) = (0u64, 0u64);
    // What each unit gave, by its place in the shard.
    let mut found: Vec<Option<UnitRun>> = vec![None; units.len()];
    let mut complete = true;
    'sample: for round in 0..stride {
        for (i, &u) in units.iter().enumerate().skip(round).step_by(stride) {
            sampled_cost += plan.units[u].cost;
            let r = run.run_unit(u);
            sampled_grasps += r.as_ref().map_or(0, |r| r.grasps().len() as u64);
            found[i] = r;
            if t.elapsed() > sample && found.iter().any(Option::is_none) {
                complete = false;
                break 'sample;
            }
        }
    }
    let sample = if complete {
        Sample::Whole(
            found
                .iter()
                .flatten()
                .flat_map(|r| r.grasps().iter().copied())
                .collect(),
        )
    } else {
        Sample::Part(found)
    };
    let scale = if complete {
        1.0
    } else {
        cost as f64 / sampled_cost.max(1) as f64
    };
    let count = (sampled_grasps as f64 * scale).round() as u64;
    let pin_faces: u64 = plan.bottoms.iter().map(|b| b.len() as u64).sum();
    let quadruples = plan
        .bottoms
        .iter()
        .map(|b| {
            let n = b.len() as u64;
            n * n.saturating_sub(1) * n.saturating_sub(2) / 6
        })
        .sum();
    let est = Estimate {
        units: units.len() as u64,
        pin_faces,
        quadruples,
        spanning: plan.bottoms.iter().map(|b| b.spanning_count()).sum(),
        cost,
        grasps: count,
        seconds: t.elapsed().as_secs_f64() * scale / threads.max(1) as f64,
        bytes: prep.approx_bytes() + count * GRASP_BYTES,
    };
    (est, sample)
}

/// Estimates shard `shard` of `shards` of `part` on `gripper` (enumerated on `threads`
/// threads) and admits it if the estimate is within `budget`; else the refusal, with
/// the limit it is over and the estimate.
pub fn admit(
    part: &Part,
    gripper: &Gripper,
    (shard, shards): (u32, u32),
    budget: &Budget,
    sample: Duration,
    threads: usize,
) -> Result<Admitted, Refusal> {
    let t = Instant::now();
    let prep = PreparedPart::new(part, gripper);
    let plan = WorkPlan::new(&prep, gripper.grid);
    let opts = options(shard, shards, *budget);
    let left = sample.saturating_sub(t.elapsed());
    let (est, sample) = estimate_within(&prep, gripper, &plan, &opts, threads, left);
    if let Some(over) = est.exceeds(budget) {
        return Err(Refusal::Estimate {
            over,
            grasps: est.grasps,
            seconds: est.seconds,
            mib: est.bytes >> 20,
        });
    }
    Ok(Admitted {
        prep,
        plan,
        estimate: est,
        sample,
        took: t.elapsed(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use pingrip_geometry::mesh::{LoadOptions, load_part};

    fn part(name: &str) -> Part {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../deploy/parts")
            .join(name);
        load_part(&path, &LoadOptions::default()).expect("test part")
    }

    #[test]
    fn a_part_with_too_many_faces_is_refused_before_any_estimate() {
        let p = part("poly10.obj");
        let n = p.faces.len() as u64;
        assert_eq!(check_faces(&p, n), Ok(()));
        let e = check_faces(&p, n - 1).expect_err("refused");
        assert_eq!(
            e,
            Refusal::Faces {
                faces: n,
                max: n - 1
            }
        );
        assert!(
            e.to_string()
                .contains(&format!("{n} convex faces, over {}", n - 1)),
            "{e}"
        );
    }

    #[test]
    fn a_job_within_the_budget_is_admitted_and_one_over_it_refused_with_the_estimate() {
        let g = Gripper {
            grid: 4,
            ..Gripper::default()
        };
        let p = part("poly10.obj");
        let sample = Duration::from_millis(200);
        let ok = admit(&p, &g, (0, 1), &Budget::DEFAULT, sample, 1).expect("admitted");
        // A small part is sampled whole: the estimate is the count.
        let opts = options(0, 1, Budget::UNLIMITED);
        let all = pingrip_planner::enumerate(&ok.prep, &g, &opts);
        assert_eq!(
            ok.estimate.grasps,
            all.grasps.len() as u64,
            "{:?}",
            ok.estimate
        );
        assert!(
            matches!(&ok.sample, Sample::Whole(g) if *g == all.grasps),
            "the share, in its order"
        );
        // A sample cut short extrapolates, and hands on the units it ran: with them the
        // worker's run is the whole enumeration.
        let (est, cut) = estimate_within(&ok.prep, &g, &ok.plan, &opts, 1, Duration::ZERO);
        let Sample::Part(known) = cut else {
            panic!(
                "a zero sample time takes one unit, not all of {}",
                est.units
            );
        };
        assert_eq!(known.iter().filter(|k| k.is_some()).count(), 1);
        let run = Enumeration::new(&ok.prep, &g, &ok.plan, &opts);
        assert_eq!(run.run_with_known(false, known), all);
        assert!(ok.estimate.grasps > 10, "{:?}", ok.estimate);
        let tight = Budget {
            max_grasps: Some(ok.estimate.grasps / 4),
            ..Budget::DEFAULT
        };
        let e = admit(&p, &g, (0, 1), &tight, sample, 1).expect_err("refused");
        assert!(matches!(e, Refusal::Estimate { .. }), "{e}");
        let e = e.to_string();
        assert!(e.contains("over the job budget"), "{e}");
        assert!(e.contains("grasps, over"), "{e}");
        assert!(e.len() <= 120, "fits a wire message: {e}");
    }
}
