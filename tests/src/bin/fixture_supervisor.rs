//! Fixture: the real supervisor. Not a fake: `pingrip_supervisor::cli_main` built as a
//! binary of this crate so the tests find it with `env!("CARGO_BIN_EXE_fixture-supervisor")`.
fn main() -> std::process::ExitCode {
    pingrip_supervisor::cli_main()
}
