//! Shared helpers: a seeded generator, the brute-force pin–part check, and the
//! tetrahedron's graph on a 4×4 plate.

use std::sync::OnceLock;

use nalgebra::Vector3;
use pingrip_geometry::distance3::segment_triangle_distance;
use pingrip_gripper::sim::{Config, PinArray, Scene, Timing};
use pingrip_planner::{
    Budget, EnumerateOptions, Gripper, ManipulationGraph, build_graph, enumerate,
};

/// The planner's seeded generator (SplitMix64), so failures reproduce.
pub use pingrip_planner::ics::sample::SplitMix64 as Rng;

/// The pin's axis (tip centre to top plate) in the scene frame at `pose`.
fn axis(
    scene: &Scene,
    pins: &PinArray,
    config: &Config,
    pose: [f64; 3],
    i: usize,
) -> [Vector3<f64>; 2] {
    let (q, r) = pins.cell(i);
    let (x, y) = (f64::from(q) * pins.pitch, f64::from(r) * pins.pitch);
    [
        scene.to_scene(pose, &Vector3::new(x, y, config.jaw - config.ext[i])),
        scene.to_scene(pose, &Vector3::new(x, y, config.jaw)),
    ]
}

/// Winding number of the closed triangle mesh around `p` (solid angles, van Oosterom
/// and Strackee): about 1 inside, 0 outside.
fn winding(scene: &Scene, p: &Vector3<f64>) -> f64 {
    let mut total = 0.0;
    for t in &scene.triangles {
        let [a, b, c] = t.map(|i| scene.vertices[i] - p);
        let (la, lb, lc) = (a.norm(), b.norm(), c.norm());
        let num = a.dot(&b.cross(&c));
        let den = la * lb * lc + a.dot(&b) * lc + b.dot(&c) * la + c.dot(&a) * lb;
        total += 2.0 * num.atan2(den);
    }
    total / (4.0 * std::f64::consts::PI)
}

/// The deepest penetration of any pin into the part (mm; ≤ 0 when clear), from the
/// mesh triangles and the geometry crate's segment–triangle distance, with a pin whose
/// tip is inside the solid counted as penetrating by its radius at least.
pub fn brute_depth(scene: &Scene, pins: &PinArray, config: &Config, pose: [f64; 3]) -> f64 {
    let mut depth = f64::NEG_INFINITY;
    for i in 0..config.ext.len() {
        let [tip, head] = axis(scene, pins, config, pose, i);
        let d = scene
            .triangles
            .iter()
            .map(|t| segment_triangle_distance(&tip, &head, &t.map(|k| scene.vertices[k])))
            .fold(f64::INFINITY, f64::min);
        let mut pen = pins.radius - d;
        if winding(scene, &tip) > 0.5 {
            pen = pen.max(pins.radius + d);
        }
        depth = depth.max(pen);
    }
    depth
}

/// A part, its gripper and its manipulation graph.
pub struct Fixture {
    pub part: pingrip_geometry::Part,
    pub gripper: Gripper,
    pub graph: ManipulationGraph,
}

/// The tetrahedron on a 4×4 plate, built once.
pub fn tetra() -> &'static Fixture {
    static F: OnceLock<Fixture> = OnceLock::new();
    F.get_or_init(|| {
        let part = pingrip_test_fixtures::bundled("tetrahedron.obj");
        let (gripper, prep) = pingrip_test_fixtures::prepared("tetrahedron.obj", 4);
        let set = enumerate(&prep, &gripper, &EnumerateOptions::default());
        let graph = build_graph(&prep, set, &gripper, Budget::UNLIMITED).unwrap();
        assert!(
            graph.edges.num_edges() > 20,
            "the fixture graph needs edges"
        );
        Fixture {
            part,
            gripper,
            graph,
        }
    })
}

/// Gripper speeds with a short settle.
pub fn timing(g: &Gripper) -> Timing {
    Timing::of(g, 0.05)
}
