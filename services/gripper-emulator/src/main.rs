//! `pingrip-gripper-emulator`: serves the Modbus TCP register map of
//! `pingrip_gripper_modbus::registers` from a simulated gripper holding a part, so the
//! actuator side can run as it would against a motion controller. Listens on loopback
//! unless told otherwise; runs until interrupted. Motions take the cell's speeds and
//! settle time (scaled by `--time-scale`); two test switches drop the link once and
//! raise a device fault.

use std::path::PathBuf;

use anyhow::Context;
use clap::Parser;
use pingrip_geometry::mesh::{LoadOptions, load_part};
use pingrip_gripper::Fault;
use pingrip_gripper::sim::{Scene, SimulatedGripper, Timing};
use pingrip_gripper_modbus::Emulator;

/// The command line.
#[derive(Debug, Parser)]
#[command(
    name = "pingrip-gripper-emulator",
    version,
    about = "Modbus TCP gripper emulator on the simulated gripper"
)]
struct Args {
    /// The part on the plate (mesh file in mm).
    part: PathBuf,
    /// The bottom support it rests on (hull facet index).
    #[arg(long, default_value_t = 0)]
    bottom: usize,
    /// Its pose on the plate: x mm, y mm, θ rad, as `X,Y,THETA`.
    #[arg(long, default_value = "0,0,0", value_parser = parse_pose, allow_hyphen_values = true)]
    pose: [f64; 3],
    /// The cell file (deploy/cell.toml format); default $PINGRIP_CELL, else built in.
    #[arg(long)]
    cell: Option<PathBuf>,
    /// Address to listen on.
    #[arg(long, default_value = "127.0.0.1:1502")]
    listen: String,
    /// Real seconds per second of motion (1: real time, as a controller; 0: motions end
    /// at once).
    #[arg(long, default_value_t = 1.0)]
    time_scale: f64,
    /// Test switch: close the client's connection after N requests, once (the request
    /// is lost with it).
    #[arg(long, value_name = "N")]
    drop_connection_after: Option<usize>,
    /// Test switch: `KIND@N` (KIND `drive`, `jam` or `timeout`): the N-th motion command
    /// fails with that fault raised by the device, latched until a reset.
    #[arg(long, value_name = "KIND@N", value_parser = parse_fault)]
    inject_fault: Option<(Fault, usize)>,
}

/// A `--inject-fault` that is not `KIND@N`.
#[derive(Debug, thiserror::Error)]
enum InjectError {
    /// No `@`.
    #[error("{0:?}: expected KIND@N, e.g. drive@3")]
    Form(String),
    /// An unknown kind.
    #[error("{0:?}: the fault is one of drive, jam, timeout")]
    Kind(String),
    /// N is not a positive count.
    #[error("{value:?}: N must be a motion count from 1 on")]
    Count {
        /// The count given.
        value: String,
    },
}

/// `KIND@N`.
fn parse_fault(s: &str) -> Result<(Fault, usize), InjectError> {
    let (kind, n) = s
        .split_once('@')
        .ok_or_else(|| InjectError::Form(s.to_owned()))?;
    let fault = match kind {
        "drive" => Fault::Drive,
        "jam" => Fault::Jam,
        "timeout" => Fault::Timeout,
        other => return Err(InjectError::Kind(other.to_owned())),
    };
    match n.parse::<usize>() {
        Ok(n) if n > 0 => Ok((fault, n)),
        _ => Err(InjectError::Count {
            value: n.to_owned(),
        }),
    }
}

/// A `--pose` that is not `X,Y,THETA`.
#[derive(Debug, thiserror::Error)]
enum PoseError {
    /// One value is not a number.
    #[error("{value:?}: {source}")]
    Number {
        value: String,
        source: std::num::ParseFloatError,
    },
    /// Not three values.
    #[error("three values X,Y,THETA, not {0}")]
    Count(usize),
}

/// `X,Y,THETA`.
fn parse_pose(s: &str) -> Result<[f64; 3], PoseError> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| {
            x.trim().parse::<f64>().map_err(|source| PoseError::Number {
                value: x.to_owned(),
                source,
            })
        })
        .collect::<Result<_, _>>()?;
    <[f64; 3]>::try_from(v).map_err(|v| PoseError::Count(v.len()))
}

fn main() -> anyhow::Result<()> {
    tracing_subscriber::fmt()
        .with_writer(std::io::stderr)
        .init();
    let args = Args::parse();
    let cell = pingrip_deployment::load_cell(args.cell.as_deref())?;
    let gripper = cell.gripper;
    let part = load_part(&args.part, &LoadOptions::default())
        .with_context(|| format!("{}", args.part.display()))?;
    let scene = Scene::on_bottom(&part, args.bottom)?;
    let pose = args.pose;
    let sim = SimulatedGripper::new(
        scene,
        &gripper,
        Timing {
            time_scale: args.time_scale.max(0.0),
            ..Timing::of(&gripper, cell.actuation.settle_s)
        },
        gripper.jaw_max,
        pose,
    );
    let emu = Emulator::start(&args.listen, sim, gripper.jaw_speed)
        .with_context(|| format!("listen on {}", args.listen))?;
    if let Some(n) = args.drop_connection_after {
        emu.drop_connection_after(n);
    }
    if let Some((fault, n)) = args.inject_fault {
        emu.inject_fault(n, fault);
    }
    eprintln!("pingrip-gripper-emulator: serving on {}", emu.addr());
    loop {
        std::thread::park();
    }
}
