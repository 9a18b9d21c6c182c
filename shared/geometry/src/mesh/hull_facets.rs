//! Hull facets, the possible bottom supports: coplanar hull triangles merged into facet
//! polygons and classified as face, edge-and-vertex or three-vertex contacts.

use std::collections::HashMap;

use nalgebra::{Point2, Vector3};

use super::convex_split::rotate_to_min;
use super::hull::convex_hull;
use super::plane::{Frame, Plane, area_vector, turn};
use super::support_kind::SupportClassifier;
use super::topology::{Adjacency, edge};
use super::tri_mesh::TriMesh;
use crate::part::{Face, HullFacet};

/// The visibility threshold of the hull construction, as a fraction of the load's length
/// tolerance (1e-12 of the diagonal by default: rounding level).
const HULL_EPS_FRACTION: f64 = 1e-6;

/// The facets of the convex hull of the mesh vertices, sorted by smallest vertex index,
/// then normal.
pub(crate) fn hull_facets(
    mesh: &TriMesh,
    adjacency: &Adjacency,
    region_of: &[usize],
    faces: &[Face],
) -> Vec<HullFacet> {
    let tol = &mesh.tol;
    // The hull itself is built at rounding level, so that it stays convex; triangles
    // within the load's tolerance of one plane are merged below.
    let hull = convex_hull(&mesh.vertices, tol.length * HULL_EPS_FRACTION);
    let classifier = SupportClassifier::new(mesh, adjacency, region_of, faces);
    let mut facets: Vec<HullFacet> = coplanar_groups(mesh, &hull)
        .into_iter()
        .map(|members| {
            let normal = members
                .iter()
                .map(|&i| area_vector(&mesh.vertices, hull[i]))
                .sum::<Vector3<f64>>()
                .normalize();
            // The supporting plane: through the outermost corner.
            let offset = members
                .iter()
                .flat_map(|&i| hull[i])
                .map(|v| normal.dot(&mesh.vertices[v].coords))
                .fold(f64::NEG_INFINITY, f64::max);
            let plane = Plane { normal, offset };
            // The corners of the merged hull triangles, and every other vertex near the plane.
            // (Ascending: the vertices near the plane, with the corners added after the
            // scan rather than looked up for every vertex.)
            let mut on_plane: Vec<usize> = (0..mesh.vertices.len())
                .filter(|&v| plane.distance(&mesh.vertices[v]).abs() <= tol.length)
                .chain(members.iter().flat_map(|&i| hull[i]))
                .collect();
            on_plane.sort_unstable();
            on_plane.dedup();
            let vertices = rotate_to_min(planar_hull(mesh, &normal, &on_plane));
            let kind = classifier.kind(&vertices, &normal, &on_plane);
            HullFacet {
                vertices,
                normal,
                kind,
            }
        })
        .collect();
    facets.sort_by(|f, g| {
        let key = |h: &HullFacet| h.vertices.iter().copied().min();
        key(f)
            .cmp(&key(g))
            .then(f.normal.x.total_cmp(&g.normal.x))
            .then(f.normal.y.total_cmp(&g.normal.y))
            .then(f.normal.z.total_cmp(&g.normal.z))
    });
    facets
}

/// Hull triangles grouped by coplanarity: each group grown from its first triangle over
/// shared edges while the neighbours lie in the first triangle's plane.
fn coplanar_groups(mesh: &TriMesh, hull: &[[usize; 3]]) -> Vec<Vec<usize>> {
    let by_edge: HashMap<(usize, usize), usize> = hull
        .iter()
        .enumerate()
        .flat_map(|(i, &t)| (0..3).map(move |k| (edge(t, k), i)))
        .collect();
    let unit = |t: [usize; 3]| area_vector(&mesh.vertices, t).normalize();
    let mut grouped = vec![false; hull.len()];
    let mut groups = Vec::new();
    for seed in 0..hull.len() {
        if grouped[seed] {
            continue;
        }
        let plane = Plane::through(unit(hull[seed]), &mesh.vertices[hull[seed][0]]);
        grouped[seed] = true;
        let mut members = vec![seed];
        let mut stack = vec![seed];
        while let Some(i) = stack.pop() {
            for k in 0..3 {
                let (a, b) = edge(hull[i], k);
                let Some(&j) = by_edge.get(&(b, a)) else {
                    continue;
                };
                let corners = hull[j].map(|v| mesh.vertices[v]);
                if !grouped[j] && plane.holds(&mesh.tol, &unit(hull[j]), &corners) {
                    grouped[j] = true;
                    members.push(j);
                    stack.push(j);
                }
            }
        }
        groups.push(members);
    }
    groups
}

/// The convex hull of vertices `on_plane` in the plane with unit `normal`, as a loop
/// counter-clockwise seen from the side `normal` points to, without collinear vertices.
fn planar_hull(mesh: &TriMesh, normal: &Vector3<f64>, on_plane: &[usize]) -> Vec<usize> {
    let frame = Frame::new(normal);
    let mut pts: Vec<(Point2<f64>, usize)> = on_plane
        .iter()
        .map(|&v| (frame.project(&mesh.vertices[v]), v))
        .collect();
    pts.sort_by(|(p, i), (q, j)| p.x.total_cmp(&q.x).then(p.y.total_cmp(&q.y)).then(i.cmp(j)));
    let eps = mesh.tol.length;
    let half = |points: &mut dyn Iterator<Item = &(Point2<f64>, usize)>| {
        let mut chain: Vec<(Point2<f64>, usize)> = Vec::new();
        for &(p, v) in points {
            while let [.., a, b] = chain[..] {
                if turn(&a.0, &b.0, &p) > eps {
                    break;
                }
                chain.pop();
            }
            chain.push((p, v));
        }
        chain.pop();
        chain
    };
    let mut lp = half(&mut pts.iter());
    lp.extend(half(&mut pts.iter().rev()));
    lp.into_iter().map(|(_, v)| v).collect()
}
