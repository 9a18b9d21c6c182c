//! The real part resting on one bottom support, in that bottom's object frame (mm).
//!
//! The frame follows `docs/CONVENTIONS.md` ("Frames"), rebuilt here from the part so
//! the simulator does not lean on the planner: w is the bottom's inward normal (the
//! plate is w = 0, the part lies in w ≥ 0), u the mesh x axis projected on the plate
//! (the mesh y axis when x is within about 17° of the normal), v = w × u, and the
//! origin the mesh origin projected on the plate. Unlike the planner's frame it is not
//! scaled by the pitch: a pose (x, y, θ) in mm maps a scene point p to
//! Rot_z(θ)·p + (x, y, 0) in the gripper frame.

use nalgebra::{Matrix3, Point3, Vector3};
use pingrip_geometry::Part;
use thiserror::Error;

/// A part that cannot be placed on the bottom asked for.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SceneError {
    /// The bottom index is not a hull facet of the part.
    #[error("{part}: bottom {bottom} does not exist (the part has {count} hull facets)")]
    NoBottom {
        /// The part's name.
        part: String,
        /// The index asked for.
        bottom: usize,
        /// How many bottoms there are.
        count: usize,
    },
}

/// One convex planar face of the part in the scene frame.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneFace {
    /// The polygon's corners (mm), counter-clockwise seen from outside.
    pub corners: Vec<Vector3<f64>>,
    /// Outward unit normal.
    pub normal: Vector3<f64>,
}

/// The part on a bottom support.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// The part's name, for messages.
    pub name: String,
    /// The bottom support (hull facet index).
    pub bottom: usize,
    /// Every vertex (mm).
    pub vertices: Vec<Vector3<f64>>,
    /// Every convex face, in the part's face order.
    pub faces: Vec<SceneFace>,
    /// The mesh triangles (indices into `vertices`), for independent checks.
    pub triangles: Vec<[usize; 3]>,
    /// The (u, v) centroid of the vertices: the reference point of pose changes.
    pub centroid: [f64; 2],
    /// Largest (u, v) distance of a vertex from `centroid` (mm).
    pub radius: f64,
    /// Height of the part's highest point above the plate (mm).
    pub top: f64,
    /// Rows: the u, v, w axes in mesh coordinates.
    pub axes: Matrix3<f64>,
    /// The frame's origin in the mesh frame (mm).
    pub origin: Point3<f64>,
}

impl Scene {
    /// The part resting on its hull facet `bottom`.
    pub fn on_bottom(part: &Part, bottom: usize) -> Result<Scene, SceneError> {
        let Some(facet) = part.hull.get(bottom) else {
            return Err(SceneError::NoBottom {
                part: part.name.clone(),
                bottom,
                count: part.hull.len(),
            });
        };
        let w = -facet.normal.normalize();
        let x = Vector3::x();
        let seed = if (x - w * w.dot(&x)).norm() > 0.3 {
            x
        } else {
            Vector3::y()
        };
        let u = (seed - w * w.dot(&seed)).normalize();
        let v = w.cross(&u);
        let axes = Matrix3::from_rows(&[u.transpose(), v.transpose(), w.transpose()]);
        let on_plane = part.vertices[facet.vertices[0]];
        let origin = Point3::origin() + w * w.dot(&on_plane.coords);
        let to_scene = |p: &Point3<f64>| axes * (p - origin);
        let vertices: Vec<Vector3<f64>> = part.vertices.iter().map(to_scene).collect();
        let faces = part
            .faces
            .iter()
            .map(|f| SceneFace {
                corners: f.vertices.iter().map(|&i| vertices[i]).collect(),
                normal: (axes * f.normal).normalize(),
            })
            .collect();
        let n = vertices.len().max(1) as f64;
        let centroid = [
            vertices.iter().map(|p| p.x).sum::<f64>() / n,
            vertices.iter().map(|p| p.y).sum::<f64>() / n,
        ];
        let radius = vertices
            .iter()
            .map(|p| (p.x - centroid[0]).hypot(p.y - centroid[1]))
            .fold(0.0, f64::max);
        let top = vertices.iter().map(|p| p.z).fold(0.0, f64::max);
        Ok(Scene {
            name: part.name.clone(),
            bottom,
            vertices,
            faces,
            triangles: part.triangles.clone(),
            centroid,
            radius,
            top,
            axes,
            origin,
        })
    }

    /// A scene point (mm) in the gripper frame at `pose` (x mm, y mm, θ rad).
    pub fn to_gripper(&self, pose: [f64; 3], p: &Vector3<f64>) -> Vector3<f64> {
        let (s, c) = pose[2].sin_cos();
        Vector3::new(
            c * p.x - s * p.y + pose[0],
            s * p.x + c * p.y + pose[1],
            p.z,
        )
    }

    /// A gripper-frame point (mm) in the scene frame at `pose`.
    pub fn to_scene(&self, pose: [f64; 3], p: &Vector3<f64>) -> Vector3<f64> {
        let (s, c) = pose[2].sin_cos();
        let (dx, dy) = (p.x - pose[0], p.y - pose[1]);
        Vector3::new(c * dx + s * dy, -s * dx + c * dy, p.z)
    }

    /// The largest distance (mm) between the part's vertices at pose `a` and at pose
    /// `b`: how far apart two poses put the part.
    pub fn pose_distance(&self, a: [f64; 3], b: [f64; 3]) -> f64 {
        self.vertices
            .iter()
            .map(|p| (self.to_gripper(a, p) - self.to_gripper(b, p)).norm())
            .fold(0.0, f64::max)
    }
}
