//! What the commands print and write.
//!
//! - [`table`]: the human summary (Table-1 style rows per bottom support).
//! - [`why_none`]: why a bottom support has no grasp, from the rejection counts.
//! - [`grasps_json`]: `--json`, the schema `pingrip/grasps@1`.

pub mod grasps_json;
pub mod table;
pub mod why_none;
