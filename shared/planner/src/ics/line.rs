//! The contact line L_i(δ, θ) of one pin (eq. 5 and section 3.1.1).
//!
//! Pin i at gripper (q_i, r_i, δ − h_i) is at (u_i, v_i) = Rot(−θ)((q_i, r_i) − (x, y)),
//! w = δ − h_i in the object frame, and
//! C_i = d_i·(δ − h_i − a_i u_i − b_i v_i − c_i)
//!     = (x − q_i) cos(θ + α_i) + (y − r_i) sin(θ + α_i) + d_i δ − e_i
//! with α_i = atan2(b_i, a_i), d_i = 1/|(a_i, b_i)|, e_i = d_i (c_i + h_i), because
//! (a, b)·Rot(−θ)w = (Rot(θ)(a, b))·w. C_i ≥ 0 is free, C_i < 0 penetrates the face plane.

use serde::{Deserialize, Serialize};

use super::input::IcsInput;

/// Below this gradient norm a face counts as horizontal (its contact does not depend on
/// the pose, only on δ).
pub const HORIZONTAL_EPS: f64 = 1e-12;

/// The constants of eq. (5) for one pin.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PinLine {
    /// Pin position q_i.
    pub q: f64,
    /// Pin position r_i.
    pub r: f64,
    /// cos α_i = a_i d_i, α_i = atan2(b_i, a_i) (α_i = 0 for a horizontal face). The
    /// angle itself is never needed: [`PinLine::alpha`] gives it.
    pub cos_alpha: f64,
    /// sin α_i = b_i d_i.
    pub sin_alpha: f64,
    /// d_i = 1/|(a_i, b_i)| (0 for a horizontal face, which has no line).
    pub d: f64,
    /// e_i = d_i (c_i + h_i) (0 for a horizontal face).
    pub e: f64,
    /// c_i + h_i: the jaw separation at which the pin reaches the face plane over the
    /// object origin; for a horizontal face the contact is δ = c_i + h_i for every pose.
    pub level: f64,
    /// |(a_i, b_i)| ≤ [`HORIZONTAL_EPS`]: the face is horizontal and L_i does not exist.
    pub horizontal: bool,
}

impl PinLine {
    /// The constants of pin `i` of `input`.
    pub fn new(input: &IcsInput, i: usize) -> PinLine {
        let f = &input.faces[i];
        // |(a, b)| (face gradients are O(1): no overflow for `hypot` to guard against).
        let grad = (f.a * f.a + f.b * f.b).sqrt();
        let level = f.c + input.heights[i];
        let [q, r] = input.pins[i];
        if grad.is_nan() || grad <= HORIZONTAL_EPS {
            return PinLine {
                q,
                r,
                cos_alpha: 1.0,
                sin_alpha: 0.0,
                d: 0.0,
                e: 0.0,
                level,
                horizontal: true,
            };
        }
        let d = 1.0 / grad;
        PinLine {
            q,
            r,
            cos_alpha: f.a * d,
            sin_alpha: f.b * d,
            d,
            e: d * level,
            level,
            horizontal: false,
        }
    }

    /// α_i = atan2(b_i, a_i), the direction of the face gradient (0 for a horizontal face).
    pub fn alpha(&self) -> f64 {
        self.sin_alpha.atan2(self.cos_alpha)
    }

    /// The constants of the three pins.
    pub fn all(input: &IcsInput) -> [PinLine; 3] {
        [0, 1, 2].map(|i| PinLine::new(input, i))
    }

    /// N_i(θ) = (cos(θ + α_i), sin(θ + α_i)), the normal of L_i pointing into the free
    /// side; (0, 0) for a horizontal face.
    pub fn normal(&self, theta: f64) -> [f64; 2] {
        if self.horizontal {
            return [0.0, 0.0];
        }
        let (s, c) = theta.sin_cos();
        // Rot(θ)(cos α, sin α).
        [
            c * self.cos_alpha - s * self.sin_alpha,
            s * self.cos_alpha + c * self.sin_alpha,
        ]
    }

    /// y_i(θ, δ) = (q_i, r_i)·N_i + e_i − d_i δ, so that C_i ≥ 0 ⇔ (x, y)·N_i ≥ y_i.
    /// For a horizontal face N_i = 0 and y_i = c_i + h_i − δ (free iff y_i ≤ 0).
    pub fn threshold(&self, theta: f64, delta: f64) -> f64 {
        if self.horizontal {
            return self.level - delta;
        }
        let n = self.normal(theta);
        self.q * n[0] + self.r * n[1] + self.e - self.d * delta
    }

    /// C_i(x, y, θ, δ) of eq. (5). For a horizontal face (d_i infinite) the value returned
    /// is C_i/d_i = δ − c_i − h_i, which has the same sign.
    pub fn contact(&self, x: f64, y: f64, theta: f64, delta: f64) -> f64 {
        if self.horizontal {
            return delta - self.level;
        }
        let n = self.normal(theta);
        (x - self.q) * n[0] + (y - self.r) * n[1] + self.d * delta - self.e
    }

    /// The point of L_i(δ, θ) with parameter η (section 3.1.2):
    /// (q_i, r_i) + (−d_i δ + e_i) N_i + η N_i^⊥, N_i^⊥ = (−sin(θ + α_i), cos(θ + α_i)).
    pub fn point(&self, theta: f64, delta: f64, eta: f64) -> [f64; 2] {
        let [c, s] = self.normal(theta);
        let off = self.e - self.d * delta;
        [self.q + off * c - eta * s, self.r + off * s + eta * c]
    }

    /// The object-frame point (u, v) of the pin when it sits at parameter η of L_i(δ, θ):
    /// (d_i δ − e_i)(cos α_i, sin α_i) − η(−sin α_i, cos α_i), independent of θ.
    pub fn object_point(&self, delta: f64, eta: f64) -> [f64; 2] {
        let (s, c) = (self.sin_alpha, self.cos_alpha);
        let off = self.d * delta - self.e;
        [off * c + eta * s, off * s - eta * c]
    }

    /// The inverse of [`PinLine::object_point`]: (η, δ) of the object-frame point (u, v).
    /// δ = a u + b v + c + h is the jaw separation at which the pin reaches (u, v).
    /// For a horizontal face the result is (0, c_i + h_i).
    pub fn eta_delta(&self, uv: [f64; 2]) -> [f64; 2] {
        if self.horizontal {
            return [0.0, self.level];
        }
        let (s, c) = (self.sin_alpha, self.cos_alpha);
        let eta = uv[0] * s - uv[1] * c;
        let delta = (uv[0] * c + uv[1] * s + self.e) / self.d;
        [eta, delta]
    }
}
