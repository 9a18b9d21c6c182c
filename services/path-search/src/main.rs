//! `pingrip-path-search`: see the library docs.
fn main() -> std::process::ExitCode {
    pingrip_path_search::main()
}
