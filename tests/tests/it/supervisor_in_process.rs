//! The supervisor library driven in-process (`run(cell, shutdown)` in a thread): it
//! supervises, stops on `Shutdown::request`, returns the final table and removes the
//! domain; a missing binary is a clear error at start.
use pingrip_deployment::DeployConfig;
use pingrip_runtime::Shutdown;
use pingrip_supervisor::run;
use pingrip_tests::harness::{DEADLINE, TestDomain, ping, poll_until, row, status};
use pingrip_tests::{echo_service, fixture};
use pingrip_wire::ChildState;

#[test]
fn runs_in_a_thread_and_stops_on_request() {
    let d = TestDomain::new("inproc");
    let cell = d.write_cell(
        "",
        &[TestDomain::service("echo", fixture!("fixture-echo"), "")],
    );
    let cell = DeployConfig::load(&cell).unwrap();
    let shutdown = Shutdown::new();
    let sup = {
        let shutdown = shutdown.clone();
        std::thread::spawn(move || run(&cell, &shutdown))
    };
    poll_until(DEADLINE, "an echo", || {
        ping(
            &d.config,
            &echo_service("echo"),
            5,
            std::time::Duration::from_millis(500),
        )
        .ok()
    });
    poll_until(DEADLINE, "echo running", || {
        status(&d.config)
            .and_then(|t| row(&t, "echo").map(|r| r.state == ChildState::Running))
            .filter(|r| *r)
    });
    shutdown.request();
    let table = sup.join().unwrap().unwrap();
    let echo = row(&table, "echo").unwrap();
    assert_eq!(
        (echo.state, echo.pid, echo.restarts),
        (ChildState::Stopped, 0, 0)
    );
    assert!(d.shm_leftovers().is_empty(), "{:?}", d.shm_leftovers());
    assert!(d.root_files().is_empty(), "{:?}", d.root_files());
}

#[test]
fn a_missing_binary_is_a_clear_error_at_start() {
    let d = TestDomain::new("nobin");
    let path = d.write_cell(
        "",
        &[TestDomain::service(
            "ghost",
            "/nonexistent/pingrip-ghost",
            "",
        )],
    );
    let cell = DeployConfig::load(&path).unwrap();
    let err = run(&cell, &Shutdown::new()).unwrap_err().to_string();
    assert!(err.starts_with(&path.display().to_string()), "{err}");
    assert!(
        err.contains("service `ghost`: binary /nonexistent/pingrip-ghost does not exist"),
        "{err}"
    );
}
