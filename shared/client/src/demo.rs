//! The demo: start a whole cell, take the bundled tetrahedron from job to executed
//! plan, print each phase's time, stop the cell.
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use pingrip_planner::Gripper;
use pingrip_wire::PartFormat;

use crate::cell::{Cell, CellOptions, exe_dir, scratch_root};
use crate::client::{Client, ConnectOptions, JobSpec};
use crate::error::{ClientError, ClientResult};

/// The bundled demo part.
pub const TETRAHEDRON: &[u8] = include_bytes!("../../../deploy/parts/tetrahedron.obj");

/// Options of [`demo`].
#[derive(Debug, Clone)]
pub struct DemoOptions {
    /// Directory with `pingrip-supervisor` and the service binaries.
    pub bin_dir: PathBuf,
    /// Scratch directory (cell config, job store, iceoryx2 root); removed afterwards.
    /// Default: under [`scratch_root`] (RAM where there is `/dev/shm`).
    pub work_dir: PathBuf,
    /// The gripper (the demo default is the default cell with a 4×4 grid, fast).
    pub gripper: Gripper,
    /// Simulated time per second of actuation.
    pub time_scale: f64,
    /// Print the phases to stdout.
    pub print: bool,
}

impl Default for DemoOptions {
    fn default() -> Self {
        Self {
            bin_dir: exe_dir(),
            work_dir: scratch_root().join(format!("pingrip-demo-{}", std::process::id())),
            gripper: Gripper {
                grid: 4,
                ..Gripper::default()
            },
            time_scale: 0.01,
            print: true,
        }
    }
}

/// How the demo went.
#[derive(Debug, Clone, Default)]
pub struct DemoReport {
    /// (phase, duration), in order.
    pub phases: Vec<(String, Duration)>,
    /// Grasps found.
    pub grasps: usize,
    /// Graph nodes and edges.
    pub graph: (usize, usize),
    /// Plan steps executed.
    pub steps: usize,
    /// Whether the cell stopped cleanly.
    pub clean_stop: bool,
}

/// Writes the demo's cell config; returns (cell config path, data dir).
fn write_cell(opts: &DemoOptions) -> ClientResult<(PathBuf, PathBuf)> {
    let io = |e: std::io::Error| ClientError::Cell(format!("{}: {e}", opts.work_dir.display()));
    std::fs::create_dir_all(&opts.work_dir).map_err(io)?;
    let data = opts.work_dir.join("data");
    let cell_file = opts.work_dir.join("cell.toml");
    let cell = pingrip_deployment::CellFile::of(opts.gripper.clone());
    let cell_text = cell
        .to_toml()
        .map_err(|e| ClientError::Cell(format!("formatting the demo's cell: {e}")))?;
    std::fs::write(&cell_file, cell_text).map_err(io)?;
    let prefix = format!("pgdemo{}_", std::process::id() % 100_000);
    let d = data.display();
    let args = format!("args = [\"--data-dir\", \"{d}\"]");
    let config = format!(
        "cell = \"{}\"\n\n[iceoryx2]\nprefix = \"{prefix}\"\nroot-path = \"{}\"\n\n[supervisor]\nbin-dir = \"{}\"\n\n\
         [[service]]\nname = \"grasp-enum\"\nbinary = \"pingrip-grasp-enum\"\ninstances = 2\n{args}\n\n\
         [[service]]\nname = \"graph-build\"\nbinary = \"pingrip-graph-build\"\n{args}\n\n\
         [[service]]\nname = \"path-search\"\nbinary = \"pingrip-path-search\"\ninstances = 2\nspin-budget-us = 200\n{args}\n\n\
         [[service]]\nname = \"actuator\"\nbinary = \"pingrip-actuator\"\n\
         args = [\"--data-dir\", \"{d}\", \"--time-scale\", \"{}\"]\n",
        cell_file.display(),
        opts.work_dir.join("iox").display(),
        opts.bin_dir.display(),
        opts.time_scale,
    );
    let path = opts.work_dir.join("pingrip.toml");
    std::fs::write(&path, config).map_err(io)?;
    Ok((path, data))
}

/// Breadth-first distances from `from` over a CSR; the farthest reachable node.
pub fn farthest_from(offsets: &[u32], targets: &[u32], from: u32) -> Option<u32> {
    let n = offsets.len().checked_sub(1)?;
    if from as usize >= n {
        return None;
    }
    let mut dist = vec![u32::MAX; n];
    let mut queue = std::collections::VecDeque::from([from]);
    dist[from as usize] = 0;
    let mut best = from;
    while let Some(u) = queue.pop_front() {
        let (lo, hi) = (
            offsets[u as usize] as usize,
            offsets[u as usize + 1] as usize,
        );
        for &v in targets.get(lo..hi).unwrap_or(&[]) {
            if dist[v as usize] == u32::MAX {
                dist[v as usize] = dist[u as usize] + 1;
                if dist[v as usize] > dist[best as usize] {
                    best = v;
                }
                queue.push_back(v);
            }
        }
    }
    Some(best)
}

/// A start and goal with a long plan: of the first `tries` nodes with out-edges, the one
/// whose farthest reachable node is farthest. `(from, to, hops)`.
pub fn pick_endpoints(offsets: &[u32], targets: &[u32], tries: usize) -> Option<(u32, u32, u32)> {
    let n = offsets.len().checked_sub(1)? as u32;
    let mut best: Option<(u32, u32, u32)> = None;
    for from in (0..n)
        .filter(|&u| offsets[u as usize + 1] > offsets[u as usize])
        .take(tries)
    {
        let to = farthest_from(offsets, targets, from)?;
        let hops = hops(offsets, targets, from, to);
        if best.is_none_or(|b| hops > b.2) {
            best = Some((from, to, hops));
        }
    }
    best.or(if n > 0 { Some((0, 0, 0)) } else { None })
}

fn hops(offsets: &[u32], targets: &[u32], from: u32, to: u32) -> u32 {
    let n = offsets.len() - 1;
    let mut dist = vec![u32::MAX; n];
    let mut queue = std::collections::VecDeque::from([from]);
    dist[from as usize] = 0;
    while let Some(u) = queue.pop_front() {
        if u == to {
            return dist[u as usize];
        }
        let (lo, hi) = (
            offsets[u as usize] as usize,
            offsets[u as usize + 1] as usize,
        );
        for &v in targets.get(lo..hi).unwrap_or(&[]) {
            if dist[v as usize] == u32::MAX {
                dist[v as usize] = dist[u as usize] + 1;
                queue.push_back(v);
            }
        }
    }
    0
}

/// Runs the demo (see the module docs).
pub fn demo(opts: &DemoOptions) -> ClientResult<DemoReport> {
    let mut report = DemoReport::default();
    let say = |s: &str| {
        if opts.print {
            println!("{s}");
        }
    };
    let phase = |name: &str, t: Instant, report: &mut DemoReport| {
        let d = t.elapsed();
        if opts.print {
            println!("  {name:<22} {:>9.1} ms", d.as_secs_f64() * 1e3);
        }
        report.phases.push((name.to_string(), d));
    };
    let (config, _data) = write_cell(opts)?;
    let t = Instant::now();
    let mut cell = Cell::start(&CellOptions {
        supervisor: opts.bin_dir.join("pingrip-supervisor"),
        config,
        env: Vec::new(),
        log: Some("warn".into()),
    })?;
    let mut client = Client::connect_with(&cell.iox, ConnectOptions { grasps: false })?;
    wait_running(&client, 6, Duration::from_secs(30))?;
    phase("cell started", t, &mut report);

    say("pingrip demo: tetrahedron");
    let t = Instant::now();
    let spec = JobSpec {
        name: "tetrahedron",
        bytes: TETRAHEDRON,
        format: PartFormat::Obj,
        gripper: &opts.gripper,
    };
    let job = client.submit(&spec, Duration::from_secs(30))?;
    phase("job accepted", t, &mut report);
    let t = Instant::now();
    let result = client.wait_graph(job, Duration::from_secs(60), |_| {})?;
    phase("grasps + graph", t, &mut report);
    report.grasps = result.grasp_count as usize;
    report.graph = (result.nodes.len(), result.targets.len());
    let (from, to, _) = pick_endpoints(&result.offsets, &result.targets, 32).ok_or_else(|| {
        ClientError::BadReply {
            service: "graph-build",
            message: "the graph has no nodes".into(),
        }
    })?;
    // The graph is read in shared memory: release it before the cell goes away.
    drop(result);
    let t = Instant::now();
    let steps = client.plan(job, from, to, false, Duration::from_secs(30))?;
    phase("plan", t, &mut report);
    let t = Instant::now();
    client.execute(job, &steps, Duration::from_secs(60), |_| {})?;
    phase("execute", t, &mut report);
    report.steps = steps.len();
    say(&format!(
        "  {} grasps, graph {} nodes / {} edges, plan {from} -> {to}: {} steps",
        report.grasps, report.graph.0, report.graph.1, report.steps
    ));
    drop(client);
    let t = Instant::now();
    report.clean_stop = cell.stop();
    phase("cell stopped", t, &mut report);
    let _ = std::fs::remove_dir_all(&opts.work_dir);
    Ok(report)
}

/// Waits until the supervisor reports `children` children running.
pub fn wait_running(client: &Client, children: usize, timeout: Duration) -> ClientResult<()> {
    let start = Instant::now();
    loop {
        if let Ok(rows) = client.status(Duration::from_millis(500)) {
            let running = rows
                .iter()
                .filter(|r| r.state == pingrip_wire::ChildState::Running)
                .count();
            if running >= children {
                return Ok(());
            }
        }
        if start.elapsed() > timeout {
            return Err(ClientError::Timeout {
                what: format!("{children} running children"),
                timeout,
            });
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Whether `dir` holds every binary the demo needs.
pub fn binaries_present(dir: &Path) -> bool {
    [
        "pingrip-supervisor",
        "pingrip-grasp-enum",
        "pingrip-graph-build",
        "pingrip-path-search",
        "pingrip-actuator",
    ]
    .iter()
    .all(|b| dir.join(b).is_file())
}
