//! The ICS picture against the region's own functions: every slice vertex satisfies the
//! three contact constraints at (θ, δ*) and lies on one of them (or on the drawing box),
//! the immobilizing position is in the middle slice, the contact sinusoid's samples lie
//! on it, and δ0 and δ* are marked at their values.

use crate::common;
use pingrip_render::{SLICES, ics_svg};
use svg::node::element::tag::Type;
use svg::parser::Event;

#[test]
fn slices_and_curves_agree_with_the_region() {
    let (_, g, _, graph) = common::graph("poly10.obj", 4);
    let mut checked = 0;
    for (grasp, ics) in graph.grasps.iter().zip(&graph.regions).step_by(29) {
        if ics.delta_star <= ics.delta0 {
            continue;
        }
        let svg = ics_svg(ics, grasp.x, grasp.y, g.pitch, "poly10");
        let mut slices = 0;
        for e in svg::read(&svg).expect("parses") {
            let Event::Tag(tag, Type::Empty | Type::Start, a) = e else {
                continue;
            };
            let class = a.get("class").map(|v| v.to_string()).unwrap_or_default();
            match (tag, class.as_str()) {
                ("polygon", "slice") => {
                    slices += 1;
                    let theta: f64 = a["data-theta"].to_string().parse().unwrap();
                    for p in a["points"].to_string().split_whitespace() {
                        let (x, y) = p.split_once(',').unwrap();
                        let (x, y) = (
                            x.parse::<f64>().unwrap() / g.pitch,
                            -y.parse::<f64>().unwrap() / g.pitch,
                        );
                        let c = ics.contacts(x, y, theta, ics.delta_star);
                        assert!(
                            c.iter().all(|&v| v > -1e-5),
                            "vertex ({x}, {y}) outside: {c:?}"
                        );
                        let on_box = (x - grasp.x).abs() > 1.999 || (y - grasp.y).abs() > 1.999;
                        assert!(
                            on_box || c.iter().any(|v| v.abs() < 1e-5),
                            "vertex inside: {c:?}"
                        );
                    }
                }
                ("polyline", "contact-sinusoid") => {
                    for s in a["data-samples"].to_string().split_whitespace() {
                        let (t, d) = s.split_once(',').unwrap();
                        let v = ics.sinusoid.value(t.parse().unwrap(), d.parse().unwrap());
                        assert!(v.abs() < 1e-6, "sample {s} off the sinusoid by {v}");
                    }
                }
                ("line", "delta-star") => {
                    let d: f64 = a["data-delta"].to_string().parse().unwrap();
                    assert!((d - ics.delta_star * g.pitch).abs() < 1e-9);
                }
                ("circle", "delta0") => {
                    let d: f64 = a["data-delta"].to_string().parse().unwrap();
                    assert!((d - ics.delta0 * g.pitch).abs() < 1e-9);
                }
                _ => {}
            }
        }
        assert_eq!(slices, SLICES);
        // The middle slice is θ0's: the immobilizing position is in it.
        let mid = pingrip_render::slice(ics, ics.theta0, ics.delta_star, [grasp.x, grasp.y], 2.0);
        assert!(
            mid.inside_distance([grasp.x, grasp.y]) > -1e-7,
            "immobilizing position outside"
        );
        checked += 1;
    }
    assert!(checked > 20, "{checked} regions checked");
}

/// The glTF surface loads with the gltf crate as one triangle mesh, and every ring
/// vertex lies on the boundary of its slice: inside T(δ*, θ) and on one contact line (or
/// on the drawing box).
#[test]
fn the_gltf_surface_loads_and_lies_on_the_slices() {
    use pingrip_render::{RING, ics_glb};
    let (_, g, _, graph) = common::graph("poly10.obj", 4);
    let mut checked = 0;
    for (grasp, ics) in graph.grasps.iter().zip(&graph.regions).step_by(41) {
        if ics.delta_star <= ics.delta0 {
            continue;
        }
        let glb = ics_glb(ics, grasp.x, grasp.y, g.pitch).expect("a surface");
        let doc = gltf::Gltf::from_slice(&glb).expect("the GLB loads");
        assert_eq!(doc.meshes().count(), 1);
        let mesh = doc.meshes().next().unwrap();
        let prim = mesh.primitives().next().expect("a primitive");
        assert_eq!(prim.mode(), gltf::mesh::Mode::Triangles);
        let blob = doc.blob.as_deref().expect("the binary chunk");
        let reader = prim.reader(|_| Some(blob));
        let pos: Vec<[f32; 3]> = reader.read_positions().expect("positions").collect();
        let idx: Vec<u32> = reader.read_indices().expect("indices").into_u32().collect();
        assert_eq!(idx.len() % 3, 0);
        assert!(idx.iter().all(|&i| (i as usize) < pos.len()));
        let rings = (pos.len() - 2) / RING;
        assert_eq!(
            pos.len(),
            rings * RING + 2,
            "rings of RING points and two cap centres"
        );
        for v in &pos[..rings * RING] {
            let (x, y) = (f64::from(v[0]) / g.pitch, f64::from(v[1]) / g.pitch);
            let theta = ics.theta0 + f64::from(v[2]) / g.pitch;
            let c = ics.contacts(x, y, theta, ics.delta_star);
            assert!(
                c.iter().all(|&v| v > -1e-4),
                "({x}, {y}, {theta}) outside: {c:?}"
            );
            let on_box = (x - grasp.x).abs() > 1.999 || (y - grasp.y).abs() > 1.999;
            assert!(
                on_box || c.iter().any(|v| v.abs() < 1e-4),
                "inside the slice: {c:?}"
            );
        }
        checked += 1;
    }
    assert!(checked > 10, "{checked} surfaces checked");
}
