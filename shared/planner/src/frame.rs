//! The object frame of a bottom support: the support plane is w = 0, the part lies in
//! w >= 0, lengths in grid units.
//!
//! Axes: w is the bottom's inward normal; u is the mesh x axis projected on the plane
//! (the mesh y axis when x is nearly normal to it); v = w × u. Origin: the mesh origin
//! projected on the plane.

use nalgebra::{Matrix3, Point3, Vector3};

/// A rigid map mesh frame (mm) ↔ object frame of one bottom (grid units).
#[derive(Debug, Clone, PartialEq)]
pub struct BottomFrame {
    /// Rows are the u, v, w axes in mesh coordinates.
    pub axes: Matrix3<f64>,
    /// The frame origin in the mesh frame (mm).
    pub origin: Point3<f64>,
    /// Millimetres per grid unit (the pin pitch).
    pub pitch: f64,
}

impl BottomFrame {
    /// The frame of the support plane with outward unit normal `normal` through `on_plane`.
    pub fn new(normal: Vector3<f64>, on_plane: Point3<f64>, pitch: f64) -> Self {
        let w = -normal.normalize();
        let x = Vector3::x();
        let seed = if (x - w * w.dot(&x)).norm() > 0.3 {
            x
        } else {
            Vector3::y()
        };
        let u = (seed - w * w.dot(&seed)).normalize();
        let v = w.cross(&u);
        let axes = Matrix3::from_rows(&[u.transpose(), v.transpose(), w.transpose()]);
        let origin = Point3::origin() + w * w.dot(&on_plane.coords);
        BottomFrame {
            axes,
            origin,
            pitch,
        }
    }

    /// Mesh point (mm) to object coordinates (grid units).
    pub fn to_object(&self, p: &Point3<f64>) -> Vector3<f64> {
        self.axes * (p - self.origin) / self.pitch
    }

    /// Mesh direction to object direction (no scaling).
    pub fn dir_to_object(&self, d: &Vector3<f64>) -> Vector3<f64> {
        self.axes * d
    }

    /// Object coordinates (grid units) back to the mesh frame (mm).
    pub fn to_mesh(&self, p: &Vector3<f64>) -> Point3<f64> {
        self.origin + self.axes.transpose() * p * self.pitch
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_plane_is_w0() {
        let n = Vector3::new(0.3, -0.2, -0.9).normalize();
        let p = Point3::new(1.0, 2.0, -3.0);
        let f = BottomFrame::new(n, p, 10.0);
        assert!(f.to_object(&p).z.abs() < 1e-12);
        let q = Point3::new(-4.0, 5.0, 6.0);
        assert!((f.to_mesh(&f.to_object(&q)) - q).norm() < 1e-12);
        // A point inside (against the outward normal) has w > 0.
        assert!(f.to_object(&(p - n)).z > 0.0);
        assert!((f.axes.determinant() - 1.0).abs() < 1e-12);
    }
}
