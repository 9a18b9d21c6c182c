//! Hull facets, the possible bottom supports: coplanar hull triangles merged into facet
//! polygons and classified as face, edge-and-vertex or three-vertex contacts.

use std::collections::{HashMap, HashSet};

use nalgebra::{Point2, Vector3};

use super::convex_split::rotate_to_min;
use super::hull::convex_hull;
use super::plane::{Frame, Plane, area_vector, turn};
use super::topology::{Adjacency, edge};
use super::tri_mesh::TriMesh;
use crate::part::{Face, HullFacet, SupportKind};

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
    let by_edge: HashMap<(usize, usize), usize> = hull
        .iter()
        .enumerate()
        .flat_map(|(i, &t)| (0..3).map(move |k| (edge(t, k), i)))
        .collect();
    let unit = |t: [usize; 3]| area_vector(&mesh.vertices, t).normalize();

    // A planar region that is one convex face, by its vertex set.
    let mut pieces_of_region: HashMap<usize, Vec<&Face>> = HashMap::new();
    for face in faces {
        pieces_of_region
            .entry(face.planar_face)
            .or_default()
            .push(face);
    }
    let single_faces: HashMap<Vec<usize>, Vector3<f64>> = pieces_of_region
        .values()
        .filter(|pieces| pieces.len() == 1)
        .map(|pieces| (sorted(&pieces[0].vertices), pieces[0].normal))
        .collect();
    // Edges between two planar regions (not diagonals inside one).
    let region_edges: Vec<(usize, usize)> = mesh
        .triangles
        .iter()
        .enumerate()
        .flat_map(|(t, &tri)| (0..3).map(move |k| (t, k, edge(tri, k))))
        .filter(|&(t, k, (a, b))| a < b && region_of[t] != region_of[adjacency.across[t][k]])
        .map(|(_, _, e)| e)
        .collect();

    let mut group_of = vec![usize::MAX; hull.len()];
    let mut facets = Vec::new();
    for seed in 0..hull.len() {
        if group_of[seed] != usize::MAX {
            continue;
        }
        let plane = Plane::through(unit(hull[seed]), &mesh.vertices[hull[seed][0]]);
        group_of[seed] = seed;
        let mut members = vec![seed];
        let mut stack = vec![seed];
        while let Some(i) = stack.pop() {
            for k in 0..3 {
                let (a, b) = edge(hull[i], k);
                let Some(&j) = by_edge.get(&(b, a)) else {
                    continue;
                };
                let corners = hull[j].map(|v| mesh.vertices[v]);
                if group_of[j] == usize::MAX && plane.holds(tol, &unit(hull[j]), &corners) {
                    group_of[j] = seed;
                    members.push(j);
                    stack.push(j);
                }
            }
        }
        let normal = members
            .iter()
            .map(|&i| area_vector(&mesh.vertices, hull[i]))
            .sum::<Vector3<f64>>()
            .normalize();
        let offset = members
            .iter()
            .flat_map(|&i| hull[i])
            .map(|v| normal.dot(&mesh.vertices[v].coords))
            .fold(f64::NEG_INFINITY, f64::max);
        let plane = Plane { normal, offset };
        // The corners of the merged hull triangles, and every other vertex near the plane.
        let corners: HashSet<usize> = members.iter().flat_map(|&i| hull[i]).collect();
        let on_plane: Vec<usize> = (0..mesh.vertices.len())
            .filter(|&v| {
                corners.contains(&v) || plane.distance(&mesh.vertices[v]).abs() <= tol.length
            })
            .collect();
        let vertices = rotate_to_min(planar_hull(mesh, &normal, &on_plane));
        let kind = if single_faces
            .get(&sorted(&vertices))
            .is_some_and(|n| n.dot(&normal) > 0.0)
        {
            SupportKind::Face
        } else {
            let on: HashSet<usize> = on_plane.iter().copied().collect();
            if region_edges
                .iter()
                .any(|(a, b)| on.contains(a) && on.contains(b))
            {
                SupportKind::EdgeVertex
            } else {
                SupportKind::ThreeVertex
            }
        };
        facets.push(HullFacet {
            vertices,
            normal,
            kind,
        });
    }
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

/// The indices sorted.
fn sorted(vertices: &[usize]) -> Vec<usize> {
    let mut s = vertices.to_vec();
    s.sort_unstable();
    s
}
