//! Starting a bench cell with given supervisor timings, and killing its children.

#[allow(clippy::wildcard_imports)] // the bench's own imports
use super::*;

/// Supervisor timings of a cell.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Timing {
    pub(crate) label: &'static str,
    pub(crate) tick_ms: u64,
    pub(crate) backoff_ms: u64,
    pub(crate) heartbeat_ms: u64,
}

/// `deploy/pingrip.toml`'s values; the backoff is its first-restart delay, kept flat
/// (factor 1) and with `max-restarts` raised so that every kill sees the same policy.
pub(crate) const DEPLOY: Timing = Timing {
    label: "deploy timings (tick 25, backoff 25, heartbeat 200 ms)",
    tick_ms: 25,
    backoff_ms: 25,
    heartbeat_ms: 200,
};
/// The integration tests' cell (`TestDomain::write_cell`).
pub(crate) const FAST: Timing = Timing {
    label: "test-cell timings (tick 20, backoff 20, heartbeat 50 ms)",
    tick_ms: 20,
    backoff_ms: 20,
    heartbeat_ms: 50,
};

/// A cell in its own iceoryx2 domain (the harness's guard cleans up after it).
pub(crate) struct BenchCell {
    pub(crate) cell: Cell,
    _domain: TestDomain,
}

pub(crate) fn start_cell(
    bin: &Path,
    work: &Path,
    timing: Timing,
    path_search: u32,
    tag: &str,
) -> BenchCell {
    let domain = TestDomain::new(tag);
    let data = work.join("data");
    let g = pingrip_test_fixtures::gripper(4);
    let gripper_file = work.join("gripper.toml");
    std::fs::write(
        &gripper_file,
        format!(
            "[gripper]\ngrid = {}\npitch = {:?}\npin-radius = {:?}\nheight-levels = {}\nheight-step = {:?}\n\
             jaw-min = {:?}\njaw-max = {:?}\njaw-speed = {:?}\npin-speed = {:?}\n",
            g.grid, g.pitch, g.pin_radius, g.height_levels, g.height_step, g.jaw_min, g.jaw_max,
            g.jaw_speed, g.pin_speed
        ),
    )
    .expect("write the gripper cell");
    let iox_toml = Path::new(env!("CARGO_MANIFEST_DIR")).join("../deploy/iceoryx2.toml");
    let args = format!("args = [\"--data-dir\", \"{}\"]", data.display());
    let text = format!(
        "[iceoryx2]\nconfig-file = \"{iox}\"\nprefix = \"{prefix}\"\nroot-path = \"{root}\"\n\n\
         [supervisor]\ntick-ms = {tick}\nbin-dir = \"{bin}\"\n\n\
         [defaults]\nrestart = \"on-failure\"\nmax-restarts = 1000\nrestart-window-ms = 60000\n\
         backoff = {{ initial-ms = {b}, max-ms = {b}, factor = 1.0 }}\n\
         term-after-ms = 1500\nstop-timeout-ms = 3000\nheartbeat-period-ms = {hb}\n\
         heartbeat-deadline-ms = 2000\nstartup-timeout-ms = 10000\nspin-budget-us = 0\n\n\
         [[service]]\nname = \"grasp-enum\"\nbinary = \"pingrip-grasp-enum\"\ninstances = 2\n{args}\n\n\
         [[service]]\nname = \"graph-build\"\nbinary = \"pingrip-graph-build\"\ninstances = 1\n\
         startup-timeout-ms = 20000\n{args}\n\n\
         [[service]]\nname = \"path-search\"\nbinary = \"pingrip-path-search\"\n\
         instances = {path_search}\nspin-budget-us = {PATH_SEARCH_SPIN_US}\n{args}\n\n\
         [[service]]\nname = \"actuator\"\nbinary = \"pingrip-actuator\"\nrestart = \"always\"\n\
         args = [\"--data-dir\", \"{data}\", \"--cell\", \"{cell}\", \"--time-scale\", \"0.01\"]\n",
        iox = iox_toml.display(),
        prefix = domain.prefix,
        root = domain.root.display(),
        tick = timing.tick_ms,
        bin = bin.display(),
        b = timing.backoff_ms,
        hb = timing.heartbeat_ms,
        data = data.display(),
        cell = gripper_file.display(),
    );
    let config = domain.dir.join("pingrip.toml");
    std::fs::write(&config, text).expect("write the cell config");
    let cell = Cell::start(&CellOptions {
        supervisor: bin.join("pingrip-supervisor"),
        config,
        env: Vec::new(),
        log: Some(std::env::var("PINGRIP_BENCH_LOG").unwrap_or_else(|_| "warn".into())),
    })
    .expect("start the cell");
    let me = BenchCell {
        cell,
        _domain: domain,
    };
    let children = 2 + 1 + path_search as usize + 1;
    let client = me.client();
    pingrip_client::wait_running(&client, children, Duration::from_secs(60))
        .expect("every child running");
    me
}

impl BenchCell {
    /// A client as the demo connects it: the graph, not the grasp batches.
    pub(crate) fn client(&self) -> Client {
        Client::connect_with(
            &self.cell.iox,
            pingrip_client::ConnectOptions { grasps: false },
        )
        .expect("connect a client")
    }
}
