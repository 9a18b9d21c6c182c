//! The part's triangles once, in the mesh frame, with their bounding boxes: what the
//! pin-shaft clearance check of [`crate::grasp::feasibility`] tests a pin against.
//!
//! One copy for the whole part (not one per bottom: a 7 872-triangle part has 578
//! bottoms), and a box test before each exact segment–triangle distance, so a check
//! costs a few comparisons per far triangle.

use nalgebra::{Point3, Vector3};
use pingrip_geometry::Part;
use pingrip_geometry::distance3::segment_triangle_distance;

/// The triangles of a part (mm, mesh frame) and their axis-aligned boxes.
#[derive(Debug, Clone, Default)]
pub struct PartTriangles {
    tris: Vec<[Vector3<f64>; 3]>,
    boxes: Vec<[Vector3<f64>; 2]>,
}

impl PartTriangles {
    /// The triangles of `part`.
    pub fn new(part: &Part) -> Self {
        let tris: Vec<[Vector3<f64>; 3]> = part
            .triangles
            .iter()
            .map(|t| t.map(|v| part.vertices[v].coords))
            .collect();
        let boxes = tris
            .iter()
            .map(|t| [t[0].inf(&t[1]).inf(&t[2]), t[0].sup(&t[1]).sup(&t[2])])
            .collect();
        PartTriangles { tris, boxes }
    }

    /// Number of triangles.
    pub fn len(&self) -> usize {
        self.tris.len()
    }

    /// True when there is no triangle.
    pub fn is_empty(&self) -> bool {
        self.tris.is_empty()
    }

    /// Bytes held.
    pub fn approx_bytes(&self) -> usize {
        self.tris.len() * (72 + 48)
    }

    /// True when some triangle comes closer than `radius` to the segment `a`–`b`.
    pub fn within(&self, a: &Point3<f64>, b: &Point3<f64>, radius: f64) -> bool {
        let grow = Vector3::repeat(radius);
        let lo = a.coords.inf(&b.coords) - grow;
        let hi = a.coords.sup(&b.coords) + grow;
        self.tris.iter().zip(&self.boxes).any(|(t, bx)| {
            let apart = (0..3).any(|k| bx[0][k] > hi[k] || bx[1][k] < lo[k]);
            !apart && segment_triangle_distance(&a.coords, &b.coords, t) < radius
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The box test only skips triangles the exact distance would not find close:
    /// against a plain scan of every triangle, on random segments and radii.
    #[test]
    fn the_box_test_agrees_with_a_scan() {
        let mut seed = 11u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 10.0 - 5.0
        };
        let mut tris = Vec::new();
        for _ in 0..60 {
            let c = Vector3::new(next(), next(), next());
            tris.push([0, 1, 2].map(|_| c + Vector3::new(next(), next(), next()) * 0.2));
        }
        let boxes = tris
            .iter()
            .map(|t| [t[0].inf(&t[1]).inf(&t[2]), t[0].sup(&t[1]).sup(&t[2])])
            .collect();
        let set = PartTriangles { tris, boxes };
        let mut close = 0;
        for _ in 0..3000 {
            let a = Point3::new(next(), next(), next());
            let b = Point3::new(a.x, a.y, a.z + next().abs());
            let r = next().abs() * 0.2;
            let scan = set
                .tris
                .iter()
                .any(|t| segment_triangle_distance(&a.coords, &b.coords, t) < r);
            close += usize::from(scan);
            assert_eq!(set.within(&a, &b, r), scan, "{a:?} {b:?} {r}");
        }
        assert!(
            close > 100 && close < 2900,
            "{close} of 3000 close: not a test"
        );
    }
}
