//! Section 3 of the IPC bench: SIGKILL a service of the running cell and time until it is
//! back (path-search: answers a plan query; graph-build: a new process is running).

use std::time::{Duration, Instant};

use pingrip_client::Client;
use pingrip_wire::{ChildState, PlanRequest};

fn child_row(client: &Client, name: &str) -> Option<pingrip_wire::ChildStatus> {
    client
        .status(Duration::from_millis(500))
        .ok()?
        .into_iter()
        .find(|r| r.name == name && r.instance == 0)
}

fn sigkill(pid: u32) {
    // SAFETY: kill(2) on a single pid; no memory involved.
    #[allow(unsafe_code, reason = "kill(2) needs libc")]
    unsafe {
        libc::kill(pid as i32, libc::SIGKILL);
    }
}

/// `kills` × SIGKILL path-search/0, each timed until a plan query sent right after the
/// kill returns: `Client::plan` notices that the killed server is gone (once its node is
/// reaped) and asks again every 20 ms until the restarted replica answers.
pub fn restart_path_search(client: &mut Client, req: PlanRequest, kills: usize) -> Vec<Duration> {
    let plan = |client: &mut Client, timeout_s: u64| {
        client.plan(
            req.graph_id,
            req.from_node,
            req.to_node,
            false,
            Duration::from_secs(timeout_s),
        )
    };
    let mut times = Vec::new();
    for _ in 0..kills {
        plan(client, 30).expect("a plan before the kill");
        let row = wait_row_running(client, "path-search", 0);
        let t = Instant::now();
        sigkill(row.pid);
        plan(client, 60).expect("a plan after the restart");
        times.push(t.elapsed());
    }
    times
}

fn wait_row_running(client: &Client, name: &str, not_pid: u32) -> pingrip_wire::ChildStatus {
    let start = Instant::now();
    loop {
        if let Some(r) = child_row(client, name)
            && r.state == ChildState::Running
            && r.pid != 0
            && r.pid != not_pid
        {
            return r;
        }
        assert!(
            start.elapsed() < Duration::from_secs(30),
            "{name} not running again within 30 s"
        );
        std::thread::sleep(Duration::from_millis(1));
    }
}

/// `kills` × SIGKILL graph-build/0, each timed until the supervisor reports a new
/// process running (its first heartbeat); graph-build has no query of its own.
pub fn restart_graph_build(client: &Client, kills: usize) -> Vec<Duration> {
    let mut times = Vec::new();
    for _ in 0..kills {
        let row = wait_row_running(client, "graph-build", 0);
        std::thread::sleep(Duration::from_millis(50));
        let t = Instant::now();
        sigkill(row.pid);
        wait_row_running(client, "graph-build", row.pid);
        times.push(t.elapsed());
    }
    times
}
