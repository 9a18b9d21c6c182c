//! Plans and edges of a manipulation graph run in the simulator: where the part ends
//! compared with where the plan says it will be.

use pingrip_geometry::Part;
use pingrip_planner::Gripper;
use pingrip_planner::ManipulationGraph;
use pingrip_planner::NodeTable;
use pingrip_planner::{PlanStep, plan_from_path};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::error::DeviceError;
use crate::execute::{ExecuteError, execute_step};
use crate::sim::{ActuatorError, MotionSettings, Scene, SceneError, SimulatedGripper, Timing};

/// Default distance (mm) within which a simulated pose counts as the planned one: the
/// largest displacement of any vertex between the two poses.
pub const DEFAULT_TOLERANCE_MM: f64 = 0.1;

/// How a simulated step ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// The part ended within tolerance of the planned pose.
    Reached,
    /// The jaw closed, but the part ended elsewhere.
    OtherPose,
    /// A motion jammed (the part could not get out of the way).
    Jammed,
}

impl Outcome {
    /// The name in text and JSON.
    pub fn as_str(self) -> &'static str {
        match self {
            Outcome::Reached => "reached",
            Outcome::OtherPose => "other_pose",
            Outcome::Jammed => "jammed",
        }
    }
}

/// One simulated step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StepRun {
    /// Node left.
    pub from: u32,
    /// Node to reach.
    pub to: u32,
    /// The planned pose after the step (x mm, y mm, θ rad).
    pub planned: [f64; 3],
    /// The simulated pose after the step.
    pub simulated: [f64; 3],
    /// Largest vertex displacement between the two (mm).
    pub error_mm: f64,
    /// How it ended.
    pub outcome: Outcome,
    /// The jam's description, when it jammed.
    pub jam: Option<String>,
}

/// A simulation that could not run at all.
#[derive(Debug, Error)]
pub enum VerifyError {
    /// The node's bottom is not a bottom of the part.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// A node index is not in the graph.
    #[error("node {node} is not in the graph ({count} nodes)")]
    NoNode {
        /// The node.
        node: u32,
        /// Nodes in the graph.
        count: usize,
    },
    /// The simulated device failed other than by a jam.
    #[error(transparent)]
    Execute(ExecuteError),
}

/// The simulated gripper holding the part at node `node`: the part on the node's
/// bottom at its pose, its pins set at their execution heights, the jaw at δ0.
pub fn device_at_node<T: NodeTable + ?Sized>(
    part: &Part,
    graph: &T,
    gripper: &Gripper,
    node: u32,
    timing: Timing,
) -> Result<SimulatedGripper, VerifyError> {
    device_at_node_with(
        part,
        graph,
        gripper,
        node,
        timing,
        MotionSettings::default(),
        ActuatorError::default(),
    )
}

/// [`device_at_node`] with the motion's settings (the plate's friction among them) and
/// the actuators' errors; the node's pins are placed with those errors.
pub fn device_at_node_with<T: NodeTable + ?Sized>(
    part: &Part,
    graph: &T,
    gripper: &Gripper,
    node: u32,
    timing: Timing,
    settings: MotionSettings,
    errors: ActuatorError,
) -> Result<SimulatedGripper, VerifyError> {
    let count = graph.num_nodes();
    if node >= count {
        return Err(VerifyError::NoNode {
            node,
            count: count as usize,
        });
    }
    let n = graph.node_grasp(node);
    let scene = Scene::on_bottom(part, n.bottom as usize)?;
    let [x, y, th] = n.node_pose();
    let (pins, close, _) = n.placement(gripper);
    let pose = [x * gripper.pitch, y * gripper.pitch, th];
    let mut dev = SimulatedGripper::new(scene, gripper, timing, close, pose)
        .with_settings(settings)
        .with_errors(errors);
    dev.place_pins(&pins).map_err(|e| {
        VerifyError::Execute(ExecuteError::Device {
            step: 0,
            phase: "place",
            source: e,
        })
    })?;
    Ok(dev)
}

/// `pose` with its angle moved by whole turns to the branch nearest `theta` (the
/// simulation's angle runs on continuously from the start node's; the plan's is each
/// grasp's own).
pub fn on_branch(pose: [f64; 3], theta: f64) -> [f64; 3] {
    let tau = std::f64::consts::TAU;
    [
        pose[0],
        pose[1],
        pose[2] + tau * ((theta - pose[2]) / tau).round(),
    ]
}

/// Runs `step` (index `index`) on `dev` and compares the part's pose with the plan's.
pub fn run_step(
    dev: &mut SimulatedGripper,
    gripper: &Gripper,
    index: usize,
    step: &PlanStep,
    tolerance_mm: f64,
) -> Result<StepRun, VerifyError> {
    let result = execute_step(dev, gripper, index, step);
    let jam = match result {
        Ok(()) => None,
        Err(e @ ExecuteError::Jam { .. })
        | Err(
            e @ ExecuteError::Device {
                source: DeviceError::Jammed { .. },
                ..
            },
        ) => Some(e.to_string()),
        Err(e) => return Err(VerifyError::Execute(e)),
    };
    let simulated = on_branch(dev.pose(), step.pose_after[2]);
    dev.set_pose(simulated);
    let error_mm = dev.scene().pose_distance(simulated, step.pose_after);
    let outcome = if jam.is_some() {
        Outcome::Jammed
    } else if error_mm <= tolerance_mm {
        Outcome::Reached
    } else {
        Outcome::OtherPose
    };
    Ok(StepRun {
        from: step.from,
        to: step.to,
        planned: step.pose_after,
        simulated,
        error_mm,
        outcome,
        jam,
    })
}

/// Simulates the edge `s → t` from the part held at `s`.
pub fn run_edge(
    part: &Part,
    graph: &ManipulationGraph,
    gripper: &Gripper,
    s: u32,
    t: u32,
    timing: Timing,
    tolerance_mm: f64,
) -> Result<StepRun, VerifyError> {
    let mut dev = device_at_node(part, graph, gripper, s, timing)?;
    let plan = plan_from_path(graph, gripper, vec![s, t]);
    run_step(&mut dev, gripper, 0, &plan.steps[0], tolerance_mm)
}
