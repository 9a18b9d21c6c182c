//! The contact sinusoid E(δ, θ) = δ − A cos(θ − α) − B (eq. 6) and the range of
//! orientations of section 3.1.1.
//!
//! E = Σ μ_i/(d_i l_i) C_i: the x and y terms cancel because Σ μ_i (a_i, b_i)/l_i = 0 and
//! the δ coefficient is Σ μ_i/l_i = 1 (both from n = −Σ μ_i n_i). T(δ, θ) ≠ ∅ ⇔ E ≥ 0, so
//! the range of orientations at δ is {θ : A cos(θ − α) ≤ δ − B}: empty below δ0 = B − A,
//! the closed arc |θ − θ0| ≤ acos((B − δ)/A) centred at θ0 = α + π on [δ0, δmax], and all
//! of S¹ above δmax = B + A.

use std::f64::consts::{PI, TAU};

use serde::{Deserialize, Serialize};

use super::input::IcsInput;

/// Slack of [`Sinusoid::contains`]: θ is in the range at δ iff E(δ, θ) ≥ −`RANGE_EPS`.
pub const RANGE_EPS: f64 = 1e-9;

/// Wraps an angle to (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    let w = a.rem_euclid(TAU);
    if w > PI { w - TAU } else { w }
}

/// The range of orientations at one jaw separation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum OrientationRange {
    /// δ < δ0: some pin penetrates its face plane at every pose.
    Empty,
    /// δ0 ≤ δ ≤ δmax: the closed arc [centre − half_width, centre + half_width].
    Arc {
        /// θ0 = α + π.
        centre: f64,
        /// φ(δ) = acos((B − δ)/A) ∈ [0, π].
        half_width: f64,
    },
    /// δ > δmax: every orientation.
    Full,
}

impl OrientationRange {
    /// Whether θ (any representative modulo 2π) lies in the closed range.
    pub fn contains(&self, theta: f64) -> bool {
        match *self {
            OrientationRange::Empty => false,
            OrientationRange::Full => true,
            OrientationRange::Arc { centre, half_width } => {
                wrap_angle(theta - centre).abs() <= half_width
            }
        }
    }
}

/// The contact sinusoid of one grasp.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sinusoid {
    /// A = hypot(C, S) of eq. (6).
    pub amplitude: f64,
    /// α = atan2(S, C) of eq. (6).
    pub alpha: f64,
    /// B = Σ μ_i/l_i (c_i + h_i).
    pub offset: f64,
    /// δ0 = B − A, the minimum of the sinusoid.
    pub delta0: f64,
    /// δmax = B + A, the maximum.
    pub delta_max: f64,
    /// θ0 = α + π (wrapped to (−π, π]), where the minimum is reached.
    pub theta0: f64,
}

impl Sinusoid {
    /// The sinusoid of eq. (6), from the pins, heights, faces and μ of `input` (the given
    /// configuration fields are not used).
    pub fn new(input: &IcsInput) -> Sinusoid {
        let (mut c, mut s, mut b) = (0.0, 0.0, 0.0);
        for i in 0..3 {
            let f = &input.faces[i];
            let [q, r] = input.pins[i];
            let w = input.mu[i] / (1.0 + f.a * f.a + f.b * f.b).sqrt();
            c += w * (f.a * q + f.b * r);
            s += w * (-f.b * q + f.a * r);
            b += w * (f.c + input.heights[i]);
        }
        let amplitude = (c * c + s * s).sqrt();
        let alpha = s.atan2(c);
        Sinusoid {
            amplitude,
            alpha,
            offset: b,
            delta0: b - amplitude,
            delta_max: b + amplitude,
            theta0: wrap_angle(alpha + PI),
        }
    }

    /// E(δ, θ) = δ − A cos(θ − α) − B.
    pub fn value(&self, theta: f64, delta: f64) -> f64 {
        delta - self.amplitude * (theta - self.alpha).cos() - self.offset
    }

    /// The lowest δ at which θ is in the range: δ_s(θ) = B + A cos(θ − α).
    pub fn delta_at(&self, theta: f64) -> f64 {
        self.offset + self.amplitude * (theta - self.alpha).cos()
    }

    /// Whether θ is in the closed range of orientations at δ: exactly E(δ, θ) ≥ −[`RANGE_EPS`].
    pub fn contains(&self, theta: f64, delta: f64) -> bool {
        self.value(theta, delta) >= -RANGE_EPS
    }

    /// The range of orientations at δ (without slack).
    pub fn range(&self, delta: f64) -> OrientationRange {
        if delta < self.delta0 || delta.is_nan() {
            OrientationRange::Empty
        } else if delta > self.delta_max || self.amplitude <= 0.0 {
            OrientationRange::Full
        } else {
            let cos = ((self.offset - delta) / self.amplitude).clamp(-1.0, 1.0);
            OrientationRange::Arc {
                centre: self.theta0,
                half_width: cos.acos(),
            }
        }
    }
}
