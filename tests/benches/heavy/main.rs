//! Warm plan queries through path-search while grasp-enum enumerates a heavy job, and
//! with the cell idle (issue 16): the plan path must not be starved by a heavy job.
//! Prints a markdown table for `BENCHMARKS.md`.
//!
//! A test cell (`pingrip_tests::pipeline::TestCell`: the real supervisor and service
//! binaries of this profile, one path-search replica, grasp-enum at nice 5 as in
//! `deploy/pingrip.toml`) gets the tetrahedron on a 4×4 plate; its plan query (one start
//! and goal, goal tree cached) is then asked `PINGRIP_BENCH_QUERIES` (5 000) times idle,
//! and again, as often as it answers, while a second client's heavy job (a CAD part on
//! the full 8×8 plate, `PINGRIP_BENCH_HEAVY`, default the hex nut) is accepted and not
//! finished. No timing asserts.
//!
//! ```sh
//! cargo bench -p pingrip-tests --bench heavy
//! ```
use std::sync::Arc;
use std::sync::atomic::{AtomicU8, Ordering};

use pingrip_wire::pipeline::JobPhase;

const ENUMERATING: u8 = 1;
const BUILDING: u8 = 2;
use std::time::{Duration, Instant};

use pingrip_client::{Client, ConnectOptions, JobSpec, pick_endpoints};
use pingrip_test_fixtures::{gripper, part_bytes};
use pingrip_tests::harness::DEADLINE;
use pingrip_tests::pipeline::{CellSpec, TestCell};
use pingrip_wire::PartFormat;

fn pct(sorted: &[u64], q: f64) -> f64 {
    let i = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len()) - 1;
    sorted[i] as f64 / 1e3
}

fn row(what: &str, mut ns: Vec<u64>, failed: usize) -> String {
    ns.sort_unstable();
    if ns.is_empty() {
        return format!("| {what} | 0 | – | – | – | – | {failed} |");
    }
    format!(
        "| {what} | {} | {:.1} | {:.1} | {:.1} | {:.1} | {failed} |",
        ns.len(),
        pct(&ns, 0.5),
        pct(&ns, 0.99),
        pct(&ns, 0.999),
        pct(&ns, 1.0)
    )
}

fn load_avg() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_default()
}

fn main() {
    let queries: usize = std::env::var("PINGRIP_BENCH_QUERIES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(5_000);
    let heavy_part =
        std::env::var("PINGRIP_BENCH_HEAVY").unwrap_or_else(|_| "cad/hex_nut.stl".into());
    let spec = CellSpec {
        path_search: 1,
        batch_size: pingrip_grasp_enum::BATCH_SIZE,
        grasp_enum_keys: "nice = 5".into(),
        ..CellSpec::default()
    };
    let cell = TestCell::start("bench-heavy", &spec);
    let opts = ConnectOptions { grasps: false };
    let mut client = Client::connect_with(&cell.domain.config, opts).expect("client");
    let (bytes, g) = (part_bytes("tetrahedron.obj"), gripper(4));
    let small = JobSpec {
        name: "tetrahedron.obj",
        bytes: &bytes,
        format: PartFormat::Obj,
        gripper: &g,
    };
    let job = client.submit(&small, DEADLINE).expect("accepted");
    let graph = client.wait_graph(job, DEADLINE, |_| {}).expect("graph");
    let (from, to, hops) =
        pick_endpoints(&graph.offsets, &graph.targets, 32).expect("a non-empty graph");
    client.spin_budget = Duration::from_secs(1);
    let timeout = Duration::from_secs(5);
    let query = |client: &mut Client| {
        let t = Instant::now();
        let ok = client.plan(job, from, to, false, timeout).is_ok();
        (t.elapsed().as_nanos() as u64, ok)
    };
    for _ in 0..1000 {
        query(&mut client);
    }
    let load_idle = load_avg();
    let (mut idle, mut idle_failed) = (Vec::with_capacity(queries), 0);
    for _ in 0..queries {
        let (ns, ok) = query(&mut client);
        idle.push(ns);
        idle_failed += usize::from(!ok);
    }

    // 0: not yet accepted or done; ENUMERATING from its acceptance; BUILDING from
    // graph-build's `Building`.
    let busy = Arc::new(AtomicU8::new(0));
    let (cfg, flag, part) = (cell.domain.config.clone(), busy.clone(), heavy_part.clone());
    let heavy = std::thread::spawn(move || {
        let mut c = Client::connect_with(&cfg, opts).expect("second client");
        let (bytes, g) = (part_bytes(&part), gripper(8));
        let spec = JobSpec {
            name: &part,
            bytes: &bytes,
            format: PartFormat::Stl,
            gripper: &g,
        };
        let t = Instant::now();
        let job = c.submit(&spec, DEADLINE).expect("the heavy job accepted");
        flag.store(ENUMERATING, Ordering::SeqCst);
        let mut enumerated = None;
        let r = c.wait_graph(job, Duration::from_secs(600), |p| {
            if p.phase == JobPhase::Building {
                enumerated.get_or_insert(t.elapsed());
                flag.store(BUILDING, Ordering::SeqCst);
            }
        });
        flag.store(0, Ordering::SeqCst);
        (t.elapsed(), enumerated, r.map(|r| r.nodes.len()))
    });
    // Per phase of the heavy job: latencies, failures, the load average seen.
    let mut during = [
        (Vec::new(), 0usize, String::new()),
        (Vec::new(), 0, String::new()),
    ];
    while !heavy.is_finished() {
        let phase = busy.load(Ordering::SeqCst);
        if phase == 0 {
            std::thread::sleep(Duration::from_millis(1));
            continue;
        }
        let (ns, ok) = query(&mut client);
        let bucket = &mut during[usize::from(phase == BUILDING)];
        bucket.0.push(ns);
        bucket.1 += usize::from(!ok);
        if bucket.0.len() == 1000 {
            bucket.2 = load_avg();
        }
    }
    let (took, enumerated, nodes) = heavy.join().expect("heavy thread");
    let restarts: u32 = cell.status().iter().map(|r| r.restarts).sum();
    println!("# plan queries during a heavy job (issue 16)\n");
    println!(
        "plan: node {from} -> {to} ({hops} hops) of job {job}; heavy job {heavy_part} on 8x8: \
         enumerated in {:.1} s, graph after {:.1} s, {} nodes; restarts during the run: \
         {restarts}\n",
        enumerated.unwrap_or_default().as_secs_f64(),
        took.as_secs_f64(),
        nodes.map_or_else(|e| format!("failed ({e})"), |n| n.to_string())
    );
    println!(
        "| warm plan query through path-search | queries | p50 µs | p99 µs | p99.9 µs | max µs | failed |"
    );
    println!("|---|---|---|---|---|---|---|");
    println!(
        "{}",
        row(&format!("idle (load {load_idle})"), idle, idle_failed)
    );
    let [
        (enum_ns, enum_failed, enum_load),
        (build_ns, build_failed, build_load),
    ] = during;
    let what = format!("while it enumerates (load {enum_load})");
    println!("{}", row(&what, enum_ns, enum_failed));
    let what = format!("while its graph is built (load {build_load})");
    println!("{}", row(&what, build_ns, build_failed));
}
