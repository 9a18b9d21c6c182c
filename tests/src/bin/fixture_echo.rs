//! Fixture: a well-behaved service built on pingrip-runtime. Fakes a healthy pingrip
//! service: heartbeats, stops on the stop event / SIGTERM / SIGINT, and answers `u64`
//! pings on `pingrip/test/echo/<service-name>`.
fn main() -> std::process::ExitCode {
    pingrip_runtime::service_main::<pingrip_tests::fixtures::Echo<false>>("fixture-echo", "echo")
}
