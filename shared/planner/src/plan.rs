//! In-hand manipulation plans: the steps of a path in the manipulation graph, their
//! actuation time, and the check against the cell's limits.
//!
//! Executing an edge s → s′: retract the pins of s, move the jaw to δ*′, set the pins
//! of s′ (absolute heights, most clearance), close to δ′0. The part, in V(δ*′) of s′,
//! is driven to the immobilizing pose of s′ as the jaw closes (Lemma 2).

use crate::graph::ManipulationGraph;
use crate::gripper::Gripper;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// A pin command: absolute grid position and extension (steps).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct PinCommand {
    /// Column.
    pub q: i32,
    /// Row.
    pub r: i32,
    /// Extension in steps (0 = retracted).
    pub h: i32,
}

/// One step of a plan (one regrasp).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanStep {
    /// Node the part leaves.
    pub from: u32,
    /// Node the part reaches.
    pub to: u32,
    /// Pins to retract (absolute positions).
    pub retract: Vec<[i32; 2]>,
    /// Pins to set.
    pub set: [PinCommand; 3],
    /// Jaw separation to open to (δ*′, absolute, mm).
    pub open_to: f64,
    /// Jaw separation to close to (δ′0, absolute, mm).
    pub close_to: f64,
    /// Pose of the part after the step: x, y (mm) and θ (rad), gripper frame.
    pub pose_after: [f64; 3],
    /// Actuation time of the step (s).
    pub seconds: f64,
}

/// A plan: the node path and its steps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// Nodes from start to goal.
    pub nodes: Vec<u32>,
    /// One step per edge.
    pub steps: Vec<PlanStep>,
    /// Sum of the steps' actuation times (s).
    pub seconds: f64,
}

/// A plan step the cell cannot execute.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LimitError {
    /// The jaw would leave the actuator's range.
    #[error(
        "step {step}: jaw separation {jaw:.3} mm is outside the actuator range [{min}, {max}] mm"
    )]
    Jaw {
        /// Step index (0-based).
        step: usize,
        /// The offending separation (mm).
        jaw: f64,
        /// Range minimum (mm).
        min: f64,
        /// Range maximum (mm).
        max: f64,
    },
    /// A pin command is off the plate or beyond the extension range.
    #[error(
        "step {step}: pin ({q}, {r}) at extension {h} is outside the {k}×{k} plate or 0..{levels}"
    )]
    Pin {
        /// Step index.
        step: usize,
        /// Column.
        q: i32,
        /// Row.
        r: i32,
        /// Extension.
        h: i32,
        /// Grid size.
        k: u32,
        /// Height levels.
        levels: u32,
    },
}

/// What a plan (and a simulated gripper placed at the node) needs of one node: its
/// grasp's bottom, pins at the prototype placement, the node's shift, the grasp's closed
/// and open jaw, and the part's pose. Grid units, as in [`Grasp`](crate::Grasp).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeGrasp {
    /// The grasp's bottom support (the part's face on the plate).
    pub bottom: u32,
    /// The three pins (column, row, extension), normalised.
    pub pins: [[i32; 3]; 3],
    /// The node's shift of the prototype (q, r).
    pub shift: [i32; 2],
    /// δ0 with the normalised heights.
    pub delta: f64,
    /// δ* of the grasp's inescapable region.
    pub delta_star: f64,
    /// The part's pose at the prototype placement (x, y, θ).
    pub pose: [f64; 3],
}

impl NodeGrasp {
    /// The part's pose at the node: the prototype's pose moved by the node's shift.
    pub fn node_pose(&self) -> [f64; 3] {
        [
            self.pose[0] + f64::from(self.shift[0]),
            self.pose[1] + f64::from(self.shift[1]),
            self.pose[2],
        ]
    }
}

/// A graph's nodes as plans read them: a [`ManipulationGraph`], or the node and grasp
/// records a service received (path-search and the actuator use those without the graph).
pub trait NodeTable {
    /// The nodes.
    fn num_nodes(&self) -> u32;
    /// Node `n` (`n < num_nodes()`).
    fn node_grasp(&self, n: u32) -> NodeGrasp;
}

impl NodeTable for ManipulationGraph {
    fn num_nodes(&self) -> u32 {
        self.nodes.nodes.len() as u32
    }

    fn node_grasp(&self, n: u32) -> NodeGrasp {
        let node = self.nodes.nodes[n as usize];
        let g = &self.grasps[node.grasp as usize];
        NodeGrasp {
            bottom: g.bottom,
            pins: g.pins.map(|p| [p.q, p.r, p.h]),
            shift: [i32::from(node.sq), i32::from(node.sr)],
            delta: g.delta,
            delta_star: self.regions[node.grasp as usize].delta_star,
            pose: [g.x, g.y, g.theta],
        }
    }
}

/// Absolute pin commands, closed jaw δ0 and open jaw δ* (mm) of a node.
pub fn node_placement<T: NodeTable + ?Sized>(
    graph: &T,
    gripper: &Gripper,
    n: u32,
) -> ([PinCommand; 3], f64, f64) {
    graph.node_grasp(n).placement(gripper)
}

impl NodeGrasp {
    /// [`node_placement`] of the node this record was read for.
    pub fn placement(&self, gripper: &Gripper) -> ([PinCommand; 3], f64, f64) {
        placement(self, gripper)
    }
}

fn placement(g: &NodeGrasp, gripper: &Gripper) -> ([PinCommand; 3], f64, f64) {
    let offset = gripper.height_levels as i32 - 1 - g.pins.iter().map(|p| p[2]).max().unwrap_or(0);
    let pins = g.pins.map(|[q, r, h]| PinCommand {
        q: q + g.shift[0],
        r: r + g.shift[1],
        h: h + offset,
    });
    let lift = offset as f64 * gripper.height_step;
    let close = g.delta * gripper.pitch + lift;
    let open = g.delta_star * gripper.pitch + lift;
    (pins, close, open)
}

/// Actuation time (s) of the edge s → t: retract, jaw to δ*′, set, close.
pub fn step_seconds<T: NodeTable + ?Sized>(graph: &T, gripper: &Gripper, s: u32, t: u32) -> f64 {
    let (ps, close_s, _) = node_placement(graph, gripper, s);
    let (pt, close_t, open_t) = node_placement(graph, gripper, t);
    seconds(gripper, &ps, close_s, &pt, close_t, open_t)
}

fn seconds(
    gripper: &Gripper,
    ps: &[PinCommand; 3],
    close_s: f64,
    pt: &[PinCommand; 3],
    close_t: f64,
    open_t: f64,
) -> f64 {
    let travel = |h: i32| h as f64 * gripper.height_step / gripper.pin_speed;
    let retract = ps.iter().map(|p| travel(p.h)).fold(0.0, f64::max);
    let set = pt.iter().map(|p| travel(p.h)).fold(0.0, f64::max);
    retract + set + ((open_t - close_s).abs() + (open_t - close_t).abs()) / gripper.jaw_speed
}

/// The steps of a node path.
pub fn plan_from_path<T: NodeTable + ?Sized>(graph: &T, gripper: &Gripper, path: Vec<u32>) -> Plan {
    let mut steps = Vec::with_capacity(path.len().saturating_sub(1));
    let mut places = path.iter().map(|&n| {
        let g = graph.node_grasp(n);
        (g, placement(&g, gripper))
    });
    let mut prev = places.next();
    for (w, next) in path.windows(2).zip(places) {
        let (s, t) = (w[0], w[1]);
        let Some((_, (ps, close_s, _))) = prev else {
            break;
        };
        let (g, (pt, close, open)) = next;
        let [x, y, th] = g.node_pose();
        steps.push(PlanStep {
            from: s,
            to: t,
            retract: ps.iter().map(|p| [p.q, p.r]).collect(),
            set: pt,
            open_to: open,
            close_to: close,
            pose_after: [x * gripper.pitch, y * gripper.pitch, th],
            seconds: seconds(gripper, &ps, close_s, &pt, close, open),
        });
        prev = Some(next);
    }
    let seconds = steps.iter().map(|s| s.seconds).sum();
    Plan {
        nodes: path,
        steps,
        seconds,
    }
}

/// Checks every step against the cell: jaw range, plate and extension range.
///
/// ```
/// use pingrip_planner::{Budget, EnumerateOptions, Gripper, LimitError, Objective, PreparedPart};
/// use pingrip_planner::{build_graph, check_limits, enumerate, plan};
/// use pingrip_geometry::mesh::{LoadOptions, load_part};
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../deploy/parts/tetrahedron.obj");
/// let part = load_part(path.as_ref(), &LoadOptions::default()).unwrap();
/// let gripper = Gripper { grid: 4, ..Gripper::default() };
/// let prep = PreparedPart::new(&part, &gripper);
/// let set = enumerate(&prep, &gripper, &EnumerateOptions::default());
/// let graph = build_graph(&prep, set, &gripper, Budget::UNLIMITED).unwrap();
/// let (from, to) = graph.edges.edges().next().unwrap();
/// let p = plan(&graph, &gripper, from, to, Objective::FewestRegrasps).unwrap();
/// assert!(check_limits(&p, &gripper).is_ok());
/// // A cell whose jaw cannot open that far refuses the plan.
/// let narrow = Gripper { jaw_max: p.steps[0].open_to - 1.0, ..gripper };
/// assert!(matches!(check_limits(&p, &narrow), Err(LimitError::Jaw { .. })));
/// ```
pub fn check_limits(plan: &Plan, gripper: &Gripper) -> Result<(), LimitError> {
    for (i, s) in plan.steps.iter().enumerate() {
        for jaw in [s.open_to, s.close_to] {
            if jaw < gripper.jaw_min - 1e-9 || jaw > gripper.jaw_max + 1e-9 {
                return Err(LimitError::Jaw {
                    step: i,
                    jaw,
                    min: gripper.jaw_min,
                    max: gripper.jaw_max,
                });
            }
        }
        for p in &s.set {
            let k = gripper.grid as i32;
            if p.q < 0
                || p.r < 0
                || p.q >= k
                || p.r >= k
                || p.h < 0
                || p.h >= gripper.height_levels as i32
            {
                return Err(LimitError::Pin {
                    step: i,
                    q: p.q,
                    r: p.r,
                    h: p.h,
                    k: gripper.grid,
                    levels: gripper.height_levels,
                });
            }
        }
    }
    Ok(())
}
