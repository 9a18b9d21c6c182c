//! The gaps between the pins and the part at a pose: every pin is a vertical capsule,
//! its tip sphere of radius ρ at height jaw − extension and its shaft of the same radius
//! up to the top plate at the jaw separation.

use nalgebra::Vector3;
use pingrip_planner::Gripper;
use serde::{Deserialize, Serialize};

use super::closest::segment_polygon;
use super::scene::Scene;

/// The configuration of the actuators: jaw separation and every pin's extension (mm).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Config {
    /// Jaw separation: height of the top plate above the bottom plate (mm).
    pub jaw: f64,
    /// Pin extensions (mm), row-major: pin (q, r) at r·K + q.
    pub ext: Vec<f64>,
}

impl Config {
    /// The configuration a fraction `s` (0..1) of the way from `self` to `to` (`to`
    /// itself at 1).
    pub fn lerp(&self, to: &Config, s: f64) -> Config {
        if s >= 1.0 {
            // Exactly the target, not the target up to rounding.
            return to.clone();
        }
        Config {
            jaw: self.jaw + (to.jaw - self.jaw) * s,
            ext: self
                .ext
                .iter()
                .zip(&to.ext)
                .map(|(a, b)| a + (b - a) * s)
                .collect(),
        }
    }

    /// The largest distance (mm) any pin tip or the top plate moves from `self` to `to`.
    pub fn travel(&self, to: &Config) -> f64 {
        let dj = to.jaw - self.jaw;
        self.ext
            .iter()
            .zip(&to.ext)
            .map(|(a, b)| (dj - (b - a)).abs())
            .fold(dj.abs(), f64::max)
    }
}

/// The pin array's geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PinArray {
    /// Pins per side.
    pub grid: u32,
    /// Pin spacing (mm).
    pub pitch: f64,
    /// Tip and shaft radius (mm).
    pub radius: f64,
}

impl PinArray {
    /// The pin array of a gripper.
    pub fn of(g: &Gripper) -> Self {
        PinArray {
            grid: g.grid,
            pitch: g.pitch,
            radius: g.pin_radius,
        }
    }

    /// (q, r) of pin index `i`.
    pub fn cell(&self, i: usize) -> (i32, i32) {
        let k = self.grid as usize;
        ((i % k) as i32, (i / k) as i32)
    }
}

/// One pin near one face of the part.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Contact {
    /// The pin (q, r).
    pub pin: (i32, i32),
    /// The part's face.
    pub face: usize,
    /// Distance between the pin's surface and the face (mm); negative: penetration.
    pub gap: f64,
    /// The closest point of the face, gripper frame (mm).
    pub point: [f64; 3],
    /// Unit direction from that point to the pin's axis, gripper frame.
    pub normal: [f64; 3],
}

/// Every pin–face pair closer than `near` (mm, surface to surface) at `pose` and
/// `config`; `Err(pin, face)` when a pin's axis meets a face (the capsule is more than
/// ρ deep: no direction to push along).
pub fn near_contacts(
    scene: &Scene,
    pins: &PinArray,
    config: &Config,
    pose: [f64; 3],
    near: f64,
) -> Result<Vec<Contact>, ((i32, i32), usize)> {
    let mut out = Vec::new();
    let rho = pins.radius;
    let c = scene.to_gripper(
        pose,
        &Vector3::new(scene.centroid[0], scene.centroid[1], 0.0),
    );
    let (s, co) = pose[2].sin_cos();
    let rot = |v: &Vector3<f64>| Vector3::new(co * v.x - s * v.y, s * v.x + co * v.y, v.z);
    for (i, ext) in config.ext.iter().enumerate() {
        let (q, r) = pins.cell(i);
        let (px, py) = (f64::from(q) * pins.pitch, f64::from(r) * pins.pitch);
        if (px - c.x).hypot(py - c.y) > scene.radius + rho + near {
            continue;
        }
        let tip = scene.to_scene(pose, &Vector3::new(px, py, config.jaw - ext));
        let head = scene.to_scene(pose, &Vector3::new(px, py, config.jaw));
        for (f, face) in scene.faces.iter().enumerate() {
            match segment_polygon(&tip, &head, &face.corners, &face.normal) {
                None => return Err(((q, r), f)),
                Some((on_pin, on_face)) => {
                    let d = (on_pin - on_face).norm();
                    if d - rho < near {
                        let point = scene.to_gripper(pose, &on_face);
                        let normal = rot(&((on_pin - on_face) / d));
                        out.push(Contact {
                            pin: (q, r),
                            face: f,
                            gap: d - rho,
                            point: point.into(),
                            normal: normal.into(),
                        });
                    }
                }
            }
        }
    }
    Ok(out)
}
