//! The supervisor status service in-process: `query_status` gets the table, and a query
//! with an unknown schema version is answered with a clear SchemaMismatch error.
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use pingrip_runtime::query_status;
use pingrip_runtime::{catalog, create_node};
use pingrip_supervisor::StatusServer;
use pingrip_tests::harness::{DEADLINE, TestDomain, poll_until};
use pingrip_wire::{
    ChildState, ChildStatus, ErrorCode, MessageKind, SCHEMA_VERSION, StatusQuery, WireError,
    WireHeader,
};

fn table() -> Vec<ChildStatus> {
    let mut a = ChildStatus::new("grasp-enum", 0, 2);
    a.state = ChildState::Running;
    a.pid = 4711;
    let mut b = ChildStatus::new("grasp-enum", 1, 2);
    b.state = ChildState::GaveUp;
    b.restarts = 5;
    vec![a, b]
}

/// Serves `table()` from a thread (ipc ports are !Send, so they live in it).
fn serve(d: &TestDomain) -> (Arc<AtomicBool>, std::thread::JoinHandle<()>) {
    let cfg = d.config.clone();
    let (ready, stop) = (
        Arc::new(AtomicBool::new(false)),
        Arc::new(AtomicBool::new(false)),
    );
    let (r, s) = (ready.clone(), stop.clone());
    let t = std::thread::spawn(move || {
        let node = create_node("fake-supervisor", &cfg).unwrap();
        let svc = catalog::status(&node).unwrap();
        let server = StatusServer::create(&node, &svc, 2).unwrap();
        r.store(true, Ordering::SeqCst);
        while !s.load(Ordering::SeqCst) {
            server.serve(&table());
            std::thread::sleep(Duration::from_millis(1));
        }
    });
    poll_until(DEADLINE, "status server ready", || {
        ready.load(Ordering::SeqCst).then_some(())
    });
    (stop, t)
}

#[test]
fn query_status_returns_the_table() {
    let d = TestDomain::new("status-ok");
    let (stop, t) = serve(&d);
    let rows = query_status(&d.config, DEADLINE).unwrap();
    stop.store(true, Ordering::SeqCst);
    t.join().unwrap();
    assert_eq!(rows, table());
}

#[test]
fn unknown_schema_version_gets_a_clear_error_reply() {
    let d = TestDomain::new("status-schema");
    let (stop, t) = serve(&d);
    let node = create_node("old-client", &d.config).unwrap();
    let svc = catalog::status(&node).unwrap();
    let client = svc.client_builder().create().unwrap();
    let mut req = client.loan_uninit().unwrap();
    let mut hdr = WireHeader::new(MessageKind::StatusQuery, 0);
    hdr.schema_version = SCHEMA_VERSION + 7;
    *req.user_header_mut() = hdr;
    let pending = req.write_payload(StatusQuery::default()).send().unwrap();
    let err = poll_until(DEADLINE, "an error reply", || {
        let resp = pending.receive().unwrap()?;
        assert!(resp.payload().is_empty());
        Some(
            resp.user_header()
                .check(MessageKind::StatusReply)
                .unwrap_err(),
        )
    });
    stop.store(true, Ordering::SeqCst);
    t.join().unwrap();
    match err {
        WireError::Remote { code, message } => {
            assert_eq!(code, ErrorCode::SchemaMismatch);
            assert!(
                message.contains(&format!(
                    "schema version {} is not supported",
                    SCHEMA_VERSION + 7
                )),
                "{message}"
            );
        }
        other => panic!("unexpected {other:?}"),
    }
}
