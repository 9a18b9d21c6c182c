//! `pingrip-grasp-enum`: see the library docs.
fn main() -> std::process::ExitCode {
    pingrip_grasp_enum::main()
}
