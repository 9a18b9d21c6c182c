//! For the `pipeline_*` and `faults_*` tests: a whole cell (real service binaries
//! under the fixture supervisor) in an isolated domain, the test hook, services run
//! in-process, and the in-process planner reference every result is compared with.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;
use std::time::Duration;

use crate::harness::{DEADLINE, TestDomain, poll_until, status};
use pingrip_client::{Cell, CellOptions, Client, JobResult, JobSpec, pick_endpoints};
use pingrip_geometry::mesh::{LoadOptions, MeshFormat, parse_part};
use pingrip_grasp_enum::GraspEnumConfig;
use pingrip_planner::Budget;
use pingrip_planner::ManipulationGraph;
use pingrip_planner::enumerate;
use pingrip_planner::search::{TreeCache, dijkstra_path};
use pingrip_planner::{EnumerateOptions, Gripper, PreparedPart, Pruning};
use pingrip_runtime::{RuntimeError, ServiceConfig, Shutdown, StopReason};
use pingrip_test_fixtures::gripper;
use pingrip_wire::pipeline::Grasp;
use pingrip_wire::{ChildStatus, GraphNode, PartFormat, PlanStep};

/// The directory holding `pingrip-supervisor`'s stand-in (`fixture-supervisor`) and,
/// after [`service_bin_dir`], the four service binaries: the profile directory of the
/// running test (`target/debug/` for `target/debug/deps/it-…`). `CARGO_BIN_EXE_*` is
/// not set when a library compiles, so the path comes from the test executable.
fn target_profile_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("the test executable's path");
    let dir = exe
        .parent()
        .and_then(Path::parent)
        .expect("the test executable is in <target>/<profile>/deps/");
    assert!(
        dir.join("fixture-supervisor").is_file(),
        "fixture-supervisor not found in {}: run this from the tests of pingrip-tests",
        dir.display()
    );
    dir.to_path_buf()
}

/// Builds the service binaries, `pingrip-supervisor` (for the demo), the gripper
/// emulator and the `pingrip` command (once per test
/// process; a no-op when up to date) next
/// to the fixture supervisor, which resolves bare binary names in its own directory.
/// Cargo builds only this crate's binaries for its tests, so the services are built
/// here with the same cargo, profile and target directory.
pub fn service_bin_dir() -> PathBuf {
    static BUILT: OnceLock<PathBuf> = OnceLock::new();
    BUILT
        .get_or_init(|| {
            let dir = target_profile_dir();
            let profile = dir
                .file_name()
                .and_then(|n| n.to_str())
                .unwrap_or("debug")
                .to_string();
            let target = dir.parent().expect("target dir").to_path_buf();
            let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
            let mut cmd = Command::new(cargo);
            cmd.current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
                .args(["build", "--quiet", "--bins", "--target-dir"])
                .arg(&target);
            for p in [
                "pingrip-grasp-enum",
                "pingrip-graph-build",
                "pingrip-path-search",
                "pingrip-actuator",
                "pingrip-supervisor",
                "pingrip-gripper-emulator",
                "pingrip-cli",
            ] {
                cmd.args(["-p", p]);
            }
            match profile.as_str() {
                "debug" => {}
                "release" => {
                    cmd.arg("--release");
                }
                other => {
                    cmd.args(["--profile", other]);
                }
            }
            let status = cmd
                .status()
                .expect("run cargo build for the service binaries");
            assert!(status.success(), "building the service binaries failed");
            dir
        })
        .clone()
}

/// The configuration of instance `instance` of `count` of service `name` run in-process
/// on `domain`, with the test cells' 50 ms heartbeat.
pub fn in_process_service(
    domain: &TestDomain,
    name: &str,
    instance: u32,
    count: u32,
) -> ServiceConfig {
    let mut c = ServiceConfig::new(name);
    c.instance = instance;
    c.instance_count = count;
    c.iceoryx = domain.settings();
    c.heartbeat_period = Duration::from_millis(50);
    c
}

/// A service run in a test thread by its library `run(config, shutdown)`.
pub type ServiceThread = std::thread::JoinHandle<Result<StopReason, RuntimeError>>;

/// Two grasp-enum instances on `data` in threads, each configuration adjusted by `tweak`.
pub fn spawn_grasp_enums(
    domain: &TestDomain,
    data: &Path,
    shutdown: &Shutdown,
    tweak: impl Fn(&mut GraspEnumConfig),
) -> Vec<ServiceThread> {
    (0..2)
        .map(|i| {
            let service = in_process_service(domain, "grasp-enum", i, 2);
            let mut cfg = GraspEnumConfig::with_data_dir(data);
            tweak(&mut cfg);
            let s = shutdown.clone();
            std::thread::spawn(move || pingrip_grasp_enum::run(&service, cfg, &s))
        })
        .collect()
}

/// Requests the stop and checks that every service thread stopped on that request.
pub fn stop_all(shutdown: &Shutdown, threads: Vec<ServiceThread>) {
    shutdown.request();
    for t in threads {
        let r = t.join().expect("service thread");
        assert!(matches!(r, Ok(StopReason::Requested)), "{r:?}");
    }
}

/// What the cell runs.
#[derive(Debug, Clone)]
pub struct CellSpec {
    /// grasp-enum instances.
    pub grasp_enum: u32,
    /// path-search replicas.
    pub path_search: u32,
    /// grasp-enum `--max-part-bytes`.
    pub max_part_bytes: usize,
    /// grasp-enum `--batch-size`.
    pub batch_size: usize,
    /// The deployment's `[jobs]` table, keys only (e.g. `max-grasps = 500`); empty:
    /// the defaults.
    pub jobs: String,
    /// More keys of grasp-enum's `[[service]]` (e.g. `memory-max-mib = 1024`).
    pub grasp_enum_keys: String,
    /// More arguments of grasp-enum, as TOML array items (e.g.
    /// `"--admission-sample-ms", "0"`).
    pub grasp_enum_args: String,
    /// The actuator's `--time-scale` (real seconds per simulated second).
    pub actuator_time_scale: f64,
    /// More arguments of the actuator, as TOML array items (e.g.
    /// `"--device", "modbus://127.0.0.1:1502"`); empty: the simulated gripper.
    pub actuator_args: String,
}

impl Default for CellSpec {
    fn default() -> Self {
        Self {
            grasp_enum: 2,
            path_search: 2,
            max_part_bytes: 1 << 20,
            batch_size: 64,
            jobs: String::new(),
            grasp_enum_keys: String::new(),
            grasp_enum_args: String::new(),
            actuator_time_scale: 0.001,
            actuator_args: String::new(),
        }
    }
}

/// A running cell in its own domain. Drop order: the cell (stop ladder), then the
/// domain (kills leftovers, removes shm and files).
#[derive(Debug)]
pub struct TestCell {
    /// The cell (its supervisor process).
    pub cell: Cell,
    /// The cell's iceoryx2 domain.
    pub domain: TestDomain,
    /// Test hook directory.
    pub hooks: PathBuf,
    /// Job store.
    pub data: PathBuf,
    /// Number of children.
    pub children: usize,
    /// The deployment file.
    pub config: PathBuf,
}

impl TestCell {
    /// Starts the cell and waits until every child heartbeats.
    pub fn start(tag: &str, spec: &CellSpec) -> Self {
        service_bin_dir();
        let domain = TestDomain::new(tag);
        let data = domain.dir.join("data");
        let hooks = domain.dir.join("hooks");
        std::fs::create_dir_all(&hooks).expect("hook dir");
        let g = gripper(4);
        let cell_file = domain.dir.join("gripper.toml");
        std::fs::write(
            &cell_file,
            format!(
                "[gripper]\ngrid = {}\npitch = {:?}\npin-radius = {:?}\nheight-levels = {}\nheight-step = {:?}\n\
                 jaw-min = {:?}\njaw-max = {:?}\njaw-speed = {:?}\npin-speed = {:?}\n",
                g.grid, g.pitch, g.pin_radius, g.height_levels, g.height_step, g.jaw_min, g.jaw_max, g.jaw_speed, g.pin_speed
            ),
        )
        .expect("write the gripper cell");
        let common = format!(
            "\"--data-dir\", \"{}\", \"--test-hook-dir\", \"{}\"",
            data.display(),
            hooks.display()
        );
        let more = |args: &str| {
            if args.is_empty() {
                String::new()
            } else {
                format!(", {args}")
            }
        };
        let (actuator_args, grasp_enum_args) =
            (more(&spec.actuator_args), more(&spec.grasp_enum_args));
        let services = vec![
            // Not a service: the `[jobs]` table, which must come before the services.
            format!("[jobs]\n{}\n", spec.jobs),
            format!(
                "[[service]]\nname = \"grasp-enum\"\nbinary = \"pingrip-grasp-enum\"\ninstances = {}\n\
                 args = [{common}, \"--batch-size\", \"{}\", \"--max-part-bytes\", \"{}\"{grasp_enum_args}]\n{}\n",
                spec.grasp_enum, spec.batch_size, spec.max_part_bytes, spec.grasp_enum_keys
            ),
            format!(
                "[[service]]\nname = \"graph-build\"\nbinary = \"pingrip-graph-build\"\nargs = [{common}]\n"
            ),
            format!(
                "[[service]]\nname = \"path-search\"\nbinary = \"pingrip-path-search\"\ninstances = {}\n\
                 spin-budget-us = 200\nargs = [{common}]\n",
                spec.path_search
            ),
            format!(
                "[[service]]\nname = \"actuator\"\nbinary = \"pingrip-actuator\"\n\
                 args = [{common}, \"--cell\", \"{}\", \"--time-scale\", \"{}\"{actuator_args}]\n",
                cell_file.display(),
                spec.actuator_time_scale
            ),
        ];
        let config = domain.write_cell("", &services);
        let cell = Self::start_supervisor(&config);
        let children = (spec.grasp_enum + spec.path_search + 2) as usize;
        let me = Self {
            cell,
            domain,
            hooks,
            data,
            children,
            config,
        };
        me.wait_running();
        me
    }

    fn start_supervisor(config: &Path) -> Cell {
        let log = std::env::var("PINGRIP_TEST_LOG").unwrap_or_else(|_| "warn".into());
        Cell::start(&CellOptions {
            supervisor: service_bin_dir().join("fixture-supervisor"),
            config: config.to_path_buf(),
            env: Vec::new(),
            log: Some(log),
        })
        .expect("start the cell")
    }

    /// Stops the cell by its ladder and starts it again on the same store, as an
    /// operator's Ctrl-C and `pingrip up` would; waits until every child runs.
    pub fn restart(&mut self) {
        assert!(self.cell.stop(), "the cell stopped cleanly");
        self.cell = Self::start_supervisor(&self.config);
        self.wait_running();
    }

    /// The cell file (the gripper) the actuator runs on.
    pub fn gripper_file(&self) -> PathBuf {
        self.domain.dir.join("gripper.toml")
    }

    /// The job store.
    pub fn store(&self) -> pingrip_store::JobStore {
        pingrip_store::JobStore::open(&self.data).expect("the cell's job store")
    }

    /// A client of this cell.
    pub fn client(&self) -> Client {
        Client::connect(&self.domain.config).expect("connect a client")
    }

    /// A client that receives graphs but not grasp batches (as the demo and the CLI).
    pub fn client_without_grasps(&self) -> Client {
        Client::connect_with(
            &self.domain.config,
            pingrip_client::ConnectOptions { grasps: false },
        )
        .expect("connect a client")
    }

    /// The supervisor's table.
    pub fn status(&self) -> Vec<ChildStatus> {
        poll_until(DEADLINE, "a status answer", || status(&self.domain.config))
    }

    /// Waits until every child is `Running`.
    pub fn wait_running(&self) {
        poll_until(DEADLINE, "every child running", || {
            let rows = status(&self.domain.config)?;
            (rows.len() == self.children
                && rows
                    .iter()
                    .all(|r| r.state == pingrip_wire::ChildState::Running))
            .then_some(())
        });
    }

    /// Arms the test hook: the next instance of `service` reaching `point` stalls.
    pub fn arm(&self, service: &str, point: &str) {
        std::fs::write(self.hooks.join(format!("{service}.{point}")), b"").expect("arm the hook");
    }

    /// Waits until an instance of `service` stalled at the hook; returns (instance, pid).
    pub fn wait_stalled(hooks: &Path, service: &str) -> (u32, u32) {
        poll_until(
            DEADLINE,
            &format!("{service} stalled at the test hook"),
            || {
                for e in std::fs::read_dir(hooks).ok()?.flatten() {
                    let name = e.file_name().to_string_lossy().into_owned();
                    let Some(rest) = name.strip_prefix(&format!("{service}-")) else {
                        continue;
                    };
                    let Some(inst) = rest.strip_suffix(".stalled") else {
                        continue;
                    };
                    let pid = std::fs::read_to_string(e.path())
                        .ok()?
                        .trim()
                        .parse()
                        .ok()?;
                    return Some((inst.parse().ok()?, pid));
                }
                None
            },
        )
    }
}

/// SIGKILLs `pid`.
pub fn sigkill(pid: u32) {
    // SAFETY: kill(2) on a single pid; no memory involved.
    #[allow(unsafe_code, reason = "kill(2) needs libc")]
    unsafe {
        libc::kill(pid as i32, libc::SIGKILL);
    }
}

/// The in-process planner's answer for a part: every grasp (wire image) and the graph.
#[derive(Debug)]
pub struct Reference {
    /// The gripper planned with.
    pub gripper: Gripper,
    /// The feasible grasps, as they travel on the wire.
    pub grasps: Vec<Grasp>,
    /// Every grasp found, feasible or not.
    pub found: u64,
    /// The infeasible grasps by reason (the order of `ShardDone`'s counts).
    pub infeasible: [u64; 3],
    /// The graph of the feasible grasps.
    pub graph: ManipulationGraph,
}

/// Enumerates (unsharded) and builds the graph in-process.
pub fn reference(name: &str, bytes: &[u8], gripper: &Gripper) -> Reference {
    let part =
        parse_part(name, bytes, MeshFormat::Obj, &LoadOptions::default()).expect("parse the part");
    let prep = PreparedPart::new(&part, gripper);
    let opts = EnumerateOptions {
        pruning: Pruning::ProjectionShell,
        shard: None,
        ..EnumerateOptions::default()
    };
    let set = enumerate(&prep, gripper, &opts);
    let grasps: Vec<Grasp> = set
        .grasps
        .iter()
        .filter(|g| g.feasible())
        .copied()
        .collect();
    let mut infeasible = [0u64; 3];
    for g in &set.grasps {
        if let Some(i) = pingrip_wire::pipeline::infeasible_slot(&g.feasibility.reason) {
            infeasible[i] += 1;
        }
    }
    let found = set.grasps.len() as u64;
    let graph = pingrip_planner::build_graph(&prep, set, gripper, Budget::UNLIMITED)
        .expect("build the graph");
    Reference {
        gripper: gripper.clone(),
        grasps,
        found,
        infeasible,
        graph,
    }
}

impl Reference {
    /// The reference plan in wire form.
    pub fn plan(&self, from: u32, to: u32, fastest: bool) -> Vec<PlanStep> {
        let g = &self.graph;
        let path = if fastest {
            dijkstra_path(&g.edges, from, to, |a, b| {
                pingrip_planner::step_seconds(g, &self.gripper, a, b)
            })
            .map(|(_, p)| p)
        } else {
            TreeCache::new(&g.edges, 16).path(from, to)
        }
        .expect("a reference path");
        pingrip_planner::plan_from_path(g, &self.gripper, path)
            .steps
            .iter()
            .map(|s| pingrip_wire_convert::steps::to_wire(s).expect("wire step"))
            .collect()
    }

    /// The graph's nodes in wire form.
    pub fn nodes(&self) -> Vec<GraphNode> {
        self.graph
            .nodes
            .nodes
            .iter()
            .map(|n| GraphNode {
                grasp_id: n.grasp,
                shift_q: i32::from(n.sq),
                shift_r: i32::from(n.sr),
                reserved: 0,
            })
            .collect()
    }

    /// A start and goal with a long plan (see `pingrip_client::pick_endpoints`).
    pub fn endpoints(&self) -> (u32, u32) {
        let (o, t) = self.graph.edges.as_parts();
        let (from, to, hops) = pick_endpoints(o, t, 32).expect("a non-empty graph");
        eprintln!("plan endpoints {from} -> {to} ({hops} hops)");
        (from, to)
    }

    /// Asserts that a pipeline result is exactly this reference.
    pub fn assert_matches(&self, r: &JobResult) {
        assert!(r.grasps_complete, "every grasp batch arrived");
        assert_eq!(r.grasps.len(), self.grasps.len(), "grasp count");
        assert_eq!(
            r.grasp_count,
            self.grasps.len() as u64,
            "grasp count the shards reported"
        );
        assert!(
            r.grasps == self.grasps,
            "grasp records differ from the in-process planner's feasible grasps"
        );
        assert_eq!(
            (r.grasps_found, r.infeasible),
            (self.found, self.infeasible),
            "the shards' summary: every grasp found, the infeasible ones by reason"
        );
        let (o, t) = self.graph.edges.as_parts();
        assert_eq!(r.offsets, o, "CSR offsets");
        assert_eq!(r.targets, t, "CSR targets");
        assert_eq!(r.nodes, self.nodes(), "graph nodes");
    }
}

/// The job of an OBJ part's `bytes` named `name` on `gripper`.
pub fn obj_job<'a>(name: &'a str, bytes: &'a [u8], gripper: &'a Gripper) -> JobSpec<'a> {
    JobSpec {
        name,
        bytes,
        format: PartFormat::Obj,
        gripper,
    }
}

/// Submits a bundled part and waits for its graph.
pub fn run_job(client: &mut Client, name: &str, bytes: &[u8], gripper: &Gripper) -> JobResult {
    let job = client
        .submit(&obj_job(name, bytes, gripper), DEADLINE)
        .expect("submit the job");
    client
        .wait_graph(job, DEADLINE, |p| {
            eprintln!(
                "  job {job:x}: {:?} shard {} {}/{} at {:?}",
                p.phase, p.shard, p.count, p.total, p.elapsed
            )
        })
        .expect("the graph")
}

/// Deadline for one request.
pub const REQUEST: Duration = Duration::from_secs(30);
