//! Triangulating the polygons of a file: a convex polygon is fanned from its first corner
//! that gives no zero-area triangle; a non-convex one is ear-clipped in its plane.

use nalgebra::{Point2, Point3, Vector3};

use super::plane::{Frame, area_vector, turn};

/// The smallest height of triangle `t` (twice its area over its longest edge).
pub(crate) fn triangle_height(vertices: &[Point3<f64>], t: [usize; 3]) -> f64 {
    let [a, b, c] = t.map(|i| vertices[i]);
    let longest = (b - a).norm().max((c - b).norm()).max((a - c).norm());
    if longest == 0.0 {
        return 0.0;
    }
    area_vector(vertices, t).norm() / longest
}

/// Triangles covering `polygon` (at least 3 distinct vertex indices), in its order.
/// `eps` is the length below which a height counts as zero.
pub(crate) fn triangulate(
    vertices: &[Point3<f64>],
    polygon: &[usize],
    eps: f64,
) -> Vec<[usize; 3]> {
    if polygon.len() == 3 {
        return vec![[polygon[0], polygon[1], polygon[2]]];
    }
    // Newell's normal: robust for non-planar and non-convex polygons.
    let n = polygon.len();
    let normal: Vector3<f64> = (0..n)
        .map(|k| {
            vertices[polygon[k]]
                .coords
                .cross(&vertices[polygon[(k + 1) % n]].coords)
        })
        .sum();
    if normal.norm() > 0.0 {
        let frame = Frame::new(&normal.normalize());
        let pts: Vec<Point2<f64>> = polygon
            .iter()
            .map(|&v| frame.project(&vertices[v]))
            .collect();
        let reflex = (0..n).any(|k| turn(&pts[(k + n - 1) % n], &pts[k], &pts[(k + 1) % n]) < -eps);
        if reflex && let Some(triangles) = ear_clip(polygon, &pts, eps) {
            return triangles;
        }
    }
    fan(vertices, polygon, eps)
}

/// The fan from the first apex that gives no zero-area triangle (apex 0 if none does).
fn fan(vertices: &[Point3<f64>], polygon: &[usize], eps: f64) -> Vec<[usize; 3]> {
    let n = polygon.len();
    let fan_from = |apex: usize| -> Vec<[usize; 3]> {
        (1..n - 1)
            .map(|k| {
                [
                    polygon[apex],
                    polygon[(apex + k) % n],
                    polygon[(apex + k + 1) % n],
                ]
            })
            .collect()
    };
    (0..n)
        .map(fan_from)
        .find(|fan| fan.iter().all(|&t| triangle_height(vertices, t) > eps))
        .unwrap_or_else(|| fan_from(0))
}

/// Ear clipping of a simple counter-clockwise polygon given by its projected corners;
/// `None` if no ear is left before the end (not simple).
fn ear_clip(polygon: &[usize], pts: &[Point2<f64>], eps: f64) -> Option<Vec<[usize; 3]>> {
    let mut left: Vec<usize> = (0..polygon.len()).collect();
    let mut triangles = Vec::with_capacity(polygon.len() - 2);
    while left.len() > 3 {
        let m = left.len();
        let ear = (0..m).find(|&k| {
            let (a, b, c) = (left[(k + m - 1) % m], left[k], left[(k + 1) % m]);
            turn(&pts[a], &pts[b], &pts[c]) > eps
                && left
                    .iter()
                    .filter(|&&v| v != a && v != b && v != c)
                    .all(|&v| !in_triangle(&pts[v], &pts[a], &pts[b], &pts[c], eps))
        })?;
        let (a, b, c) = (left[(ear + m - 1) % m], left[ear], left[(ear + 1) % m]);
        triangles.push([polygon[a], polygon[b], polygon[c]]);
        left.remove(ear);
    }
    triangles.push([polygon[left[0]], polygon[left[1]], polygon[left[2]]]);
    Some(triangles)
}

/// Whether `p` lies in the counter-clockwise triangle `a b c` or within `eps` of it.
fn in_triangle(
    p: &Point2<f64>,
    a: &Point2<f64>,
    b: &Point2<f64>,
    c: &Point2<f64>,
    eps: f64,
) -> bool {
    // turn(x, p, y) > 0 means p is right of x → y, i.e. outside that edge.
    [(a, b), (b, c), (c, a)]
        .iter()
        .all(|(x, y)| turn(x, p, y) <= eps)
}
