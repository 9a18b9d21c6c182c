//! The input of the ICS computation: one immobilizing grasp (three pins, their grown faces,
//! the force multipliers μ and the immobilizing configuration).
//!
//! All lengths are in grid units (pin pitch = 1). The object frame is (u, v, w) with the
//! bottom support plane w = 0; the pose (x, y, θ) maps object to gripper coordinates,
//! X = Rot_z(θ)·p + (x, y, 0).

use serde::{Deserialize, Serialize};

use super::line::PinLine;
use super::sinusoid::Sinusoid;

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
    /// Builds the immobilizing configuration of a grasp (Lemma 1, steps 2 and 3):
    /// θ0 = α + π from eq. (6), then (x0, y0, δ0) from the three linear equations
    /// C_i(x, y, θ0, δ) = 0 of eq. (5).
    ///
    /// Returns `None` if A = 0 (no immobilizing orientation), a face is horizontal or the
    /// linear system is singular. Whether the contacts lie inside the faces is not checked
    /// here; see [`IcsInput::check`].
    ///
    /// ```
    /// use pingrip_planner::ics::{IcsInput, PinFace};
    /// // Three unit-slope faces 120° apart, balanced by equal multipliers.
    /// let face = |k: f64| {
    ///     let (b, a) = (k * 2.0 * std::f64::consts::PI / 3.0).sin_cos();
    ///     PinFace { a, b, c: 2.0,
    ///               polygon: vec![[-9.0, -9.0], [9.0, -9.0], [9.0, 9.0], [-9.0, 9.0]] }
    /// };
    /// let mu = std::f64::consts::SQRT_2 / 3.0;
    /// let input = IcsInput::immobilizing(
    ///     [[0.0, 0.0], [3.0, 1.0], [1.0, 3.0]], [0.0; 3],
    ///     [face(0.0), face(1.0), face(2.0)], [mu; 3])
    ///     .expect("non-degenerate grasp");
    /// assert!(input.check(1e-9).is_ok());
    /// ```
    pub fn immobilizing(
        pins: [[f64; 2]; 3],
        heights: [f64; 3],
        faces: [PinFace; 3],
        mu: [f64; 3],
    ) -> Option<IcsInput> {
        let mut input = IcsInput {
            pins,
            heights,
            faces,
            mu,
            theta0: 0.0,
            x0: 0.0,
            y0: 0.0,
            delta0: 0.0,
        };
        let s = Sinusoid::new(&input);
        if s.amplitude <= 0.0 {
            return None;
        }
        let lines = PinLine::all(&input);
        if lines.iter().any(|l| l.horizontal) {
            return None;
        }
        let theta = s.theta0;
        // Rows: N_i·(x, y) + d_i δ = N_i·p_i + e_i.
        let mut m = [[0.0; 3]; 3];
        let mut rhs = [0.0; 3];
        for (k, l) in lines.iter().enumerate() {
            let n = l.normal(theta);
            m[k] = [n[0], n[1], l.d];
            rhs[k] = n[0] * l.q + n[1] * l.r + l.e;
        }
        let [x, y, delta] = solve3(m, rhs)?;
        input.theta0 = theta;
        input.x0 = x;
        input.y0 = y;
        input.delta0 = delta;
        Some(input)
    }

    /// The contact point of pin i in the object frame at the immobilizing configuration:
    /// (u, v) = Rot(−θ0)((q_i, r_i) − (x0, y0)).
    pub fn contact_point(&self, i: usize) -> [f64; 2] {
        to_object(self.pins[i], [self.x0, self.y0], self.theta0)
    }

    /// Checks the identities the ICS computation relies on, to `tol`: μ_i > 0 and
    /// Σ μ_i n_i = −n; δ0 = B − A and θ0 = α + π (eq. 6); C_i(x0, y0, θ0, δ0) = 0 (eq. 5);
    /// every contact point strictly inside its face polygon (margin `tol`).
    pub fn check(&self, tol: f64) -> Result<(), InputError> {
        let mut sum = [0.0, 0.0, 1.0];
        for (pin, (f, &mu)) in self.faces.iter().zip(&self.mu).enumerate() {
            if mu.is_nan() || mu <= 0.0 {
                return Err(InputError::NonPositiveMu { pin, mu });
            }
            let l = (1.0 + f.a * f.a + f.b * f.b).sqrt();
            sum[0] += mu * f.a / l;
            sum[1] += mu * f.b / l;
            sum[2] -= mu / l;
        }
        if sum.iter().any(|s| s.is_nan() || s.abs() > tol) {
            return Err(InputError::Unbalanced(sum[0], sum[1], sum[2]));
        }
        let s = Sinusoid::new(self);
        if (self.delta0 - s.delta0).abs().is_nan() || (self.delta0 - s.delta0).abs() > tol {
            return Err(InputError::SinusoidMismatch {
                field: "delta0",
                given: self.delta0,
                expected: s.delta0,
            });
        }
        let dtheta = super::sinusoid::wrap_angle(self.theta0 - s.theta0);
        if dtheta.is_nan() || dtheta.abs() > tol {
            return Err(InputError::SinusoidMismatch {
                field: "theta0",
                given: self.theta0,
                expected: s.theta0,
            });
        }
        for (pin, l) in PinLine::all(self).iter().enumerate() {
            let value = l.contact(self.x0, self.y0, self.theta0, self.delta0);
            if value.is_nan() || value.abs() > tol {
                return Err(InputError::NoContact { pin, value });
            }
            let [u, v] = self.contact_point(pin);
            let margin = polygon_margin(&self.faces[pin].polygon, [u, v]);
            if margin.is_nan() || margin <= tol {
                return Err(InputError::OutsideFace { pin, u, v, margin });
            }
        }
        Ok(())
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

/// Solves a 3×3 linear system by Cramer's rule; `None` if (nearly) singular.
fn solve3(m: [[f64; 3]; 3], rhs: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(&m);
    let scale: f64 = m.iter().flatten().map(|v| v.abs()).fold(0.0, f64::max);
    if d.is_nan() || d.abs() <= 1e-12 * scale.powi(3) {
        return None;
    }
    let mut out = [0.0; 3];
    for (col, o) in out.iter_mut().enumerate() {
        let mut mc = m;
        for row in 0..3 {
            mc[row][col] = rhs[row];
        }
        *o = det(&mc) / d;
    }
    Some(out)
}
