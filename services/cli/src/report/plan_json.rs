//! `pingrip plan --json`: the schema `pingrip/plan@1`.
//!
//! `from`, `to`, `fastest`, `steps` (the planner's `PlanStep`: `from`, `to`, `retract`
//! [[q, r]…], `set` [{q, r, h}…] absolute, `open_to` and `close_to` mm, `pose_after`
//! [x mm, y mm, θ rad], `seconds`) and `seconds`. Extra fields: `part`,
//! `nodes` (the node path) and `violation` (the limit check's message, or `null`);
//! with `--robust`, `robust`: the `demands`, one robustness analysis per step
//! (`steps`, as in `pingrip/verify@1`'s `edges`), and the search's `checked`,
//! `rejected` and `rounds`.

use pingrip_planner::{Plan, PlanStep};

use crate::robust_search::RobustPlan;
use serde::Serialize;

/// The schema name and version.
pub const SCHEMA: &str = "pingrip/plan@1";

/// The whole document.
#[derive(Debug, Serialize)]
pub struct PlanDoc<'a> {
    /// Always [`SCHEMA`].
    pub schema: &'static str,
    /// The part's name.
    pub part: &'a str,
    /// Start node.
    pub from: u32,
    /// Goal node.
    pub to: u32,
    /// Planned on actuation time (Dijkstra) rather than regrasps (BFS).
    pub fastest: bool,
    /// The node path, start to goal.
    pub nodes: &'a [u32],
    /// One step per regrasp.
    pub steps: &'a [PlanStep],
    /// Total actuation time (s).
    pub seconds: f64,
    /// Why the cell cannot execute the plan, or `null`.
    pub violation: Option<String>,
    /// The robust search, with `--robust`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub robust: Option<&'a RobustPlan>,
}

impl<'a> PlanDoc<'a> {
    /// The document of `plan` from `from` to `to`.
    pub fn new(
        part: &'a str,
        from: u32,
        to: u32,
        fastest: bool,
        plan: &'a Plan,
        violation: Option<String>,
    ) -> Self {
        PlanDoc {
            schema: SCHEMA,
            part,
            from,
            to,
            fastest,
            nodes: &plan.nodes,
            steps: &plan.steps,
            seconds: plan.seconds,
            violation,
            robust: None,
        }
    }
}
