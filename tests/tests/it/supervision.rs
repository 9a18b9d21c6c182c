//! Multi-process supervision tests (issue requirements 4, 6, 7): crash loop give-up,
//! hung child, SIGKILLed child, SIGTERM/SIGINT stop ladder with no leftovers, and
//! parallel isolated domains. Every test has its own iceoryx2 prefix and root path, so
//! they run in parallel with the same service names.
use std::time::Duration;

use pingrip_tests::harness::{
    DEADLINE, SupervisorProcess, TestDomain, ping, poll_until, process_alive, row, status,
};
use pingrip_tests::{HANG_REQUEST, echo_service, fixture};
use pingrip_wire::{ChildState, ExitKind};

const SUPERVISOR: &str = fixture!("fixture-supervisor");
const ECHO: &str = fixture!("fixture-echo");
const CRASH: &str = fixture!("fixture-crash");
const HANG: &str = fixture!("fixture-hang");
const IGNORE_TERM: &str = fixture!("fixture-ignore-term");
const PING: Duration = Duration::from_millis(500);

fn wait_for_echo(d: &TestDomain, service: &str) {
    let name = echo_service(service);
    poll_until(DEADLINE, &format!("an answer from {name}"), || {
        ping(&d.config, &name, 42, PING).ok().filter(|v| *v == 42)
    });
}

#[test]
fn crash_loop_is_given_up_while_the_rest_keeps_serving() {
    let d = TestDomain::new("crash-loop");
    let cell = d.write_cell(
        "",
        &[
            TestDomain::service("echo", ECHO, ""),
            TestDomain::service("crasher", CRASH, "max-restarts = 2"),
        ],
    );
    let _sup = SupervisorProcess::start(SUPERVISOR, &cell);
    let table = poll_until(DEADLINE, "crasher to be given up", || {
        status(&d.config)
            .filter(|t| row(t, "crasher").is_some_and(|r| r.state == ChildState::GaveUp))
    });
    let crasher = row(&table, "crasher").unwrap();
    assert_eq!(crasher.restarts, 2, "{crasher:?}");
    assert_eq!(
        (crasher.last_exit, crasher.last_exit_value),
        (ExitKind::Code, 3)
    );
    assert_eq!(crasher.pid, 0);
    // The rest of the cell keeps answering after the give-up.
    wait_for_echo(&d, "echo");
    let echo = poll_until(DEADLINE, "echo running", || {
        status(&d.config)
            .and_then(|t| row(&t, "echo").copied())
            .filter(|r| r.state == ChildState::Running)
    });
    assert_eq!(echo.restarts, 0);
}

#[test]
fn hung_child_is_killed_and_restarted() {
    let d = TestDomain::new("hung");
    let cell = d.write_cell("", &[TestDomain::service("hanger", HANG, "")]);
    let _sup = SupervisorProcess::start(SUPERVISOR, &cell);
    wait_for_echo(&d, "hanger");
    let before = poll_until(DEADLINE, "hanger running", || {
        status(&d.config)
            .and_then(|t| row(&t, "hanger").copied())
            .filter(|r| r.state == ChildState::Running)
    });
    assert_eq!(before.restarts, 0);
    // It answers the hang request, then goes silent (no heartbeats) but stays alive.
    assert_eq!(
        ping(&d.config, &echo_service("hanger"), HANG_REQUEST, DEADLINE).unwrap(),
        HANG_REQUEST
    );
    let after = poll_until(DEADLINE, "the hung child to be restarted", || {
        status(&d.config)
            .and_then(|t| row(&t, "hanger").copied())
            .filter(|r| r.restarts >= 1 && r.state == ChildState::Running)
    });
    assert_eq!(after.last_exit, ExitKind::Hung);
    assert_ne!(after.pid, before.pid);
    assert!(
        !process_alive(before.pid),
        "the hung process {} still lives",
        before.pid
    );
    wait_for_echo(&d, "hanger");
}

#[test]
fn sigkilled_child_is_restarted_and_answers_again() {
    let d = TestDomain::new("sigkill");
    let cell = d.write_cell("", &[TestDomain::service("echo", ECHO, "")]);
    let _sup = SupervisorProcess::start(SUPERVISOR, &cell);
    wait_for_echo(&d, "echo");
    let before = poll_until(DEADLINE, "echo running", || {
        status(&d.config)
            .and_then(|t| row(&t, "echo").copied())
            .filter(|r| r.pid != 0)
    });
    // SAFETY: kill(2) on the child's pid.
    #[allow(unsafe_code, reason = "kill(2) needs libc")]
    unsafe {
        libc::kill(before.pid as i32, libc::SIGKILL);
    }
    let after = poll_until(DEADLINE, "echo restarted after SIGKILL", || {
        status(&d.config)
            .and_then(|t| row(&t, "echo").copied())
            .filter(|r| r.restarts == 1 && r.pid != 0 && r.pid != before.pid)
    });
    assert_eq!(
        (after.last_exit, after.last_exit_value),
        (ExitKind::Signal, libc::SIGKILL)
    );
    wait_for_echo(&d, "echo");
}

fn stop_by_signal(sig: i32, tag: &str) {
    let d = TestDomain::new(tag);
    let cell = d.write_cell(
        "",
        &[
            TestDomain::service("echo", ECHO, ""),
            TestDomain::service("stubborn", IGNORE_TERM, ""),
        ],
    );
    let mut sup = SupervisorProcess::start(SUPERVISOR, &cell);
    wait_for_echo(&d, "echo");
    let table = poll_until(DEADLINE, "both children running", || {
        status(&d.config).filter(|t| t.iter().all(|r| r.state == ChildState::Running))
    });
    let pids: Vec<u32> = table.iter().map(|r| r.pid).collect();
    sup.signal(sig);
    let exit = poll_until(DEADLINE, "the supervisor to exit", || sup.try_wait());
    assert!(exit.success(), "supervisor exit: {exit:?}");
    for pid in pids {
        assert!(!process_alive(pid), "child {pid} survived the stop ladder");
    }
    assert!(
        d.domain_processes().is_empty(),
        "{:?}",
        d.domain_processes()
    );
    assert_eq!(
        d.shm_leftovers(),
        Vec::<String>::new(),
        "shm left in /dev/shm"
    );
    assert_eq!(
        d.root_files(),
        Vec::<std::path::PathBuf>::new(),
        "files left under the root path"
    );
}

#[test]
fn sigterm_stops_every_child_and_leaves_nothing_behind() {
    stop_by_signal(libc::SIGTERM, "sigterm");
}

#[test]
fn sigint_stops_every_child_and_leaves_nothing_behind() {
    stop_by_signal(libc::SIGINT, "sigint");
}

#[test]
fn parallel_domains_with_the_same_service_names_do_not_interfere() {
    let a = TestDomain::new("parallel-a");
    let b = TestDomain::new("parallel-b");
    let svc = [TestDomain::service("echo", ECHO, "")];
    let _sa = SupervisorProcess::start(SUPERVISOR, &a.write_cell("", &svc));
    let _sb = SupervisorProcess::start(SUPERVISOR, &b.write_cell("", &svc));
    wait_for_echo(&a, "echo");
    wait_for_echo(&b, "echo");
    let ra = poll_until(DEADLINE, "a: echo pid", || {
        status(&a.config)
            .and_then(|t| row(&t, "echo").copied())
            .filter(|r| r.pid != 0)
    });
    // SAFETY: kill(2) on domain a's child.
    #[allow(unsafe_code, reason = "kill(2) needs libc")]
    unsafe {
        libc::kill(ra.pid as i32, libc::SIGKILL);
    }
    poll_until(DEADLINE, "a: echo restarted", || {
        status(&a.config)
            .and_then(|t| row(&t, "echo").copied())
            .filter(|r| r.restarts == 1)
    });
    let rb = status(&b.config)
        .and_then(|t| row(&t, "echo").copied())
        .unwrap();
    assert_eq!(rb.restarts, 0, "domain b saw domain a's restart: {rb:?}");
    assert_ne!(ra.pid, rb.pid);
    wait_for_echo(&b, "echo");
}

fn service_stops_gracefully_on(sig: i32, tag: &str) {
    use std::os::unix::process::{CommandExt, ExitStatusExt};
    let d = TestDomain::new(tag);
    let mut cfg = pingrip_runtime::ServiceConfig::new("echo");
    cfg.iceoryx = d.settings();
    let mut child = std::process::Command::new(ECHO)
        .envs(cfg.to_env())
        .env("RUST_LOG", "warn")
        .process_group(0)
        .spawn()
        .unwrap();
    wait_for_echo(&d, "echo");
    // SAFETY: kill(2) on our own child.
    #[allow(unsafe_code, reason = "kill(2) needs libc")]
    unsafe {
        libc::kill(child.id() as i32, sig);
    }
    let exit = poll_until(DEADLINE, "the service to exit", || {
        child.try_wait().unwrap()
    });
    assert_eq!(
        (exit.code(), exit.signal()),
        (Some(0), None),
        "a graceful stop exits 0"
    );
    // Its Drop removed its ports: nothing but the per-prefix global_mgmt is left.
    let shm = d.shm_leftovers();
    assert!(shm.iter().all(|n| n.ends_with(".global_mgmt")), "{shm:?}");
}

#[test]
fn runtime_service_stops_gracefully_on_sigterm() {
    service_stops_gracefully_on(libc::SIGTERM, "svc-sigterm");
}

#[test]
fn runtime_service_stops_gracefully_on_sigint() {
    service_stops_gracefully_on(libc::SIGINT, "svc-sigint");
}
