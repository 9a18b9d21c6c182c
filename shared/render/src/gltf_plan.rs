//! A manipulation plan as a 3-D scene (binary glTF): for each step, the part at its pose
//! after the step and the three pins set for it (square prisms of the pin's width, from
//! the tip up to the top plate at δ′0), one node per step named `step N`. Coordinates are
//! the plate's (x, y in mm, pin (q, r) at (q·pitch, r·pitch)) and the height above the
//! bottom plate (mm).

use crate::glb::GlbBuilder;
use crate::png::RenderError;
use nalgebra::Vector3;
use pingrip_geometry::Part;
use pingrip_planner::ManipulationGraph;
use pingrip_planner::Plan;
use pingrip_planner::{Gripper, PreparedPart};

/// The part's triangles at the pose of graph node `n`, and its pins, as one mesh.
pub fn node_mesh(
    part: &Part,
    prep: &PreparedPart,
    gripper: &Gripper,
    graph: &ManipulationGraph,
    n: u32,
    jaw_mm: f64,
) -> (Vec<[f32; 3]>, Vec<u32>) {
    let node = graph.nodes.nodes[n as usize];
    let grasp = &graph.grasps[node.grasp as usize];
    let bottom = &prep.bottoms[grasp.bottom as usize];
    let pitch = gripper.pitch;
    let (s, c) = grasp.theta.sin_cos();
    let (x, y) = (grasp.x + f64::from(node.sq), grasp.y + f64::from(node.sr));
    let place = |p: Vector3<f64>| {
        [
            ((c * p.x - s * p.y + x) * pitch) as f32,
            ((s * p.x + c * p.y + y) * pitch) as f32,
            (p.z * pitch) as f32,
        ]
    };
    let mut verts: Vec<[f32; 3]> = part
        .vertices
        .iter()
        .map(|v| place(bottom.frame.to_object(v)))
        .collect();
    let mut tris: Vec<u32> = part
        .triangles
        .iter()
        .flat_map(|t| t.map(|v| v as u32))
        .collect();
    let r = gripper.pin_radius as f32;
    for p in &grasp.pins {
        let (px, py) = (
            ((f64::from(p.q) + f64::from(node.sq)) * pitch) as f32,
            ((f64::from(p.r) + f64::from(node.sr)) * pitch) as f32,
        );
        let (z0, z1) = ((p.centre[2] * pitch) as f32, jaw_mm as f32);
        let base = verts.len() as u32;
        for z in [z0, z1] {
            verts.extend([
                [px - r, py - r, z],
                [px + r, py - r, z],
                [px + r, py + r, z],
                [px - r, py + r, z],
            ]);
        }
        for k in 0..4u32 {
            let (a, b) = (k, (k + 1) % 4);
            tris.extend([
                base + a,
                base + b,
                base + 4 + b,
                base + a,
                base + 4 + b,
                base + 4 + a,
            ]);
        }
        tris.extend([base, base + 2, base + 1, base, base + 3, base + 2]);
        tris.extend([base + 4, base + 5, base + 6, base + 4, base + 6, base + 7]);
    }
    (verts, tris)
}

/// The scene of `plan`: one node per step, at the grasp the step reaches.
pub fn plan_glb(
    part: &Part,
    prep: &PreparedPart,
    gripper: &Gripper,
    graph: &ManipulationGraph,
    plan: &Plan,
) -> Result<Vec<u8>, RenderError> {
    let mut glb = GlbBuilder::default();
    for (i, step) in plan.steps.iter().enumerate() {
        let (v, t) = node_mesh(part, prep, gripper, graph, step.to, step.close_to);
        glb.mesh(&format!("step {}", i + 1), &v, &t);
    }
    glb.finish()
}
