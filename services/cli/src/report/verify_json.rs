//! `pingrip verify-graph --json`: the schema `pingrip/verify@1`.
//!
//! `sampled` edges simulated, of which `reached` ended within tolerance of the planned
//! pose, `other_pose` elsewhere and `jammed` jammed; `max_error_mm` the largest error of
//! an edge that did not jam (0 when every edge jammed); `failures` every edge that did
//! not reach, worst error first: `from`, `to`, `outcome` (`other_pose` or `jammed`) and
//! `error_mm` (for a jam, the distance from where the part stopped).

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
    /// The summary of `runs`.
    pub fn new(runs: &[StepRun]) -> Self {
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
        let d = VerifyDoc::new(&runs);
        assert_eq!((d.sampled, d.reached, d.other_pose, d.jammed), (5, 2, 2, 1));
        assert_eq!(d.max_error_mm, 2.0);
        let order: Vec<(u32, &str)> = d.failures.iter().map(|f| (f.from, f.outcome)).collect();
        assert_eq!(order, [(2, "jammed"), (3, "other_pose"), (1, "other_pose")]);
        let json = serde_json::to_value(&d).unwrap();
        assert_eq!(json["schema"], "pingrip/verify@1");
        assert_eq!(json["failures"][0]["to"], 3);
    }
}
