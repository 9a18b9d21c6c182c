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

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use pingrip_planner::Gripper;
use pingrip_runtime::{CommonArgs, RuntimeError, ServiceArgs, ServiceConfig, Shutdown, StopReason};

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
    /// Cell file with the gripper's limits and speeds (`deploy/cell.toml` format);
    /// default: $PINGRIP_CELL (the supervisor sets it to the deployment's cell), else
    /// the built-in cell.
    #[arg(long)]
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
    let cell = match pingrip_deployment::load_gripper(cli.cell.as_deref()) {
        Ok(g) => g,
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
    fn the_deployed_cell_file_loads() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../deploy/cell.toml");
        let g = pingrip_deployment::load_gripper(Some(&path)).unwrap();
        assert_eq!(g, Gripper::default());
    }
}
