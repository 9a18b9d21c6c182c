//! The render crate's integration tests, one binary with a module per topic (as
//! iceoryx2's `tests/tests.rs`): one link instead of one per file.

mod common;
mod grasp_svg;
mod ics_svg;
