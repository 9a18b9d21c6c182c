//! pingrip multi-process integration tests: fixture services and the test harness.
//!
//! * [`fixtures`]: handlers the fixture binaries (`src/bin/fixture_*.rs`) are built from.
//! * [`harness`]: isolated iceoryx2 domains per test, a supervisor process guard,
//!   [`harness::poll_until`], a ping client and leftover checks.
//! * [`pipeline`]: a whole cell of real services in a test domain, services run
//!   in-process, and the in-process planner's reference result.
//! * [`layering`]: the rule of which workspace crates may depend on which, checked on
//!   `cargo metadata` by `tests/it/layering.rs`.
//!
//! The supervisor runs as a separate process (signals are per process) from the
//! `fixture-supervisor` binary of this crate, which is `pingrip_supervisor::cli_main`
//! itself; cargo builds it for the tests and `env!("CARGO_BIN_EXE_fixture-supervisor")`
//! finds it, so no `cargo build -p pingrip-supervisor` step or target-dir guessing is needed
//! ([`pipeline`], compiled as a library, takes the directory of the test executable).
#![warn(missing_docs)]

pub mod fixtures;
pub mod harness;
pub mod layering;
pub mod pipeline;

/// Name of the echo service of fixture service `service`: `pingrip/test/echo/<service>`.
pub fn echo_service(service: &str) -> String {
    format!("pingrip/test/echo/{service}")
}

/// A ping with this value makes the hang fixture answer once and then hang.
pub const HANG_REQUEST: u64 = u64::MAX;
