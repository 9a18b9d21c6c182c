//! The immobilizing configuration of a grasp from its contacts (Lemma 1, steps 2 and 3:
//! θ0 from the sinusoid of eq. (6), then x0, y0, δ0 from the contact lines of eq. (5)),
//! and the check of the identities an [`IcsInput`] must satisfy.

use super::input::{IcsInput, InputError, PinFace, polygon_margin};
use super::line::PinLine;
use super::sinusoid::{Sinusoid, wrap_angle};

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
        let dtheta = wrap_angle(self.theta0 - s.theta0);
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
