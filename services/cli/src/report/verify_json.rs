//! `pingrip verify-graph --json`: the schema `pingrip/verify@1`.
//!
//! `sampled` edges simulated, of which `reached` ended within tolerance of the planned
//! pose, `other_pose` elsewhere and `jammed` jammed; `max_error_mm` the largest error of
//! an edge that did not jam (0 when every edge jammed); `failures` every edge that did
//! not reach, worst error first: `from`, `to`, `outcome` (`other_pose` or `jammed`) and
//! `error_mm` (for a jam, the distance from where the part stopped).
//!
//! The robustness of the sampled edges: `demands` (`friction`, `jaw_error_mm`,
//! `pin_error_mm`, `tolerance_mm`), `survivors` the edges that survive them,
//! `friction_survivors` [{`friction`, `edges`}] the edges that reach and tolerate each
//! of the plate frictions 0.05, 0.1 and 0.2, and `edges` every edge's analysis:
//! `from`, `to`, `outcome`, `error_mm`, `friction_tolerance` (it works below this
//! friction; `null`: at any), `friction_fails_above` (`null`: fails at none),
//! `jaw_misplacement_mm`, `pin_misplacement_mm`, `pin_misplacements_mm` and
//! `sensitivity` (mm/mm; `null` for an edge that does not reach).

use pingrip_gripper::robust::{Demands, EdgeRobustness};
use pingrip_gripper::verify::{Outcome, StepRun};
use serde::Serialize;

/// The schema name and version.
pub const SCHEMA: &str = "pingrip/verify@1";

/// The whole document.
#[derive(Debug, Serialize)]
pub struct VerifyDoc {
    /// Always [`SCHEMA`].
    pub schema: &'static str,
    /// Edges simulated.
    pub sampled: usize,
    /// Edges that reached the planned pose.
    pub reached: usize,
    /// Edges that ended in another pose.
    pub other_pose: usize,
    /// Edges that jammed.
    pub jammed: usize,
    /// Largest error of an edge that did not jam (mm).
    pub max_error_mm: f64,
    /// The edges that did not reach, worst first.
    pub failures: Vec<Failure>,
    /// What the robustness was judged against.
    pub demands: Demands,
    /// Edges that survive the demands.
    pub survivors: usize,
    /// Edges that reach and tolerate each of [`FRICTIONS`].
    pub friction_survivors: Vec<FrictionSurvivors>,
    /// Every sampled edge's robustness, in graph order.
    pub edges: Vec<EdgeRobustness>,
}

/// The plate frictions whose survivors are counted.
pub const FRICTIONS: [f64; 3] = [0.05, 0.1, 0.2];

/// How many edges work at one plate friction.
#[derive(Debug, Serialize)]
pub struct FrictionSurvivors {
    /// The friction coefficient.
    pub friction: f64,
    /// Edges that reach and tolerate it.
    pub edges: usize,
}

/// One edge that did not reach its planned pose.
#[derive(Debug, Serialize)]
pub struct Failure {
    /// Node left.
    pub from: u32,
    /// Node to reach.
    pub to: u32,
    /// `other_pose` or `jammed`.
    pub outcome: &'static str,
    /// Error (mm).
    pub error_mm: f64,
}

impl VerifyDoc {
    /// The summary of `runs` and their robustness under `demands`.
    pub fn new(runs: &[StepRun], edges: Vec<EdgeRobustness>, demands: Demands) -> Self {
        let count = |o| runs.iter().filter(|r| r.outcome == o).count();
        let mut failures: Vec<Failure> = runs
            .iter()
            .filter(|r| r.outcome != Outcome::Reached)
            .map(|r| Failure {
                from: r.from,
                to: r.to,
                outcome: r.outcome.as_str(),
                error_mm: r.error_mm,
            })
            .collect();
        failures.sort_by(|a, b| b.error_mm.total_cmp(&a.error_mm));
        VerifyDoc {
            schema: SCHEMA,
            sampled: runs.len(),
            reached: count(Outcome::Reached),
            other_pose: count(Outcome::OtherPose),
            jammed: count(Outcome::Jammed),
            max_error_mm: runs
                .iter()
                .filter(|r| r.outcome != Outcome::Jammed)
                .map(|r| r.error_mm)
                .fold(0.0, f64::max),
            failures,
            demands,
            survivors: edges.iter().filter(|e| e.survives(&demands)).count(),
            friction_survivors: FRICTIONS
                .iter()
                .map(|&friction| FrictionSurvivors {
                    friction,
                    edges: edges
                        .iter()
                        .filter(|e| e.tolerates_friction(friction))
                        .count(),
                })
                .collect(),
            edges,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(from: u32, outcome: Outcome, error_mm: f64) -> StepRun {
        StepRun {
            from,
            to: from + 1,
            planned: [0.0; 3],
            simulated: [0.0; 3],
            error_mm,
            outcome,
            jam: None,
        }
    }

    #[test]
    fn counts_add_up_failures_go_worst_first_and_jams_do_not_set_the_max_error() {
        let runs = [
            run(0, Outcome::Reached, 0.01),
            run(1, Outcome::OtherPose, 0.5),
            run(2, Outcome::Jammed, 9.0),
            run(3, Outcome::OtherPose, 2.0),
            run(4, Outcome::Reached, 0.02),
        ];
        let demands = Demands {
            friction: 0.1,
            jaw_error_mm: 0.0,
            pin_error_mm: 0.0,
            tolerance_mm: 0.1,
        };
        let tolerating = |from, mu: Option<f64>| EdgeRobustness {
            from,
            to: from + 1,
            outcome: Outcome::Reached,
            error_mm: 0.0,
            friction_tolerance: mu,
            friction_fails_above: mu,
            jaw_misplacement_mm: 0.0,
            pin_misplacement_mm: 0.0,
            pin_misplacements_mm: Vec::new(),
            sensitivity: 0.0,
        };
        let edges = vec![
            tolerating(0, Some(0.07)),
            tolerating(4, None),
            EdgeRobustness {
                outcome: Outcome::OtherPose,
                ..tolerating(1, Some(0.0))
            },
        ];
        let d = VerifyDoc::new(&runs, edges, demands);
        assert_eq!(d.survivors, 1);
        let counts: Vec<usize> = d.friction_survivors.iter().map(|f| f.edges).collect();
        assert_eq!(counts, [2, 1, 1]);
        assert_eq!((d.sampled, d.reached, d.other_pose, d.jammed), (5, 2, 2, 1));
        assert_eq!(d.max_error_mm, 2.0);
        let order: Vec<(u32, &str)> = d.failures.iter().map(|f| (f.from, f.outcome)).collect();
        assert_eq!(order, [(2, "jammed"), (3, "other_pose"), (1, "other_pose")]);
        let json = serde_json::to_value(&d).unwrap();
        assert_eq!(json["schema"], "pingrip/verify@1");
        assert_eq!(json["failures"][0]["to"], 3);
        assert_eq!(
            json["edges"][1]["friction_tolerance"],
            serde_json::Value::Null
        );
        assert_eq!(json["friction_survivors"][2]["friction"], 0.2);
    }
}
