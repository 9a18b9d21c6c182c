//! Splitting a planar region into convex pieces: a convex region is one piece; otherwise
//! adjacent pieces, starting from its triangles, are merged greedily while their union
//! stays one convex polygon (Hertel–Mehlhorn over the region's triangles).

use std::collections::{HashMap, HashSet};
use std::f64::consts::PI;

use nalgebra::Point2;

use super::planar_regions::Region;
use super::plane::{Frame, turn};
use super::topology::Adjacency;
use super::tri_mesh::TriMesh;

/// The convex pieces of region `id`: vertex loops counter-clockwise seen from outside,
/// collinear vertices removed, each starting at its smallest vertex index, in the order of
/// their smallest triangle.
pub(crate) fn convex_pieces(
    mesh: &TriMesh,
    adjacency: &Adjacency,
    regions: &[Region],
    region_of: &[usize],
    id: usize,
) -> Vec<Vec<usize>> {
    let region = &regions[id];
    let frame = Frame::new(&region.normal);
    let points: HashMap<usize, Point2<f64>> = region
        .triangles
        .iter()
        .flat_map(|&t| mesh.triangles[t])
        .map(|v| (v, frame.project(&mesh.vertices[v])))
        .collect();
    let eps = mesh.tol.length;
    let convex = |lp: &[usize]| is_convex(lp, &points, eps);
    let finish = |lp: Vec<usize>| rotate_to_min(simplify(lp, &points, eps));

    let triangle_loops: Vec<Vec<usize>> = region
        .triangles
        .iter()
        .map(|&t| mesh.triangles[t].to_vec())
        .collect();
    if let Some(whole) = union_loop(&triangle_loops)
        && convex(&whole)
    {
        return vec![finish(whole)];
    }

    // Greedy merging; piece k starts as the region's k-th triangle and a merge keeps the
    // smaller index, so the pieces stay in the order of their smallest triangle.
    let local: HashMap<usize, usize> = region
        .triangles
        .iter()
        .enumerate()
        .map(|(k, &t)| (t, k))
        .collect();
    let mut pieces: Vec<Option<Vec<usize>>> = triangle_loops.into_iter().map(Some).collect();
    let mut piece_of: Vec<usize> = (0..pieces.len()).collect();
    let mut inner_edges = Vec::new();
    for (k, &t) in region.triangles.iter().enumerate() {
        for &u in &adjacency.across[t] {
            if region_of[u] == id && t < u {
                inner_edges.push((k, local[&u]));
            }
        }
    }
    let mut merged = true;
    while merged {
        merged = false;
        for &(a, b) in &inner_edges {
            let (p, q) = (piece_of[a].min(piece_of[b]), piece_of[a].max(piece_of[b]));
            if p == q {
                continue;
            }
            let (Some(lp), Some(lq)) = (&pieces[p], &pieces[q]) else {
                continue;
            };
            let Some(union) = union_loop(&[lp.clone(), lq.clone()]) else {
                continue;
            };
            if convex(&union) {
                pieces[p] = Some(union);
                pieces[q] = None;
                for owner in piece_of.iter_mut().filter(|o| **o == q) {
                    *owner = p;
                }
                merged = true;
            }
        }
    }
    pieces.into_iter().flatten().map(finish).collect()
}

/// The boundary of the union of polygons given as counter-clockwise loops, if it is one
/// loop through distinct vertices (no hole, no pinch).
fn union_loop(loops: &[Vec<usize>]) -> Option<Vec<usize>> {
    let directed: Vec<(usize, usize)> = loops
        .iter()
        .flat_map(|lp| (0..lp.len()).map(move |k| (lp[k], lp[(k + 1) % lp.len()])))
        .collect();
    let all: HashSet<(usize, usize)> = directed.iter().copied().collect();
    let mut next = HashMap::new();
    let mut count = 0;
    for &(a, b) in &directed {
        if !all.contains(&(b, a)) {
            if next.insert(a, b).is_some() {
                return None;
            }
            count += 1;
        }
    }
    let &start = next.keys().min()?;
    let mut lp = vec![start];
    let mut at = next[&start];
    while at != start {
        if lp.len() >= count {
            return None;
        }
        lp.push(at);
        at = *next.get(&at)?;
    }
    (lp.len() == count).then_some(lp)
}

/// Whether the loop is a convex polygon, counter-clockwise, winding once; vertices within
/// `eps` of the line through their neighbours count as straight.
fn is_convex(lp: &[usize], points: &HashMap<usize, Point2<f64>>, eps: f64) -> bool {
    let n = lp.len();
    if n < 3 {
        return false;
    }
    let mut winding = 0.0;
    for k in 0..n {
        let [a, b, c] = [lp[(k + n - 1) % n], lp[k], lp[(k + 1) % n]].map(|v| points[&v]);
        let (ab, bc) = (b - a, c - b);
        let straight = turn(&a, &b, &c).abs() <= eps;
        if !(turn(&a, &b, &c) > eps || straight && ab.dot(&bc) > 0.0) {
            return false;
        }
        winding += (ab.x * bc.y - ab.y * bc.x).atan2(ab.dot(&bc));
    }
    (winding - 2.0 * PI).abs() < PI
}

/// The loop without its straight vertices (within `eps` of the line through its
/// neighbours, and not a cusp).
fn simplify(mut lp: Vec<usize>, points: &HashMap<usize, Point2<f64>>, eps: f64) -> Vec<usize> {
    let mut k = 0;
    let mut since_removal = 0;
    while lp.len() > 3 && since_removal < lp.len() {
        let n = lp.len();
        let [a, b, c] = [lp[(k + n - 1) % n], lp[k % n], lp[(k + 1) % n]].map(|v| points[&v]);
        if turn(&a, &b, &c).abs() <= eps && (b - a).dot(&(c - b)) > 0.0 {
            lp.remove(k % n);
            since_removal = 0;
        } else {
            k = (k + 1) % n;
            since_removal += 1;
        }
        k %= lp.len();
    }
    lp
}

/// The loop rotated to start at its smallest vertex index.
pub(crate) fn rotate_to_min(mut lp: Vec<usize>) -> Vec<usize> {
    if let Some(k) = (0..lp.len()).min_by_key(|&k| lp[k]) {
        lp.rotate_left(k);
    }
    lp
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn union_of_two_triangles_is_a_quad() {
        let lp = union_loop(&[vec![0, 1, 2], vec![0, 2, 3]]).unwrap();
        assert_eq!(lp, vec![0, 1, 2, 3]);
    }

    #[test]
    fn union_with_a_hole_is_rejected() {
        // Four quads around a square hole 4-5-6-7 inside the square 0-1-2-3.
        let ring = [
            vec![0, 1, 5, 4],
            vec![1, 2, 6, 5],
            vec![2, 3, 7, 6],
            vec![3, 0, 4, 7],
        ];
        assert_eq!(union_loop(&ring), None);
    }
}
