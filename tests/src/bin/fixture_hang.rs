//! Fixture: a service that hangs. Fakes a deadlocked service: it behaves like the echo
//! fixture until it receives the ping `HANG_REQUEST`; it answers that one, then stops
//! heartbeating and answering but stays alive (only SIGKILL ends it quickly).
fn main() -> std::process::ExitCode {
    pingrip_runtime::service_main::<pingrip_tests::fixtures::Echo<true>>(
        "fixture-hang",
        "echo that hangs on request",
    )
}
