//! `pingrip-supervisor`: see the library docs.
fn main() -> std::process::ExitCode {
    pingrip_supervisor::cli_main()
}
