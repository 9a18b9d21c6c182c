//! The ICS picture against the region's own functions: every slice vertex satisfies the
//! three contact constraints at (θ, δ*) and lies on one of them (or on the drawing box),
//! the immobilizing position is in the middle slice, the contact sinusoid's samples lie
//! on it, and δ0 and δ* are marked at their values.

use pingrip_geometry::mesh::{LoadOptions, load_part};
use pingrip_planner::grasp::enumerate::enumerate;
use pingrip_planner::{EnumerateOptions, Gripper, PreparedPart, build_graph};
use pingrip_render::{SLICES, ics_svg};
use svg::node::element::tag::Type;
use svg::parser::Event;

#[test]
fn slices_and_curves_agree_with_the_region() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../deploy/parts/poly10.obj");
    let part = load_part(path.as_ref(), &LoadOptions::default()).expect("bundled part");
    let g = Gripper {
        grid: 4,
        ..Gripper::default()
    };
    let prep = PreparedPart::new(&part, &g);
    let set = enumerate(&prep, &g, &EnumerateOptions::default(), false, None);
    let graph = build_graph(&prep, set, &g, false, Default::default()).expect("graph");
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
