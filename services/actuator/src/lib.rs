//! actuator service: owns the (simulated) gripper. Takes a plan on `pingrip/execute`
//! (request `[PlanStep]`, job in the header), validates it against the cell's limits
//! (`pingrip_planner::plan::check_limits`: jaw range, plate, extension range) and
//! executes it step by step: every step takes its actuation time (the planner's model:
//! retract, jaw to δ*′, set, close) multiplied by `time-scale` (1 = real time; tests
//! use a tiny scale). After each step it publishes the gripper state on
//! `pingrip/gripper-state` and streams it back to the requester (seq = step, `LAST` on
//! the last step). A violating plan or malformed request is an error reply.
//!
//! **Restart.** Progress is journalled after every step; a restarted actuator that gets
//! the same plan (job and step hash) again resumes after the last completed step, so no
//! step is executed twice.
#![warn(missing_docs)]

pub mod journal;
mod service;
pub mod sim;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Parser;
use pingrip_planner::Gripper;
use pingrip_runtime::{CommonArgs, RuntimeError, ServiceArgs, ServiceConfig, Shutdown, StopReason};
use serde::Deserialize;

pub use service::Actuator;

/// Configuration of the actuator.
#[derive(Debug, Clone, PartialEq)]
pub struct ActuatorConfig {
    /// Runtime configuration.
    pub service: ServiceConfig,
    /// Journal directory and test hook.
    pub common: CommonArgs,
    /// The cell's gripper (limits and speeds).
    pub cell: Gripper,
    /// Simulated time per second of actuation (1.0: real time).
    pub time_scale: f64,
}

/// A cell file (`deploy/cell.toml` format) failed to load.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {message}")]
pub struct CellError {
    /// The file.
    pub path: PathBuf,
    /// What is wrong (TOML errors name line and key).
    pub message: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
struct CellFile {
    gripper: Gripper,
    #[serde(default)]
    planner: Option<toml::Table>,
}

/// Reads the `[gripper]` of a cell file and validates it.
pub fn load_cell(path: &Path) -> Result<Gripper, CellError> {
    let err = |message: String| CellError {
        path: path.to_path_buf(),
        message,
    };
    let text = std::fs::read_to_string(path).map_err(|e| err(e.to_string()))?;
    let cell: CellFile = toml::from_str(&text).map_err(|e| err(e.to_string()))?;
    let _ = cell.planner;
    cell.gripper.validate().map_err(|e| err(e.to_string()))?;
    Ok(cell.gripper)
}

/// Command line of `pingrip-actuator`.
#[derive(Debug, Parser)]
#[command(
    name = "pingrip-actuator",
    about = "pingrip gripper actuator (simulated)"
)]
pub struct Cli {
    #[command(flatten)]
    service: ServiceArgs,
    #[command(flatten)]
    common: CommonArgs,
    /// Cell file with the gripper's limits (`deploy/cell.toml` format); default: the
    /// default cell.
    #[arg(long, env = "PINGRIP_CELL")]
    cell: Option<PathBuf>,
    /// Simulated time per second of actuation.
    #[arg(long, default_value_t = 1.0)]
    time_scale: f64,
}

/// Runs the service until a stop.
pub fn run(config: &ActuatorConfig, shutdown: &Shutdown) -> Result<StopReason, RuntimeError> {
    pingrip_runtime::run_with::<Actuator, _>(config.clone(), &config.service, shutdown)
}

/// The whole `main` of `pingrip-actuator`.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    pingrip_runtime::init_tracing();
    let cell = match cli.cell.as_deref().map(load_cell).transpose() {
        Ok(c) => c.unwrap_or_default(),
        Err(e) => {
            tracing::error!("{e}");
            return ExitCode::FAILURE;
        }
    };
    let config = ActuatorConfig {
        service: cli.service.into(),
        common: cli.common,
        cell,
        time_scale: cli.time_scale,
    };
    pingrip_runtime::serve(|shutdown| run(&config, shutdown))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_cell_file_loads() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../deploy/cell.toml");
        assert_eq!(load_cell(&path).unwrap(), Gripper::default());
    }
}
