//! What the tests of a killed and restarted service look at: the supervisor's row of
//! the restarted child, the rows of the others, and the steps the actuator executed
//! (its gripper-state updates).
use pingrip_tests::harness::{DEADLINE, poll_until, status};
use pingrip_tests::pipeline::TestCell;
use pingrip_wire::ChildStatus;

/// Waits until `service`/`instance` restarted and runs again; returns its row.
pub fn restarted(cell: &TestCell, service: &str, instance: u32) -> ChildStatus {
    poll_until(
        DEADLINE,
        &format!("{service}/{instance} restarted and running"),
        || {
            let rows = status(&cell.domain.config)?;
            rows.into_iter().find(|r| {
                r.name == service
                    && r.instance == instance
                    && r.restarts >= 1
                    && r.state == pingrip_wire::ChildState::Running
            })
        },
    )
}

/// Asserts that no child but `service`/`instance` restarted.
pub fn others_untouched(cell: &TestCell, service: &str, instance: u32) {
    for r in cell.status() {
        if !(r.name == service && r.instance == instance) {
            assert_eq!(r.restarts, 0, "only the faulty child restarted: {r:?}");
        }
    }
}

/// Collects the step index of every gripper-state update of `job` until `n` steps were
/// seen and the stream is quiet for a moment (a repeated step would show up).
pub fn count_executed_steps(
    cfg: iceoryx2::config::Config,
    job: u64,
    n: usize,
) -> std::thread::JoinHandle<Vec<u32>> {
    let (tx, rx) = std::sync::mpsc::channel();
    let handle = std::thread::spawn(move || {
        let node = pingrip_runtime::create_node("gripper-watch", &cfg).expect("watch node");
        let sub = pingrip_runtime::catalog::gripper_state(&node)
            .expect("gripper-state service")
            .subscriber_builder()
            .buffer_size(4)
            .create()
            .expect("gripper-state subscriber");
        tx.send(()).expect("ready");
        let mut steps = Vec::new();
        let mut quiet_since = std::time::Instant::now();
        let start = std::time::Instant::now();
        while start.elapsed() < DEADLINE {
            let mut got = false;
            while let Ok(Some(s)) = sub.receive() {
                got = true;
                if s.payload().wire.job_id == job {
                    steps.push(s.payload().step);
                }
            }
            if got {
                quiet_since = std::time::Instant::now();
            } else if steps.len() >= n
                && quiet_since.elapsed() > std::time::Duration::from_millis(500)
            {
                break;
            }
            std::thread::sleep(std::time::Duration::from_micros(200));
        }
        steps
    });
    rx.recv().expect("watcher ready");
    handle
}
