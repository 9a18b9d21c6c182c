//! `pingrip render`: pictures to check grasps by.

use std::path::PathBuf;

use clap::{Args, Subcommand};

use crate::enumeration_args::EnumerationArgs;
use crate::graph_args::GraphSourceArgs;
use crate::node_spec::NodeSpec;

/// What to draw.
#[derive(Debug, Subcommand)]
pub enum RenderWhat {
    /// One grasp: a top view of the plate (grid, the three pins with their extensions,
    /// the part's outline at its pose, the contact points, the support polygon and the
    /// centre of pressure) beside a side view (both plates, the pins at their lengths,
    /// the part). SVG, and PNG with --png (the PNG leaves the text labels out).
    Grasp(RenderGraspArgs),
    /// A manipulation plan: one frame per step (the pins set and the part at its pose
    /// after the step, over the pins retracted and the part's outline before, dashed;
    /// the jaw closed, and opened to δ*′ dashed), as step-N.svg (and step-N.png with
    /// --png) in --out-dir, plan.svg playing them in turn (1.5 s each) and plan.glb, a
    /// 3-D scene (binary glTF) with the part and pins of each step.
    Plan(RenderPlanArgs),
    /// The maximal inescapable region of one grasp: slices T(δ*, θ) across the range of
    /// orientations in the (x, y) plane, and the (θ, δ) plane with the contact sinusoid,
    /// the critical sinusoids, δ0 and δ*. Same flags as `render grasp`.
    Ics(RenderGraspArgs),
}

/// `pingrip render plan`.
#[derive(Debug, Args)]
pub struct RenderPlanArgs {
    /// The part, the cell, the mode and the artifact.
    #[command(flatten)]
    pub source: GraphSourceArgs,
    /// The start node.
    #[arg(long, value_name = "NODE")]
    pub from: NodeSpec,
    /// The goal node.
    #[arg(long, value_name = "NODE")]
    pub to: NodeSpec,
    /// Minimise the actuation time (Dijkstra) instead of the number of regrasps.
    #[arg(long)]
    pub fastest: bool,
    /// The directory of the frames (created if missing).
    #[arg(long, value_name = "DIR", default_value = "plan-frames")]
    pub out_dir: PathBuf,
    /// Also write a PNG of each frame.
    #[arg(long)]
    pub png: bool,
    /// Pixels per millimetre of the PNGs.
    #[arg(long, value_name = "N", default_value_t = 8.0)]
    pub px_per_mm: f32,
}

/// `pingrip render grasp`.
#[derive(Debug, Args)]
pub struct RenderGraspArgs {
    /// The part, the cell, the limits and the mode.
    #[command(flatten)]
    pub input: EnumerationArgs,
    /// The grasp: its `id` in `pingrip grasps --json`.
    #[arg(long, value_name = "ID")]
    pub grasp: usize,
    /// The SVG to write; default `<part>-grasp-<ID>.svg` in the working directory.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Also write a PNG of the picture to FILE.
    #[arg(long, value_name = "FILE")]
    pub png: Option<PathBuf>,
    /// Pixels per millimetre of the PNG.
    #[arg(long, value_name = "N", default_value_t = 8.0)]
    pub px_per_mm: f32,
    /// `render ics` only: also write the region as a 3-D surface in (x, y, θ), binary
    /// glTF (x, y in mm; height θ − θ0 in radians times the pitch).
    #[arg(long, value_name = "FILE.glb")]
    pub glb: Option<PathBuf>,
}

/// `pingrip report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// The part, the cell, the limits and the mode.
    #[command(flatten)]
    pub input: EnumerationArgs,
    /// The page to write.
    #[arg(long, value_name = "FILE.html")]
    pub out: PathBuf,
}
