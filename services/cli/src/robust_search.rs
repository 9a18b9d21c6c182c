//! `plan --robust`: the shortest plan whose every step survives the cell's plate
//! friction and actuator errors in the simulator. A lazy search simulates only the
//! edges of candidate plans (in parallel), drops the ones that fail and plans again.

use std::collections::HashMap;

use anyhow::anyhow;
use pingrip_gripper::robust::{Demands, EdgeRobustness, edge_robustness};
use pingrip_gripper::sim::Timing;
use pingrip_planner::search::lazy_path;
use pingrip_planner::{Plan, plan_from_path, step_seconds};
use rayon::prelude::*;
use serde::Serialize;

use crate::graph_source::GraphRun;

/// A robust plan and what finding it took.
#[derive(Debug, Clone, Serialize)]
pub struct RobustPlan {
    /// The plan (`None`: no plan survives).
    #[serde(skip)]
    pub plan: Option<Plan>,
    /// What the cell demands.
    pub demands: Demands,
    /// The analysis of each step of the plan, in order.
    pub steps: Vec<EdgeRobustness>,
    /// Edges simulated.
    pub checked: usize,
    /// Of them, edges that do not survive.
    pub rejected: usize,
    /// Candidate plans made.
    pub rounds: usize,
}

/// An edge's margins as the text reports show them: friction tolerance, misplacement,
/// sensitivity.
pub fn margins(e: &EdgeRobustness) -> String {
    let tolerance = e
        .friction_tolerance
        .map_or_else(|| "any".to_owned(), |m| format!("{m:.3}"));
    format!(
        "friction tolerance {tolerance}, misplacement {:.4} mm, sensitivity {:.3} mm/mm",
        e.misplacement_mm(),
        e.sensitivity
    )
}

/// The shortest plan from `from` to `to` (fewest regrasps, or least actuation time
/// with `fastest`) through edges that survive `demands`. `progress` hears after each
/// round how many edges were simulated and rejected so far.
pub fn robust_plan(
    run: &GraphRun,
    (from, to): (u32, u32),
    fastest: bool,
    demands: &Demands,
    mut progress: impl FnMut(usize, usize),
) -> anyhow::Result<RobustPlan> {
    let (graph, gripper) = (&run.graph, &run.cell.gripper);
    let timing = Timing::of(gripper, run.cell.actuation.settle_s);
    let mut seen: HashMap<(u32, u32), EdgeRobustness> = HashMap::new();
    let (mut checked, mut rejected) = (0, 0);
    let cost = |s, t| {
        if fastest {
            step_seconds(graph, gripper, s, t)
        } else {
            1.0
        }
    };
    let found = lazy_path(&graph.edges, from, to, cost, |edges| {
        let results: Vec<EdgeRobustness> = edges
            .par_iter()
            .map(|&e| {
                edge_robustness(&run.part, graph, gripper, e, timing, demands)
                    .map_err(|err| anyhow!("edge {} → {}: {err}", e.0, e.1))
            })
            .collect::<anyhow::Result<_>>()?;
        let verdicts: Vec<bool> = results.iter().map(|r| r.survives(demands)).collect();
        checked += edges.len();
        rejected += verdicts.iter().filter(|&&ok| !ok).count();
        progress(checked, rejected);
        for r in results {
            seen.insert((r.from, r.to), r);
        }
        Ok::<_, anyhow::Error>(verdicts)
    })?;
    let plan = found.path.map(|p| plan_from_path(graph, gripper, p));
    let steps = plan
        .iter()
        .flat_map(|p| &p.steps)
        .filter_map(|s| seen.get(&(s.from, s.to)).cloned())
        .collect();
    Ok(RobustPlan {
        plan,
        demands: *demands,
        steps,
        checked: found.checked,
        rejected: found.rejected,
        rounds: found.rounds,
    })
}
