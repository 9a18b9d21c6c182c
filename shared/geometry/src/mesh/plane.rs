//! Planes, the coplanarity test shared by planar faces and hull facets, and the 2-D frame
//! of a plane in which polygons are checked.

use nalgebra::{Point2, Point3, Vector2, Vector3};

/// Tolerances of one load, derived from [`super::LoadOptions::coplanar_tolerance`] and the
/// bounding-box diagonal.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Tolerance {
    /// Largest distance (mm) counted as zero: off-plane, collinear, touching, zero height.
    pub length: f64,
}

impl Tolerance {
    /// The tolerances for `relative` on a part whose bounding-box diagonal is `diagonal`.
    pub fn new(relative: f64, diagonal: f64) -> Self {
        Tolerance {
            length: relative * diagonal,
        }
    }

    /// The bounding-box diagonal of `points` (0 for none).
    pub fn diagonal(points: &[Point3<f64>]) -> f64 {
        let Some(first) = points.first() else {
            return 0.0;
        };
        let (lo, hi) = points
            .iter()
            .fold((*first, *first), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
        (hi - lo).norm()
    }
}

/// The plane `normal · x = offset`, `normal` a unit vector.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Plane {
    /// Unit normal.
    pub normal: Vector3<f64>,
    /// Signed distance of the plane from the origin along `normal`.
    pub offset: f64,
}

impl Plane {
    /// The plane with unit `normal` through `point`.
    pub fn through(normal: Vector3<f64>, point: &Point3<f64>) -> Self {
        Plane {
            normal,
            offset: normal.dot(&point.coords),
        }
    }

    /// Signed distance of `p` (positive on the side `normal` points to).
    pub fn distance(&self, p: &Point3<f64>) -> f64 {
        self.normal.dot(&p.coords) - self.offset
    }

    /// Whether a triangle with unit normal `normal` and corners `corners` lies in this
    /// plane within `tol`: it faces the same way and every corner is within
    /// `tol.length` of the plane. This bounds the angle between the normals by about
    /// `2 tol.length / (the triangle's height)`; there is no separate angle threshold, so
    /// that planar faces and hull facets (which take every vertex within `tol.length` of
    /// their plane) always agree on what is coplanar.
    pub fn holds(&self, tol: &Tolerance, normal: &Vector3<f64>, corners: &[Point3<f64>]) -> bool {
        self.normal.dot(normal) > 0.0
            && corners.iter().all(|p| self.distance(p).abs() <= tol.length)
    }
}

/// Twice the area vector of triangle `t` (its non-normalised normal).
pub(crate) fn area_vector(vertices: &[Point3<f64>], t: [usize; 3]) -> Vector3<f64> {
    let [a, b, c] = t.map(|i| vertices[i]);
    (b - a).cross(&(c - a))
}

/// An orthonormal frame of a plane: seen from the side its normal points to, polygons that
/// are counter-clockwise in 3-D are counter-clockwise in the frame's (u, v) coordinates.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame {
    u: Vector3<f64>,
    v: Vector3<f64>,
}

impl Frame {
    /// A frame of the plane with unit normal `n`.
    pub fn new(n: &Vector3<f64>) -> Self {
        let helper = if n.x.abs() <= n.y.abs() && n.x.abs() <= n.z.abs() {
            Vector3::x()
        } else if n.y.abs() <= n.z.abs() {
            Vector3::y()
        } else {
            Vector3::z()
        };
        let u = n.cross(&helper).normalize();
        let v = n.cross(&u);
        Frame { u, v }
    }

    /// The 2-D coordinates of `p`.
    pub fn project(&self, p: &Point3<f64>) -> Point2<f64> {
        Point2::new(self.u.dot(&p.coords), self.v.dot(&p.coords))
    }
}

/// Signed distance of `b` from the line `a → c`: positive when `a, b, c` turn left
/// (counter-clockwise), 0 when they are collinear.
pub(crate) fn turn(a: &Point2<f64>, b: &Point2<f64>, c: &Point2<f64>) -> f64 {
    let chord: Vector2<f64> = c - a;
    let len = chord.norm();
    let ab = b - a;
    if len == 0.0 {
        // b is on the far side of a doubled-back corner: a cusp, never convex.
        return -ab.norm();
    }
    (ab.x * chord.y - ab.y * chord.x) / len
}
