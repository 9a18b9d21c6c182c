//! One picture per step of a manipulation plan: the grasp the step reaches (pins set,
//! the part at its pose after, the jaw closed to δ′0) over the grasp it leaves (its
//! pins, retracted, as rings; the part's outline before, dashed) and the jaw opened to
//! δ*′ (dashed plate).

use crate::scene::GraspScene;
use crate::svg_grasp::{grasp_document, plate, polygon_points};
use pingrip_geometry::Part;
use pingrip_planner::ManipulationGraph;
use pingrip_planner::Plan;
use pingrip_planner::{Gripper, PreparedPart};
use svg::node::element::{Circle, Group, Polygon};

/// The scene of graph node `n`.
pub fn node_scene(
    part: &Part,
    prep: &PreparedPart,
    gripper: &Gripper,
    graph: &ManipulationGraph,
    n: u32,
) -> GraspScene {
    let node = graph.nodes.nodes[n as usize];
    GraspScene::new(part, prep, gripper, &graph.grasps[node.grasp as usize])
        .shifted(node.sq, node.sr)
}

/// The SVG frames of `plan` on `graph`, one per step, titled `title`.
pub fn plan_frames(
    part: &Part,
    prep: &PreparedPart,
    gripper: &Gripper,
    graph: &ManipulationGraph,
    plan: &Plan,
    title: &str,
) -> Vec<String> {
    plan.steps
        .iter()
        .enumerate()
        .map(|(i, step)| {
            let before = node_scene(part, prep, gripper, graph, step.from);
            let after = node_scene(part, prep, gripper, graph, step.to);
            let name = format!(
                "{title}: step {} of {}, node {} → {}",
                i + 1,
                plan.steps.len(),
                step.from,
                step.to
            );
            let (doc, side) = grasp_document(&after, &name, step.open_to);
            let mut was = Group::new().set("id", "before").add(
                Polygon::new()
                    .set("class", "part-before")
                    .set("points", polygon_points(&before.outline))
                    .set("fill", "none")
                    .set("stroke", "#555")
                    .set("stroke-width", 0.3)
                    .set("stroke-dasharray", "1.5 1"),
            );
            for q in &step.retract {
                was = was.add(
                    Circle::new()
                        .set("class", "retract")
                        .set("data-q", q[0])
                        .set("data-r", q[1])
                        .set("cx", f64::from(q[0]) * gripper.pitch)
                        .set("cy", -f64::from(q[1]) * gripper.pitch)
                        .set("r", gripper.pin_radius * 1.6)
                        .set("fill", "none")
                        .set("stroke", "#c62828")
                        .set("stroke-width", 0.3),
                );
            }
            was = was.add(
                plate("plate open", side, step.open_to)
                    .set("fill", "none")
                    .set("stroke", "#777")
                    .set("stroke-width", 0.3)
                    .set("stroke-dasharray", "1.5 1"),
            );
            doc.add(was).to_string()
        })
        .collect()
}
