//! The three kinds of bottom support: a hull facet that is a face, one that holds an edge
//! of the part, and one that touches the part only at three vertices.

use std::collections::HashMap;

use crate::common::{check_invariants, kind_counts};
use nalgebra::{Point3, Vector3};
use pingrip_geometry::SupportKind;
use pingrip_geometry::mesh::{LoadOptions, part_from_triangles};
use pingrip_test_fixtures::bundled;

/// An octahedron whose edges and faces are dented inward: every face is fanned around a
/// sunken centre through sunken edge midpoints, so no edge of the part joins two corners.
fn octahedron_with_dented_edges() -> (Vec<Point3<f64>>, Vec<[usize; 3]>) {
    let axes = [
        Vector3::new(20.0, 0.3, -0.2),
        Vector3::new(-0.4, 16.0, 0.1),
        Vector3::new(0.2, -0.1, 12.0),
    ];
    let mut vertices: Vec<Point3<f64>> = Vec::new();
    let mut index: HashMap<[u64; 3], usize> = HashMap::new();
    let mut id = |p: Vector3<f64>| {
        let key = [p.x, p.y, p.z].map(|c| (c + 0.0).to_bits());
        *index.entry(key).or_insert_with(|| {
            vertices.push(Point3::from(p));
            vertices.len() - 1
        })
    };
    let mut triangles = Vec::new();
    for octant in 0..8 {
        let sign = |k: usize| if octant >> k & 1 == 0 { 1.0 } else { -1.0 };
        let (x, y, z) = (axes[0] * sign(0), axes[1] * sign(1), axes[2] * sign(2));
        // Counter-clockwise seen from outside.
        let corners = if sign(0) * sign(1) * sign(2) > 0.0 {
            [x, y, z]
        } else {
            [x, z, y]
        };
        let centre = id((corners[0] + corners[1] + corners[2]) * (0.8 / 3.0));
        let mut ring = Vec::new();
        for k in 0..3 {
            let (a, b) = (corners[k], corners[(k + 1) % 3]);
            ring.push(id(a));
            ring.push(id((a + b) * 0.4));
        }
        for k in 0..6 {
            triangles.push([ring[k], ring[(k + 1) % 6], centre]);
        }
    }
    (vertices, triangles)
}

#[test]
fn dented_edges_leave_only_three_vertex_supports() {
    let (vertices, triangles) = octahedron_with_dented_edges();
    let part = part_from_triangles("dented", vertices, triangles, &LoadOptions::default()).unwrap();
    check_invariants(&part);
    assert_eq!(part.faces.len(), 48);
    assert_eq!(part.hull.len(), 8);
    assert_eq!(kind_counts(&part), (0, 0, 8));
    assert!(part.hull.iter().all(|h| h.vertices.len() == 3));
}

#[test]
fn a_facet_over_a_dent_holding_part_edges_is_edge_vertex() {
    let part = bundled("dented_octahedron.obj");
    let bridging: Vec<_> = part
        .hull
        .iter()
        .filter(|h| h.kind == SupportKind::EdgeVertex)
        .collect();
    assert_eq!(bridging.len(), 2);
    // Both span the rim: their normals point up, away from the bottom apex.
    assert!(bridging.iter().all(|h| h.normal.z > 0.9));
}
