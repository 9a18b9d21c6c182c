//! actuator service: owns the gripper. Takes a plan on `pingrip/execute`
//! (request `[PlanStep]`, job in the header), validates it against the cell's limits
//! (`pingrip_planner::check_limits`: jaw range, plate, extension range) and
//! against the job's graph from the job store (every step an edge, with the edge's pins
//! and jaw separations), and executes it step by step through the
//! `pingrip_gripper::GripperDevice` interface (`device`): open to δ*′, retract, set,
//! close to δ′0 and confirm the jaw got there; a jam or a fault the device raises stops
//! the plan with an error reply and the part stays held.
//!
//! **Devices** (`--device`, [`DeviceSpec`]). `sim` (the default): a simulated gripper
//! in-process holding the job's part, built for each plan at its first node; its
//! motions take their simulated time multiplied by `time-scale` (1 = real time; tests
//! use a tiny scale), the cell file's settle time included. `modbus://HOST:PORT`: a
//! motion controller over Modbus TCP (`pingrip_gripper_modbus::ModbusGripper`), in real
//! time. On either, each step runs on a thread of its own, so the loop keeps
//! heartbeating and answering while the gripper moves; before a plan's
//! first step the actuator brings it to the plan's first grasp unless it already holds
//! that grasp (`pingrip_gripper::acquire`), and the part's pose comes from the device
//! where it reports one, else from the plan.
//!
//! **One plan at a time.** A plan sent while another runs is refused (`Busy`). The
//! emergency stop and the resume are requests on `pingrip/execute` of kind
//! `EmergencyStop` and `Resume` without steps: the stop halts the motion under way
//! within a control period (a controller through its stop register, the simulated
//! gripper through its stop flag), which ends the running plan, and refuses plans until
//! the resume; a stopped plan sent again after it continues from the journal.
//!
//! After each step it publishes the gripper state on
//! `pingrip/gripper-state` and streams it back to the requester (seq = step, `LAST` on
//! the last step). A violating plan or malformed request is an error reply.
//!
//! **Restart.** Progress is journalled after every step; a restarted actuator that gets
//! the same plan (job and step hash) again resumes after the last completed step, so no
//! step is executed twice.
#![warn(missing_docs)]

mod backend;
pub mod device;
pub mod graphs;
pub mod journal;
mod service;
pub mod sim;

use std::path::Path;
use std::process::ExitCode;

use pingrip_deployment::{ActuationSection, CellError, CellFile};
use pingrip_planner::Gripper;
use pingrip_runtime::{CommonArgs, RuntimeError, ServiceConfig, Shutdown, StopReason};

pub use backend::{DeviceSpec, DeviceSpecError};
pub use service::Actuator;

/// Configuration of the actuator (its command line). [`Default`]: the defaults below.
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct ActuatorConfig {
    /// Journal directory and test hook.
    #[command(flatten)]
    pub common: CommonArgs,
    /// The gripper's limits and speeds and the actuators' settle time: `--cell FILE`
    /// (`deploy/cell.toml` format), read and checked at once. None: the cell file named
    /// by $PINGRIP_CELL (the supervisor sets it to the deployment's `cell`), else the
    /// built-in cell, read at start.
    #[arg(long = "cell", value_name = "FILE", value_parser = cell_file)]
    pub cell: Option<CellFile>,
    /// The gripper driven: `sim` (the simulated gripper in this process) or
    /// `modbus://HOST:PORT` (a motion controller over Modbus TCP).
    #[arg(long, value_name = "DEVICE", default_value = "sim")]
    pub device: DeviceSpec,
    /// Simulated time per second of actuation (1.0: real time); the simulated gripper
    /// only (a controller runs in real time).
    #[arg(long, default_value_t = 1.0)]
    pub time_scale: f64,
}

fn cell_file(path: &str) -> Result<CellFile, CellError> {
    pingrip_deployment::load_cell(Some(Path::new(path)))
}

impl Default for ActuatorConfig {
    fn default() -> Self {
        pingrip_runtime::defaults()
    }
}

impl ActuatorConfig {
    /// The cell the actuator runs on: `cell`, else the cell file of $PINGRIP_CELL, else
    /// the built-in cell.
    pub fn cell(&self) -> Result<CellFile, CellError> {
        match &self.cell {
            Some(c) => Ok(c.clone()),
            None => pingrip_deployment::load_cell(None),
        }
    }

    /// The cell's gripper (see [`ActuatorConfig::cell`]).
    pub fn gripper(&self) -> Result<Gripper, CellError> {
        self.cell().map(|c| c.gripper)
    }

    /// The cell's actuation section: the settle time (see [`ActuatorConfig::cell`]).
    pub fn actuation(&self) -> Result<ActuationSection, CellError> {
        self.cell().map(|c| c.actuation)
    }
}

/// Runs the service until a stop.
pub fn run(
    service: &ServiceConfig,
    config: ActuatorConfig,
    shutdown: &Shutdown,
) -> Result<StopReason, RuntimeError> {
    pingrip_runtime::run::<Actuator>(service, config, shutdown)
}

/// The whole `main` of `pingrip-actuator`.
pub fn main() -> ExitCode {
    pingrip_runtime::service_main::<Actuator>(
        "pingrip-actuator",
        "pingrip gripper actuator (simulated gripper or Modbus TCP controller)",
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    use clap::{Args, FromArgMatches};

    fn parse(args: &[&str]) -> Result<ActuatorConfig, clap::Error> {
        let cmd = ActuatorConfig::augment_args(clap::Command::new("pingrip-actuator"));
        cmd.try_get_matches_from(["pingrip-actuator"].iter().chain(args))
            .and_then(|m| ActuatorConfig::from_arg_matches(&m))
    }

    #[test]
    fn the_deployed_cell_file_is_the_default_gripper() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../deploy/cell.toml");
        let cfg = parse(&["--cell", path.to_str().unwrap()]).unwrap();
        assert_eq!(cfg.gripper().unwrap(), Gripper::default());
        assert_eq!(
            cfg.actuation().unwrap().settle_s,
            pingrip_deployment::DEFAULT_SETTLE_S
        );
        assert_eq!(cfg.device, DeviceSpec::Simulated);
    }

    #[test]
    fn the_device_option_names_the_simulator_or_a_modbus_controller() {
        let cfg = parse(&["--device", "modbus://127.0.0.1:1502"]).unwrap();
        assert_eq!(
            cfg.device,
            DeviceSpec::Modbus("127.0.0.1:1502".parse().unwrap())
        );
        assert_eq!(
            parse(&["--device", "sim"]).unwrap().device,
            DeviceSpec::Simulated
        );
        let e = parse(&["--device", "modbus://nowhere"])
            .unwrap_err()
            .to_string();
        assert!(e.contains("modbus://nowhere"), "{e}");
        let e = parse(&["--device", "can://1"]).unwrap_err().to_string();
        assert!(e.contains("sim") && e.contains("modbus://"), "{e}");
    }

    #[test]
    fn the_actuator_runs_on_the_cell_file_it_is_given() {
        let dir =
            std::env::temp_dir().join(format!("pingrip-actuator-cell-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("cell.toml");
        let text = pingrip_deployment::EMBEDDED_CELL
            .replace("jaw-max = 120.0", "jaw-max = 55.0")
            .replace("jaw-speed = 20.0", "jaw-speed = 7.5")
            .replace("settle-s = 0.05", "settle-s = 0.25");
        std::fs::write(&path, text).unwrap();
        let cfg = parse(&["--cell", path.to_str().unwrap()]).unwrap();
        let g = cfg.gripper().unwrap();
        assert_eq!((g.jaw_max, g.jaw_speed), (55.0, 7.5));
        assert_eq!(cfg.actuation().unwrap().settle_s, 0.25);
        std::fs::write(&path, "[gripper]\ngrid = 8\n").unwrap();
        let e = parse(&["--cell", path.to_str().unwrap()])
            .unwrap_err()
            .to_string();
        assert!(e.contains("cell.toml"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
