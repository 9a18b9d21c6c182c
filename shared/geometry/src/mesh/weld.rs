//! Welding: vertices closer than the weld length are merged, through a uniform grid of
//! cells one weld length wide so that each vertex is compared only with the vertices of
//! the 27 cells around it (linear time for a mesh whose vertices are spread out).
//!
//! Clusters are the connected components of the "within the weld length" relation (so a
//! chain of close vertices welds into one), and each cluster keeps its first vertex in
//! file order, with that vertex's position: the result does not depend on hashing order.

use std::collections::HashMap;

use nalgebra::Point3;

use super::raw::RawMesh;

/// Welds the vertices of `raw` closer than `length` mm (nothing for `length <= 0`);
/// returns how many vertices were welded into another.
pub(crate) fn weld_vertices(raw: &mut RawMesh, length: f64) -> usize {
    // (NaN is no length either.)
    if length.is_nan() || length <= 0.0 || raw.vertices.len() < 2 {
        return 0;
    }
    let representative = clusters(&raw.vertices, length);
    raw.merge_into(&representative)
}

/// The grid cell of `p` (saturating for coordinates far beyond `cell` × `i64::MAX`).
fn cell_of(p: &Point3<f64>, cell: f64) -> [i64; 3] {
    // `as` saturates: a huge ratio lands in the last cell, which only costs time.
    [p.x, p.y, p.z].map(|c| (c / cell).floor() as i64)
}

/// For each point, the first point (lowest index) of its cluster.
fn clusters(points: &[Point3<f64>], length: f64) -> Vec<usize> {
    let mut grid: HashMap<[i64; 3], Vec<usize>> = HashMap::with_capacity(points.len());
    for (i, p) in points.iter().enumerate() {
        grid.entry(cell_of(p, length)).or_default().push(i);
    }
    let mut parent: Vec<usize> = (0..points.len()).collect();
    for (i, p) in points.iter().enumerate() {
        let [x, y, z] = cell_of(p, length);
        for dx in -1..=1i64 {
            for dy in -1..=1i64 {
                for dz in -1..=1i64 {
                    let key = [
                        x.saturating_add(dx),
                        y.saturating_add(dy),
                        z.saturating_add(dz),
                    ];
                    let Some(near) = grid.get(&key) else {
                        continue;
                    };
                    for &j in near {
                        if j > i && (points[j] - p).norm() <= length {
                            union(&mut parent, i, j);
                        }
                    }
                }
            }
        }
    }
    (0..points.len()).map(|i| find(&mut parent, i)).collect()
}

/// The root of `i`'s set, halving the path on the way.
fn find(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

/// Joins the sets of `a` and `b`; the lower index becomes the root, so every root is the
/// first member of its set.
fn union(parent: &mut [usize], a: usize, b: usize) {
    let (ra, rb) = (find(parent, a), find(parent, b));
    if ra != rb {
        parent[ra.max(rb)] = ra.min(rb);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64, z: f64) -> Point3<f64> {
        Point3::new(x, y, z)
    }

    #[test]
    fn close_points_join_the_first_and_far_ones_stay() {
        let pts = [
            p(0.0, 0.0, 0.0),
            p(1.0, 0.0, 0.0),
            p(1e-7, -1e-7, 0.0),
            p(1.0 + 5e-7, 0.0, 0.0),
            p(2.0, 0.0, 0.0),
        ];
        assert_eq!(clusters(&pts, 1e-6), vec![0, 1, 0, 1, 4]);
    }

    #[test]
    fn a_chain_welds_into_one_cluster_across_cells() {
        // Each step is below the length, the whole chain far above it.
        let pts: Vec<_> = (0..10)
            .rev()
            .map(|k| p(k as f64 * 0.9e-6, 0.0, 0.0))
            .collect();
        assert_eq!(clusters(&pts, 1e-6), vec![0; 10]);
    }

    #[test]
    fn huge_coordinates_do_not_overflow() {
        let pts = [p(1e300, 0.0, 0.0), p(-1e300, 0.0, 0.0), p(1e300, 0.0, 0.0)];
        assert_eq!(clusters(&pts, 1e-9), vec![0, 1, 0]);
    }
}
