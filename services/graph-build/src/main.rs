//! `pingrip-graph-build`: see the library docs.
fn main() -> std::process::ExitCode {
    pingrip_graph_build::main()
}
