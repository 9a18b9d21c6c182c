//! One file per subcommand, each a `run(args)`.

pub mod cell;
pub mod execution;
pub mod graph;
pub mod grasps;
pub mod jobs;
pub mod online;
pub mod plan;
pub mod render;
pub mod report;
pub mod simulate;
pub mod verify_graph;
