//! `pingrip-actuator`: see the library docs.
fn main() -> std::process::ExitCode {
    pingrip_actuator::main()
}
