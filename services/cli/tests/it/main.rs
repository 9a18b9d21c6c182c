//! The CLI's integration tests, one binary with a module per topic (as iceoryx2's
//! `tests/tests.rs`): one link instead of one per file. Most run the built `pingrip`
//! binary through [`common`]; `in_process` drives the library's `run`.

mod common;

mod demo;
mod errors;
mod graph_artifact;
mod graph_json;
mod grasps_best;
mod grasps_json;
mod help_and_cell;
mod in_process;
mod plan;
mod render;
mod simulate;
