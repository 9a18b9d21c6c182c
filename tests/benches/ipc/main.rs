//! What the process split costs (issue 4): a running cell (the real `pingrip-supervisor`
//! and service binaries, each in its own process, zero-copy iceoryx2) against the same
//! work done in-process, in one run. Prints markdown tables for `BENCHMARKS.md`.
//!
//! 1. Warm plan query (same goal repeatedly, its goal tree cached) through
//!    `pingrip/plan` vs `TreeCache::path` + `plan_from_path` on the same graph.
//! 2. The demo's job (tetrahedron, 4×4 gripper): submit → graph received vs
//!    enumerate + `ManipulationGraph::build` in-process, alternating in blocks of
//!    [`BLOCK`], each run after [`SETTLE_MS`].
//! 3. SIGKILL of path-search (and of graph-build) until it answers again.
//!
//! Needs the service binaries of the same profile next to the bench's directory:
//!
//! ```sh
//! cargo build --release --workspace --bins && cargo bench -p pingrip-tests --bench ipc
//! ```
//!
//! `PINGRIP_BENCH_QUERIES` (20 000), `PINGRIP_BENCH_JOBS` (5) and `PINGRIP_BENCH_KILLS`
//! (10) shrink a run; `PINGRIP_BENCH_BLOCK` (5) sets the blocks of section 2 and
//! `PINGRIP_BENCH_WARMUP` (10) the unmeasured jobs each new cell runs first. No timing
//! asserts: the goals are printed next to the numbers.
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use pingrip_client::{Cell, CellOptions, Client, JobSpec, binaries_present, pick_endpoints};
use pingrip_geometry::mesh::{LoadOptions, MeshFormat, parse_part};
use pingrip_planner::enumerate;
use pingrip_planner::plan_from_path;
use pingrip_planner::search::TreeCache;
use pingrip_planner::{EnumerateOptions, Gripper, PreparedPart, Pruning};
use pingrip_planner::{ManipulationGraph, persist};
use pingrip_runtime::{catalog, create_node};
use pingrip_store::JobStore;
use pingrip_tests::harness::TestDomain;
use pingrip_wire::pipeline::JobPhase;
use pingrip_wire::services as names;
use pingrip_wire::{PartFormat, PlanRequest, PlanStep};

const PART: &str = "tetrahedron.obj";
/// Spin budget of path-search, as in `deploy/pingrip.toml`.
const PATH_SEARCH_SPIN_US: u64 = 200;

fn env_usize(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// `target/<profile>/`: benches run from `target/<profile>/deps/`.
fn bin_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("the bench executable's path");
    let deps = exe.parent().expect("bench executable has a directory");
    deps.parent().unwrap_or(deps).to_path_buf()
}

mod cell;
mod floor;
mod local;
mod restart;
mod services;
mod stats;

use cell::*;
use floor::*;
use local::*;
use services::*;
use stats::*;

use restart::{restart_graph_build, restart_path_search};

/// How long the machine settles before each measured job (cell and in-process alike). A
/// cell job submitted the moment the in-process run returned met the end of that run:
/// its median was 1–2 ms above the same job 5 ms later, the in-process median 0.5 ms
/// (BENCHMARKS.md, "IPC", "Method"). `PINGRIP_BENCH_SETTLE_MS` sets it: the cell's
/// work after a job's graph is out (artifact, shard files, each path-search replica's
/// index, all at background priority) takes about 5–7 ms of both cores for the demo's
/// job, so with 5 ms the next job starts beside it; with 30 ms it starts on idle cores.
const SETTLE_MS: u64 = 5;

/// Jobs each new cell runs before its measured ones (`PINGRIP_BENCH_WARMUP`). The graph
/// services' subscribers keep the newest graphs' node and grasp samples (path-search 8,
/// the actuator 4), so until about ten jobs have gone through, each graph-build publish
/// loans a chunk of shared memory never written before and takes its first-touch page
/// faults in the copy (≈ 220 faults, +0.8 ms for the demo's graph); after that the
/// chunks are reused. The warm-up jobs are reported on their own line.
const WARM_UP: usize = 10;

/// The cell's and the in-process jobs alternate in blocks of this many
/// (`PINGRIP_BENCH_BLOCK`): the first job after a switch pays for what the other side
/// left in the caches (3–9 ms either way here), one job in five rather than each.
const BLOCK: usize = 5;

fn main() {
    let bin = bin_dir();
    if !binaries_present(&bin) {
        eprintln!(
            "error: the service binaries are not in {} (pingrip-supervisor, pingrip-grasp-enum, \
             pingrip-graph-build, pingrip-path-search, pingrip-actuator).\n\
             Build them with the bench's profile first:\n  \
             cargo build --release --workspace --bins && cargo bench -p pingrip-tests --bench ipc",
            bin.display()
        );
        std::process::exit(2);
    }
    let queries = env_usize("PINGRIP_BENCH_QUERIES", 20_000).max(1);
    let jobs = env_usize("PINGRIP_BENCH_JOBS", 5).max(1);
    let kills = env_usize("PINGRIP_BENCH_KILLS", 10).max(1);
    // The job store in RAM, as deployed (`/run/pingrip`, see deploy/).
    let work = pingrip_client::scratch_root().join(format!("pgt-bench-ipc-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&work);
    std::fs::create_dir_all(&work).expect("bench work dir");
    let settle =
        Duration::from_millis(env_usize("PINGRIP_BENCH_SETTLE_MS", SETTLE_MS as usize) as u64);
    let bytes = pingrip_test_fixtures::part_bytes(PART);
    let gripper = pingrip_test_fixtures::gripper(4);
    // The in-process planner runs job after job in this process, as the services do:
    // both with the services' allocator setting.
    pingrip_runtime::keep_freed_memory();
    let start_load = load_avg();
    println!("# pingrip IPC bench (issue 4)\n");
    println!("binaries: {}", bin.display());
    println!("load average at start: {start_load}\n");

    // ---- 2. The demo's job, services vs in-process (deploy cell, 2 path-search replicas).
    let bc = start_cell(&bin, &work, DEPLOY, 2, "bench-ipc-deploy2");
    let store = JobStore::open(&work.join("data")).expect("job store");
    let mut client = bc.client();
    let mut svc = Vec::new();
    let mut local = Vec::new();
    let mut last_run = None;
    let mut graph = None;
    let mut grasps = 0;
    // Warm-up jobs (page cache, lazy statics, the graph services' shared memory), then
    // alternate.
    let warm_up = env_usize("PINGRIP_BENCH_WARMUP", WARM_UP).max(1);
    let cold: Vec<Duration> = (0..warm_up)
        .map(|_| {
            std::thread::sleep(settle);
            through_services(&mut client, &store, &bytes, &gripper).total
        })
        .collect();
    let _ = in_process(&bytes, &gripper, &work);
    let (mut enum_t, mut build_t, mut save_t) = (Vec::new(), Vec::new(), Vec::new());
    let mut marks = Vec::new();
    let mut first_plans = Vec::new();
    let block = env_usize("PINGRIP_BENCH_BLOCK", BLOCK).max(1);
    let mut done = 0;
    while done < jobs {
        let n = block.min(jobs - done);
        done += n;
        for _ in 0..n {
            std::thread::sleep(settle);
            let run = through_services(&mut client, &store, &bytes, &gripper);
            svc.push(run.total);
            marks.push(run.milestones());
            first_plans.push((run.first_plan, run.first_plan - run.total));
            last_run = Some(run);
        }
        for _ in 0..n {
            std::thread::sleep(settle);
            let l = in_process(&bytes, &gripper, &work);
            local.push(l.total);
            enum_t.push(l.enumerate);
            build_t.push(l.build);
            save_t.push(l.save);
            graph = Some(l.graph);
            grasps = l.grasps;
        }
    }
    let run = last_run.expect("at least one job");
    let graph = graph.expect("at least one in-process graph");
    let (o, t) = graph.edges.as_parts();
    assert_eq!(
        (run.offsets.as_slice(), run.targets.as_slice()),
        (o, t),
        "the cell's graph is the in-process graph"
    );
    assert_eq!(
        run.grasps, grasps as u64,
        "the shards' feasible grasp count"
    );
    let (from, to, hops) = pick_endpoints(o, t, 32).expect("a non-empty graph");
    let req = PlanRequest {
        graph_id: run.job,
        from_node: from,
        to_node: to,
        fastest: 0,
        reserved: 0,
    };

    // ---- 1. Warm plan queries.
    let mut cache = TreeCache::new(&graph.edges, 16);
    let path = cache.path(from, to).expect("a path");
    let want: Vec<PlanStep> = plan_from_path(&graph, &gripper, path)
        .steps
        .iter()
        .map(|s| pingrip_wire_convert::steps::to_wire(s).expect("wire step"))
        .collect();
    let mut inproc = Vec::with_capacity(queries);
    let mut inproc_wire = Vec::with_capacity(queries);
    for _ in 0..1000 {
        black_box(plan_from_path(
            &graph,
            &gripper,
            cache.path(from, to).expect("path"),
        ));
    }
    for _ in 0..queries {
        let t = Instant::now();
        let p = plan_from_path(&graph, &gripper, cache.path(from, to).expect("path"));
        inproc.push(t.elapsed().as_nanos() as u64);
        black_box(p);
    }
    for _ in 0..queries {
        let t = Instant::now();
        let p = plan_from_path(&graph, &gripper, cache.path(from, to).expect("path"));
        let w: Vec<PlanStep> = p
            .steps
            .iter()
            .filter_map(pingrip_wire_convert::steps::to_wire)
            .collect();
        inproc_wire.push(t.elapsed().as_nanos() as u64);
        black_box(w);
    }
    let inproc = stats(inproc);
    let inproc_wire = stats(inproc_wire);

    let ipc_queries = |client: &mut Client| {
        // The client spins for its whole timeout: it polls, never blocks.
        client.spin_budget = Duration::from_secs(1);
        let got = client
            .plan(run.job, from, to, false, Duration::from_secs(30))
            .expect("a plan");
        assert_eq!(got, want, "the service's plan is the in-process plan");
        for _ in 0..1000 {
            black_box(client.plan(run.job, from, to, false, Duration::from_secs(1))).ok();
        }
        let mut ns = Vec::with_capacity(queries);
        let mut failed = 0;
        for _ in 0..queries {
            let t = Instant::now();
            let r = client.plan(run.job, from, to, false, Duration::from_secs(1));
            ns.push(t.elapsed().as_nanos() as u64);
            failed += usize::from(r.is_err());
        }
        (stats(ns), failed)
    };
    let load_q2 = load_avg();
    let (ipc2, failed2) = ipc_queries(&mut client);
    drop(client);
    let mut bc = bc;
    bc.cell.stop();
    drop(bc);

    // What the machine allows, with no cell running: the bare round trip and the gaps
    // of a busy core.
    let bare = bare_round_trips(&want, queries);
    let gaps = core_gaps(1.0);

    // One replica: the same queries, then the restarts (a single replica is the one that
    // must come back), with the deploy timings and the test-cell timings.
    let bc = start_cell(&bin, &work, DEPLOY, 1, "bench-ipc-deploy1");
    let mut client = bc.client();
    let load_q1 = load_avg();
    let (ipc1, failed1) = ipc_queries(&mut client);

    // Where the restarted path-search spends time before its first answer: loading the
    // artifact from the job store and building the goal-tree cache.
    let mut loads = Vec::new();
    for _ in 0..5 {
        let t = Instant::now();
        let job = store.read_job(run.job).expect("read job");
        let (_, g) = store.load_graph(&job).expect("load graph");
        let c = TreeCache::new(&g.edges, 16);
        loads.push(t.elapsed());
        black_box((g, c));
    }

    // The notify() each plan query sends (the service is spinning, so it only costs).
    let notify_ns = {
        let node = create_node("bench-notify", &bc.cell.iox).expect("node");
        let n = catalog::event(&node, names::PLAN)
            .expect("plan event")
            .notifier_builder()
            .default_event_id(iceoryx2::prelude::EventId::new(names::EVENT_DATA))
            .create()
            .expect("notifier");
        let mut ns = Vec::with_capacity(2000);
        for _ in 0..2000 {
            let t = Instant::now();
            let _ = n.notify();
            ns.push(t.elapsed().as_nanos() as u64);
        }
        stats(ns)
    };

    let load_r = load_avg();
    let ps_deploy = restart_path_search(&mut client, req, kills);
    let gb_deploy = restart_graph_build(&client, kills);
    drop(client);
    let mut bc = bc;
    bc.cell.stop();
    drop(bc);

    let bc = start_cell(&bin, &work, FAST, 1, "bench-ipc-fast1");
    let mut client = bc.client();
    // The same job with a 50 ms heartbeat, back to back, after the same warm-up.
    let mut newest = 0;
    for _ in 0..warm_up {
        std::thread::sleep(settle);
        newest = through_services(&mut client, &store, &bytes, &gripper).job;
    }
    let svc_fast: Vec<Duration> = (0..jobs)
        .map(|_| {
            std::thread::sleep(settle);
            let run = through_services(&mut client, &store, &bytes, &gripper);
            newest = run.job;
            run.total
        })
        .collect();
    // The same graph as `req`'s, of a job the store still holds (it keeps the newest 32:
    // with more jobs above, `req`'s own is gone).
    let req_fast = PlanRequest {
        graph_id: newest,
        ..req
    };
    let ps_fast = restart_path_search(&mut client, req_fast, kills);
    let gb_fast = restart_graph_build(&client, kills);
    drop(client);
    let mut bc = bc;
    bc.cell.stop();
    drop(bc);
    let end_load = load_avg();
    let _ = std::fs::remove_dir_all(&work);

    // ---- Report.
    println!(
        "graph: {} nodes, {} edges; query {from} → {to}: {hops} hops, {} steps ({} reply slice(s))",
        graph.num_nodes(),
        t.len(),
        want.len(),
        want.len()
            .div_ceil(pingrip_path_search::STEPS_PER_REPLY)
            .max(1)
    );
    println!(
        "path-search spin budget {PATH_SEARCH_SPIN_US} µs (deploy/pingrip.toml); client spin budget \
         = its whole timeout (polls)\n"
    );
    println!("## 1. Warm plan query ({queries} queries, µs)\n");
    println!("| case | p50 | p99 | p99.9 | max | failed |");
    println!("|---|---|---|---|---|---|");
    let row = |name: &str, s: Stats, failed: usize| {
        println!(
            "| {name} | {:.2} | {:.2} | {:.2} | {:.1} | {failed} |",
            s.p50, s.p99, s.p999, s.max
        )
    };
    row(
        "in-process: `TreeCache::path` + `plan_from_path`",
        inproc,
        0,
    );
    row(
        "in-process: + `to_wire` (what the service also does)",
        inproc_wire,
        0,
    );
    row(
        &format!("IPC, 1 path-search replica, as deployed (load {load_q1})"),
        ipc1,
        failed1,
    );
    row(
        &format!("IPC, 2 path-search replicas (load {load_q2})"),
        ipc2,
        failed2,
    );
    row(
        "one `notify()` on `pingrip/plan` (part of every query)",
        notify_ns,
        0,
    );
    row(
        "floor: bare iceoryx2 round trip of `pingrip/plan`, same reply, two threads polling",
        bare,
        0,
    );
    println!(
        "\nfloor: a busy core here loses {:.0} µs (median) about {:.0} times a second (timer \
         and host interrupts); a query of t µs with both ends spinning is hit with a \
         probability of ≈ t·{:.0}/s (up to twice that), so the p99 takes one such gap from \
         t ≈ {:.1} µs on (at worst {:.1} µs)",
        gaps.median_us,
        gaps.per_second,
        gaps.per_second,
        0.01 / gaps.per_second * 1e6,
        0.01 / (2.0 * gaps.per_second) * 1e6,
    );
    println!();
    for (name, s) in [("1 replica", ipc1), ("2 replicas", ipc2)] {
        println!(
            "- IPC overhead, {name}: p50 {:.2} µs, p99 {:.2} µs, p99.9 {:.2} µs \
             (goals: p99 < 50 µs {}, overhead < 10 µs at p50 {} / p99 {})",
            s.p50 - inproc.p50,
            s.p99 - inproc.p99,
            s.p999 - inproc.p999,
            if s.p99 < 50.0 { "met" } else { "NOT met" },
            if s.p50 - inproc.p50 < 10.0 {
                "met"
            } else {
                "NOT met"
            },
            if s.p99 - inproc.p99 < 10.0 {
                "met"
            } else {
                "NOT met"
            },
        );
    }

    println!(
        "\n## 2. The demo's job, submit → graph received ({jobs} runs each, alternating in blocks of {block}, {} ms settle before each, ms)\n",
        settle.as_millis()
    );
    let (smin, smed, smax) = min_med_max(&svc);
    let (lmin, lmed, lmax) = min_med_max(&local);
    println!("| case | min | median | max |");
    println!("|---|---|---|---|");
    let (fmin, fmed, fmax) = min_med_max(&svc_fast);
    println!(
        "| through the cell, heartbeat 200 ms (deploy timings; 2 grasp-enum shards, graph-build) | {smin:.1} | {smed:.1} | {smax:.1} |"
    );
    println!(
        "| through the cell, heartbeat 50 ms (test-cell timings) | {fmin:.1} | {fmed:.1} | {fmax:.1} |"
    );
    println!(
        "| in-process (parse + prepare + enumerate + `ManipulationGraph::build`) | {lmin:.1} | {lmed:.1} | {lmax:.1} |"
    );
    let (cmin, cmed, cmax) = min_med_max(&cold);
    println!(
        "| through the cell, its first {warm_up} jobs (warm-up, deploy timings; not in the overhead) | {cmin:.1} | {cmed:.1} | {cmax:.1} |"
    );
    let in_order = |v: &[Duration]| -> String {
        v.iter()
            .map(|d| format!("{:.1}", d.as_secs_f64() * 1e3))
            .collect::<Vec<_>>()
            .join(" ")
    };
    println!(
        "\nin run order (ms): cell {}; in-process {}; test cell {}",
        in_order(&svc),
        in_order(&local),
        in_order(&svc_fast)
    );
    println!(
        "\noverhead: median {:.1} ms = {:.0} % of the in-process time (goal: within 10 % or 2 ms, whichever is larger: {})",
        smed - lmed,
        (smed - lmed) / lmed * 100.0,
        if smed - lmed <= (0.10 * lmed).max(2.0) {
            "met"
        } else {
            "NOT met"
        }
    );
    println!(
        "overhead with a 50 ms heartbeat: median {:.1} ms = {:.0} %",
        fmed - lmed,
        (fmed - lmed) / lmed * 100.0
    );
    println!(
        "\nin-process split (medians): parse + prepare + enumerate {:.1} ms, filter + build {:.1} ms; \
         saving the artifact (graph-build does it after publishing; in neither time): {:.1} ms",
        median_ms(&enum_t),
        median_ms(&build_t),
        median_ms(&save_t)
    );
    let med = |i: usize| {
        median_ms(
            &marks
                .iter()
                .map(|m: &[Duration; 5]| m[i])
                .collect::<Vec<_>>(),
        )
    };
    println!(
        "\nmedian timeline over the {} runs (ms since submit): accepted {:.1}, every shard \
         done {:.1}, graph-build building {:.1}, graph ready {:.1}, graph received {:.1}",
        marks.len(),
        med(0),
        med(1),
        med(2),
        med(3),
        med(4)
    );
    let (plan_since_submit, plan_after_graph): (Vec<Duration>, Vec<Duration>) =
        first_plans.iter().copied().unzip();
    let (a, m, b) = min_med_max(&plan_since_submit);
    let (c, d, e) = min_med_max(&plan_after_graph);
    println!(
        "\nfirst plan answered (one-step query sent when the graph is received), ms min / median / max: \
         since submit {a:.1} / {m:.1} / {b:.1}; after the graph was received {c:.2} / {d:.2} / {e:.2}"
    );
    println!(
        "\nlast run's timeline (ms since submit): accepted {:.1}",
        run.accepted.as_secs_f64() * 1e3
    );
    for (p, shard, t) in &run.phases {
        println!("- {p:?} shard {shard}: {:.1}", t.as_secs_f64() * 1e3);
    }
    println!("- graph received: {:.1}", run.total.as_secs_f64() * 1e3);
    println!(
        "- shard files and artifact stored (after the graph went out; not in the job time): {:.1}",
        run.persisted.as_secs_f64() * 1e3
    );

    println!("\n## 3. Restart after SIGKILL until it answers again ({kills} kills each, ms)\n");
    println!("| service, cell timings | until | min | median | max | goal < 200 ms |");
    println!("|---|---|---|---|---|---|");
    for (svc_name, until, timing, v) in [
        (
            "path-search",
            "a plan query is answered",
            DEPLOY,
            &ps_deploy,
        ),
        ("graph-build", "status: new pid running", DEPLOY, &gb_deploy),
        ("path-search", "a plan query is answered", FAST, &ps_fast),
        ("graph-build", "status: new pid running", FAST, &gb_fast),
    ] {
        let (a, m, b) = min_med_max(v);
        println!(
            "| {svc_name}, {} | {until} | {a:.1} | {m:.1} | {b:.1} | {} |",
            timing.label,
            if b < 200.0 {
                "met"
            } else if m < 200.0 {
                "median only"
            } else {
                "NOT met"
            }
        );
    }
    println!(
        "\npath-search's first answer includes loading the graph artifact + goal-tree cache: \
         median {:.1} ms in-process (`JobStore::load_graph` + `TreeCache::new`)",
        median_ms(&loads)
    );
    println!(
        "\nload average: start {start_load}, queries {load_q2} / {load_q1}, restarts {load_r}, end {end_load}"
    );
}
