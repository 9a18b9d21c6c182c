//! The input of the ICS computation: one immobilizing grasp (three pins, their grown faces,
//! the force multipliers μ and the immobilizing configuration).
//!
//! All lengths are in grid units (pin pitch = 1). The object frame is (u, v, w) with the
//! bottom support plane w = 0; the pose (x, y, θ) maps object to gripper coordinates,
//! X = Rot_z(θ)·p + (x, y, 0).

use serde::{Deserialize, Serialize};

/// One grown pin face: its plane and its polygon projected to the (u, v) plane.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PinFace {
    /// Plane gradient along u: the grown face plane is w = a·u + b·v + c.
    pub a: f64,
    /// Plane gradient along v.
    pub b: f64,
    /// Height of the grown plane at the object origin.
    pub c: f64,
    /// The grown face projected to the (u, v) plane: convex, counter-clockwise.
    pub polygon: Vec<[f64; 2]>,
}

/// One immobilizing grasp, the input of [`super::compute`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IcsInput {
    /// Pin positions (q_i, r_i) in the gripper, grid units.
    pub pins: [[f64; 2]; 3],
    /// Pin heights as lengths: the tip centre of pin i is at w = δ − h_i in the gripper.
    pub heights: [f64; 3],
    /// The grown face touched by each pin.
    pub faces: [PinFace; 3],
    /// μ_i > 0 with n = −Σ μ_i n_i, n = (0, 0, 1), n_i = (a_i, b_i, −1)/l_i.
    pub mu: [f64; 3],
    /// Orientation θ0 of the immobilizing configuration.
    pub theta0: f64,
    /// Position x0 of the immobilizing configuration.
    pub x0: f64,
    /// Position y0 of the immobilizing configuration.
    pub y0: f64,
    /// Jaw separation δ0 of the immobilizing configuration.
    pub delta0: f64,
}

/// Why an [`IcsInput`] is not a consistent immobilizing configuration.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InputError {
    /// A multiplier is not strictly positive.
    #[error("pin {pin}: μ = {mu} is not strictly positive")]
    NonPositiveMu {
        /// The pin index.
        pin: usize,
        /// The offending multiplier.
        mu: f64,
    },
    /// The multipliers do not balance the bottom normal: Σ μ_i n_i ≠ −n.
    #[error("Σ μ_i n_i + n = ({0:.3e}, {1:.3e}, {2:.3e}) is not zero")]
    Unbalanced(f64, f64, f64),
    /// The given δ0 or θ0 does not match the contact sinusoid minimum.
    #[error("{field} = {given} but the contact sinusoid gives {expected}")]
    SinusoidMismatch {
        /// `"delta0"` or `"theta0"`.
        field: &'static str,
        /// The value in the input.
        given: f64,
        /// The value from eq. (6).
        expected: f64,
    },
    /// Pin i does not touch the plane of its face at the given configuration.
    #[error("pin {pin}: C_i(x0, y0, θ0, δ0) = {value:.3e} ≠ 0")]
    NoContact {
        /// The pin index.
        pin: usize,
        /// The contact function value.
        value: f64,
    },
    /// Pin i touches its plane outside (or on the boundary of) the face polygon.
    #[error(
        "pin {pin}: contact point ({u}, {v}) is not strictly inside its face (margin {margin:.3e})"
    )]
    OutsideFace {
        /// The pin index.
        pin: usize,
        /// Contact point u in the object frame.
        u: f64,
        /// Contact point v in the object frame.
        v: f64,
        /// Signed distance inside the face polygon (negative outside).
        margin: f64,
    },
}

impl IcsInput {
    /// The contact point of pin i in the object frame at the immobilizing configuration:
    /// (u, v) = Rot(−θ0)((q_i, r_i) − (x0, y0)).
    pub fn contact_point(&self, i: usize) -> [f64; 2] {
        to_object(self.pins[i], [self.x0, self.y0], self.theta0)
    }
}

/// Maps a gripper point to the object frame of a pose: Rot(−θ)(p − (x, y)).
pub fn to_object(p: [f64; 2], t: [f64; 2], theta: f64) -> [f64; 2] {
    let (s, c) = theta.sin_cos();
    let dx = p[0] - t[0];
    let dy = p[1] - t[1];
    [c * dx + s * dy, -s * dx + c * dy]
}

/// Signed distance of `p` inside a convex counter-clockwise polygon: the minimum over the
/// edges of the distance to the edge's supporting line, positive inside. Outside the
/// polygon the value is negative (not the Euclidean distance, but its sign is exact).
/// Returns `-inf` for a polygon with fewer than three vertices.
pub fn polygon_margin(polygon: &[[f64; 2]], p: [f64; 2]) -> f64 {
    if polygon.len() < 3 {
        return f64::NEG_INFINITY;
    }
    let mut m = f64::INFINITY;
    for k in 0..polygon.len() {
        let a = polygon[k];
        let b = polygon[(k + 1) % polygon.len()];
        let ex = b[0] - a[0];
        let ey = b[1] - a[1];
        let len = ex.hypot(ey);
        if len == 0.0 {
            continue;
        }
        let cross = ex * (p[1] - a[1]) - ey * (p[0] - a[0]);
        m = m.min(cross / len);
    }
    m
}
