//! The enumeration of a CLI command: the work plan, the estimate (logged before the
//! run), a progress bar over the estimated cost, the budget, and what to say when the
//! run ended early.

use pingrip_planner::{
    EnumerateOptions, Enumeration, Estimate, GraspSet, Gripper, PreparedPart, WorkPlan, estimate,
};

use crate::budget_args::BudgetArgs;
use crate::progress::with_progress;

/// An enumeration's result with its estimate.
#[derive(Debug)]
pub struct Enumerated {
    /// The grasps and the counts.
    pub set: GraspSet,
    /// What was estimated before the run.
    pub estimate: Estimate,
}

/// Estimates, then enumerates every grasp of `prep` within the budget of `limits`.
pub fn enumerate_within(
    prep: &PreparedPart,
    gripper: &Gripper,
    limits: &BudgetArgs,
    paper: bool,
) -> Enumerated {
    let plan = WorkPlan::new(prep, gripper.grid);
    let opts = EnumerateOptions {
        budget: limits.budget(),
        paper,
        ..EnumerateOptions::default()
    };
    let threads = rayon::current_num_threads();
    let estimate = estimate(prep, gripper, &plan, &opts, threads);
    tracing::info!(
        units = estimate.units,
        quadruples = estimate.quadruples,
        spanning = estimate.spanning,
        grasps = estimate.grasps,
        seconds = estimate.seconds,
        mib = estimate.bytes >> 20,
        "estimate"
    );
    if let Some(over) = estimate.exceeds(&opts.budget) {
        tracing::warn!("the estimate exceeds a limit ({over}): the results may be partial");
    }
    let run = Enumeration::new(prep, gripper, &plan, &opts);
    let set = with_progress(plan.total_cost(), "grasps", |done| {
        run.progress(Some(done)).run(true)
    });
    if let Some(p) = &set.partial {
        tracing::warn!(
            limit = %p.limit,
            units_done = p.units_done,
            units_total = p.units_total,
            "enumeration stopped early: results are partial"
        );
    }
    Enumerated { set, estimate }
}

/// The `estimate:` line of a summary.
pub fn estimate_line(e: &Estimate) -> String {
    format!(
        "{} pin faces over the bottoms, {} face triples ({} positively spanning), \
         {} work units; about {} grasps, {:.1} s, {} MiB",
        e.pin_faces,
        e.quadruples,
        e.spanning,
        e.units,
        e.grasps,
        e.seconds,
        (e.bytes >> 20).max(1)
    )
}
