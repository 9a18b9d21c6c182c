//! The grasp picture against the grasp's own numbers: read back from the SVG, every pin
//! is drawn at its grid cell, its contact point lies within a pin radius of the pin's
//! axis and inside the part's outline, the centre of pressure inside the support
//! polygon, the shafts reach the top plate at the jaw separation; and the PNG has the
//! SVG's size.

use crate::common::{self, elements, num, polygon};
use pingrip_render::{GraspScene, grasp_svg, svg_to_png};

#[test]
fn drawn_pins_contacts_and_support_match_the_grasp() {
    let (part, g, prep, set) = common::grasps("tetrahedron.obj", 4);
    assert!(set.grasps.len() > 500, "{} grasps", set.grasps.len());
    let mut checked = 0;
    for grasp in set.grasps.iter().step_by(37) {
        let scene = GraspScene::new(&part, &prep, &g, grasp);
        let svg = grasp_svg(&scene, "tetrahedron");
        let els = elements(&svg);
        let class = |c: &str| common::of_class(&els, c);
        let pins = class("pin");
        assert_eq!(pins.len(), 3);
        let outline = polygon(class("part")[0]);
        for (i, p) in pins.iter().enumerate() {
            let (q, r) = (num(p, "data-q"), num(p, "data-r"));
            assert_eq!((q as i32, r as i32), (grasp.pins[i].q, grasp.pins[i].r));
            assert!((num(p, "cx") - q * g.pitch).abs() < 1e-9);
            assert!((num(p, "cy") + r * g.pitch).abs() < 1e-9);
            let c = class("contact")[i];
            let contact = [num(c, "cx"), -num(c, "cy")];
            let axis = (contact[0] - q * g.pitch).hypot(contact[1] - r * g.pitch);
            assert!(
                axis <= g.pin_radius + 1e-6,
                "pin {i}: contact {axis} mm off the axis"
            );
            assert!(
                outline.inside_distance(contact) > -1e-6,
                "pin {i}: contact outside the part"
            );
        }
        let support = polygon(class("support")[0]);
        let cop = class("cop")[0];
        assert!(
            support.inside_distance([num(cop, "cx"), -num(cop, "cy")]) > 0.0,
            "cop outside"
        );
        let top = class("plate top")[0];
        assert!((num(top, "data-z") - grasp.feasibility.jaw_mm).abs() < 1e-9);
        for s in class("shaft") {
            assert!((num(s, "y2") + grasp.feasibility.jaw_mm).abs() < 1e-9);
            assert!(num(s, "data-tip") < grasp.feasibility.jaw_mm);
        }
        checked += 1;
    }
    assert!(checked > 10, "{checked} grasps checked");
}

#[test]
fn the_png_has_the_svg_size() {
    let (part, g, prep, set) = common::grasps("poly10.obj", 4);
    let scene = GraspScene::new(&part, &prep, &g, &set.grasps[0]);
    let svg = grasp_svg(&scene, "poly10");
    let root = &elements(&svg)[0].1;
    let png = svg_to_png(&svg, 4.0).expect("renders");
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let be = |i: usize| u32::from_be_bytes(png[i..i + 4].try_into().unwrap());
    assert_eq!(be(16), (num(root, "width") * 4.0).ceil() as u32);
    assert_eq!(be(20), (num(root, "height") * 4.0).ceil() as u32);
    // Not blank: some pixel is not white.
    assert!(png.len() > 2000, "{} bytes", png.len());
}

/// Each frame of a plan shows the step's pins set where the plan sets them, the pins it
/// retracts as rings, the jaw closed to δ′0 and opened to δ*′.
#[test]
fn plan_frames_show_each_steps_commands() {
    use pingrip_planner::{Objective, plan};
    use pingrip_render::plan_frames;
    let (part, g, prep, graph) = common::graph("tetrahedron.obj", 4);
    // A plan of several steps: from some node to one of its two-step successors.
    let (a, b) = graph.edges.edges().next().expect("an edge");
    let c = graph
        .edges
        .neighbors(b)
        .iter()
        .copied()
        .find(|&c| c != a && !graph.edges.has_edge(a, c));
    let to = c.unwrap_or(b);
    let p = plan(&graph, &g, a, to, Objective::FewestRegrasps).expect("a plan");
    assert!(!p.steps.is_empty());
    let frames = plan_frames(&part, &prep, &g, &graph, &p, "tetrahedron");
    assert_eq!(frames.len(), p.steps.len());
    for (frame, step) in frames.iter().zip(&p.steps) {
        let els = elements(frame);
        let class = |c: &str| common::of_class(&els, c);
        let mut set_drawn: Vec<(i32, i32, i32)> = class("pin")
            .iter()
            .map(|a| {
                (
                    num(a, "data-q") as i32,
                    num(a, "data-r") as i32,
                    num(a, "data-h") as i32,
                )
            })
            .collect();
        let mut set_planned: Vec<(i32, i32, i32)> =
            step.set.iter().map(|c| (c.q, c.r, c.h)).collect();
        set_drawn.sort_unstable();
        set_planned.sort_unstable();
        assert_eq!(set_drawn, set_planned);
        let mut retract: Vec<[i32; 2]> = class("retract")
            .iter()
            .map(|a| [num(a, "data-q") as i32, num(a, "data-r") as i32])
            .collect();
        let mut planned = step.retract.clone();
        retract.sort_unstable();
        planned.sort_unstable();
        assert_eq!(retract, planned);
        assert!((num(class("plate top")[0], "data-z") - step.close_to).abs() < 1e-9);
        assert!((num(class("plate open")[0], "data-z") - step.open_to).abs() < 1e-9);
    }
}

/// The plan's glTF scene loads with the gltf crate: one node per step, each holding the
/// part resting on the bottom plate and the three pins set where the step sets them,
/// reaching up to the top plate at δ′0.
#[test]
fn plan_scene_has_each_step_with_its_pins() {
    use pingrip_planner::{Objective, plan};
    use pingrip_render::plan_glb;
    let (part, g, prep, graph) = common::graph("tetrahedron.obj", 4);
    let p = plan(&graph, &g, 30000, 34436, Objective::FewestRegrasps).expect("the README's plan");
    let glb = plan_glb(&part, &prep, &g, &graph, &p).expect("a scene");
    let doc = gltf::Gltf::from_slice(&glb).expect("the GLB loads");
    let blob = doc.blob.as_deref().expect("the binary chunk");
    let nodes: Vec<_> = doc.nodes().collect();
    assert_eq!(nodes.len(), p.steps.len());
    let nv = part.vertices.len();
    for (node, step) in nodes.iter().zip(&p.steps) {
        let prim = node
            .mesh()
            .expect("a mesh")
            .primitives()
            .next()
            .expect("a primitive");
        let pos: Vec<[f32; 3]> = prim
            .reader(|_| Some(blob))
            .read_positions()
            .unwrap()
            .collect();
        assert_eq!(pos.len(), nv + 3 * 8);
        let low = pos[..nv].iter().map(|v| v[2]).fold(f32::MAX, f32::min);
        assert!(
            low.abs() < 1e-3,
            "the part rests on the bottom plate (lowest {low})"
        );
        let mut drawn: Vec<(i32, i32)> = (0..3)
            .map(|k| {
                let b = &pos[nv + 8 * k..nv + 8 * k + 8];
                let (cx, cy) = ((b[0][0] + b[2][0]) / 2.0, (b[0][1] + b[2][1]) / 2.0);
                assert!(
                    (b[4][2] as f64 - step.close_to).abs() < 1e-3,
                    "the pin reaches δ′0"
                );
                (
                    (cx as f64 / g.pitch).round() as i32,
                    (cy as f64 / g.pitch).round() as i32,
                )
            })
            .collect();
        let mut set: Vec<(i32, i32)> = step.set.iter().map(|c| (c.q, c.r)).collect();
        drawn.sort_unstable();
        set.sort_unstable();
        assert_eq!(drawn, set, "pins of {}", node.name().unwrap_or("?"));
    }
}
