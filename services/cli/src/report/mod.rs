//! What the commands print and write.
//!
//! - [`table`]: the human summary of `grasps` (Table-1 style rows per bottom support);
//!   [`why_none`]: why a bottom support has no grasp; [`ranked`]: `grasps --best`.
//! - [`grasps_json`]: `grasps --json`, the schema `pingrip/grasps@1`.
//! - [`graph_summary`] and [`graph_json`] (`pingrip/graph@1`): `graph`.
//! - [`plan_text`] and [`plan_json`] (`pingrip/plan@1`): `plan`; [`reach_text`]:
//!   `plan --reach`.
//! - [`verify_json`] (`pingrip/verify@1`): `verify-graph`.
//! - [`columns`]: plain text tables.

pub mod columns;
pub mod graph_json;
pub mod graph_summary;
pub mod grasps_json;
pub mod plan_json;
pub mod plan_text;
pub mod ranked;
pub mod reach_text;
pub mod table;
pub mod verify_json;
pub mod why_none;
