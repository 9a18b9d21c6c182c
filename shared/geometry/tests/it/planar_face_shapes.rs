//! Planar faces of special shapes: a vertex in the middle of an edge (collinear, dropped
//! from the face polygon), a vertex inside a face (merged away), and a face with a hole
//! (split into convex pieces).

use crate::common::{check_invariants, kind_counts, polygon_area};
use pingrip_geometry::Part;
use pingrip_geometry::mesh::{LoadOptions, MeshFormat, parse_part};

fn parse(name: &str, obj: &str) -> Part {
    parse_part(
        name,
        obj.as_bytes(),
        MeshFormat::Obj,
        &LoadOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

const BOX: &str =
    "v 0 0 0\nv 40 0 0\nv 40 30 0\nv 0 30 0\nv 0 0 20\nv 40 0 20\nv 40 30 20\nv 0 30 20\n";

#[test]
fn a_vertex_in_the_middle_of_an_edge_is_dropped_from_both_faces() {
    // Vertex 9 halves the top front edge 5-6; the top and front faces are pentagons.
    // Fanned from its first corner the top would hold a zero-area triangle (5, 9, 6 are
    // collinear), so another apex is taken.
    let obj = format!(
        "{BOX}v 20 0 20\nf 1 4 3 2\nf 1 2 6 9 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\nf 5 9 6 7 8\n"
    );
    let part = parse("midpoint.obj", &obj);
    check_invariants(&part);
    assert_eq!(part.faces.len(), 6);
    assert!(part.faces.iter().all(|f| f.vertices.len() == 4));
    assert_eq!(part.hull.len(), 6);
    assert_eq!(kind_counts(&part), (6, 0, 0));
}

#[test]
fn a_vertex_inside_a_face_is_merged_away() {
    // The top is four triangles around its centre, vertex 9.
    let obj = format!(
        "{BOX}v 20 15 20\nf 1 4 3 2\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n\
         f 5 6 9\nf 6 7 9\nf 7 8 9\nf 8 5 9\n"
    );
    let part = parse("centre.obj", &obj);
    check_invariants(&part);
    assert_eq!(part.report.triangles_in, 14);
    assert_eq!(part.faces.len(), 6);
    let top = part.faces.iter().find(|f| f.normal.z > 0.5).unwrap();
    assert_eq!(top.vertices, vec![4, 5, 6, 7]);
    assert_eq!(kind_counts(&part), (6, 0, 0));
}

#[test]
fn a_face_with_a_hole_splits_into_convex_pieces_of_the_same_area() {
    // A 40 x 30 x 10 frame around a 20 x 14 hole: top and bottom are rings.
    let outer = [(0.0, 0.0), (40.0, 0.0), (40.0, 30.0), (0.0, 30.0)];
    let inner = [(10.0, 8.0), (30.0, 8.0), (30.0, 22.0), (10.0, 22.0)];
    let mut obj = String::new();
    // Vertices: outer bottom 1-4, inner bottom 5-8, outer top 9-12, inner top 13-16.
    for z in [0.0, 10.0] {
        for (x, y) in outer.iter().chain(&inner) {
            obj += &format!("v {x} {y} {z}\n");
        }
    }
    for i in 0..4 {
        let j = (i + 1) % 4;
        let (ob, ib, ot, it) = (1 + i, 5 + i, 9 + i, 13 + i);
        let (ob2, ib2, ot2, it2) = (1 + j, 5 + j, 9 + j, 13 + j);
        obj += &format!("f {ot} {ot2} {it2} {it}\n"); // top ring
        obj += &format!("f {ob} {ib} {ib2} {ob2}\n"); // bottom ring
        obj += &format!("f {ob} {ob2} {ot2} {ot}\n"); // outer wall
        obj += &format!("f {ib2} {ib} {it} {it2}\n"); // hole wall
    }
    let part = parse("frame.obj", &obj);
    check_invariants(&part);
    assert_eq!(part.report.planar_faces, 10);
    for z in [-1.0, 1.0] {
        let ring: Vec<_> = part.faces.iter().filter(|f| f.normal.z == z).collect();
        assert!(ring.len() >= 4, "a ring needs at least four convex pieces");
        let area: f64 = ring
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
            (area - (1200.0 - 280.0)).abs() < 1e-9,
            "ring pieces cover {area}"
        );
    }
    // The outer walls are faces; top and bottom facets are the outer rectangle, which
    // is not a face but holds edges of the part.
    assert_eq!(part.hull.len(), 6);
    assert_eq!(kind_counts(&part), (4, 2, 0));
}
