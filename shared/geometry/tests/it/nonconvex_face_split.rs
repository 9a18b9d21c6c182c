//! A non-convex planar face (the L-shaped caps of an L prism) is split into convex
//! pieces whose areas add up to the face's.
//!
//! The bottom cap is one hexagon starting at a corner that does not see the whole L: a
//! plain fan from it once made triangles outside the L (reported as self-touching); such
//! polygons are now ear-clipped.

use crate::common::{check_invariants, kind_counts, polygon_area};
use pingrip_geometry::mesh::{LoadOptions, MeshFormat, parse_part};

/// The L of the caps, counter-clockwise from above: 30 × 10 plus 10 × 15, area 450.
const L: [(f64, f64); 6] = [
    (0.0, 0.0),
    (30.0, 0.0),
    (30.0, 10.0),
    (10.0, 10.0),
    (10.0, 25.0),
    (0.0, 25.0),
];
const L_AREA: f64 = 450.0;

fn l_prism_obj() -> String {
    let mut s = String::from("# L prism, 8 mm high\n");
    for z in [0.0, 8.0] {
        for (x, y) in L {
            s += &format!("v {x} {y} {z}\n");
        }
    }
    // Caps as single hexagons (fan-triangulated on load), bottom reversed to face down.
    s += "f 6 5 4 3 2 1\nf 7 8 9 10 11 12\n";
    for i in 0..6 {
        let j = (i + 1) % 6;
        s += &format!("f {} {} {} {}\n", i + 1, j + 1, j + 7, i + 7);
    }
    s
}

#[test]
fn l_shaped_caps_split_into_convex_pieces_of_the_same_area() {
    let part = parse_part(
        "l_prism.obj",
        l_prism_obj().as_bytes(),
        MeshFormat::Obj,
        &LoadOptions::default(),
    )
    .unwrap();
    check_invariants(&part);
    // Two caps and six sides.
    assert_eq!(part.report.planar_faces, 8);
    for normal_z in [-1.0, 1.0] {
        let pieces: Vec<_> = part
            .faces
            .iter()
            .filter(|f| (f.normal.z - normal_z).abs() < 1e-12)
            .collect();
        assert!(pieces.len() >= 2, "an L needs at least two convex pieces");
        assert!(
            pieces
                .windows(2)
                .all(|w| w[0].planar_face == w[1].planar_face)
        );
        let area: f64 = pieces
            .iter()
            .map(|f| {
                polygon_area(
                    &f.vertices
                        .iter()
                        .map(|&v| part.vertices[v])
                        .collect::<Vec<_>>(),
                )
            })
            .sum();
        assert!(
            (area - L_AREA).abs() < 1e-9,
            "pieces cover {area}, the cap is {L_AREA}"
        );
    }
    assert_eq!(
        part.report.convex_faces,
        6 + part.faces.iter().filter(|f| f.normal.z.abs() > 0.5).count()
    );
    // Hull: four sides are faces; the caps' hull (a pentagon) and the bridge over the
    // inner corner contain edges of the part.
    assert_eq!(part.hull.len(), 7);
    assert_eq!(kind_counts(&part), (4, 3, 0));
}
