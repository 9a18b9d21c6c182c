//! `pingrip-gripper-emulator`: serves the Modbus TCP register map of
//! `pingrip_gripper_modbus::registers` from a simulated gripper holding a part, so the
//! actuator side can run as it would against a motion controller. Listens on loopback
//! unless told otherwise; runs until interrupted.

use std::path::PathBuf;

use anyhow::Context;
use clap::Parser;
use pingrip_geometry::mesh::{LoadOptions, load_part};
use pingrip_gripper::sim::{Scene, SimulatedGripper, Timing, timing::DEFAULT_SETTLE_S};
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
    let gripper = pingrip_deployment::load_gripper(args.cell.as_deref())?;
    let part = load_part(&args.part, &LoadOptions::default())
        .with_context(|| format!("{}", args.part.display()))?;
    let scene = Scene::on_bottom(&part, args.bottom)?;
    let pose = args.pose;
    let sim = SimulatedGripper::new(
        scene,
        &gripper,
        Timing::of(&gripper, DEFAULT_SETTLE_S),
        gripper.jaw_max,
        pose,
    );
    let emu = Emulator::start(&args.listen, sim, gripper.jaw_speed)
        .with_context(|| format!("listen on {}", args.listen))?;
    eprintln!("pingrip-gripper-emulator: serving on {}", emu.addr());
    loop {
        std::thread::park();
    }
}
