//! Inescapable configuration-space regions (section 3.1): the range of orientations, the
//! contact segments, the critical sinusoids and the maximal jaw separation δ* up to which
//! V(δ) = {(x, y, θ) : C_i(x, y, θ, δ) ≥ 0, i = 1, 2, 3} imprisons the object.
//!
//! Lengths are in grid units; angles in radians. Files: [`input`] (the grasp),
//! [`line`](mod@line) (eq. 5), [`sinusoid`] (eq. 6, range of orientations), [`segments`] (E_i as
//! (η, δ) chains), [`critical`] (eq. 11), [`delta_star`] (δ*), [`sample`] (random valid
//! grasps for tests and benches).
//!
//! ```
//! use pingrip_planner::ics::{self, sample::{random_input, SplitMix64}};
//! let mut rng = SplitMix64::new(7);
//! let input = loop {
//!     if let Some(i) = random_input(&mut rng) { break i; }
//! };
//! let region = ics::compute(&input);
//! assert!(region.delta_star >= region.delta0);
//! assert!(region.contains_pose(input.x0, input.y0, input.theta0, region.delta_star));
//! ```

pub mod critical;
pub mod delta_star;
pub mod input;
pub mod line;
mod pose;
pub mod sample;
pub mod segments;
pub mod sinusoid;

use serde::{Deserialize, Serialize};

pub use delta_star::{Critical, CriticalKind};
pub use input::{IcsInput, InputError, PinFace};
pub use line::PinLine;
pub use segments::{Chain, ChainPiece, ChainSide, FaceChains};
pub use sinusoid::{OrientationRange, Sinusoid};

/// Slack of [`Ics::contains_pose`] on each C_i (grid units).
pub const POSE_EPS: f64 = 1e-9;

/// The maximal inescapable region of one grasp.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Ics {
    /// δ0, the jaw separation of the immobilizing configuration (B − A).
    pub delta0: f64,
    /// δ*: V(δ) is inescapable for every δ ∈ [δ0, δ*].
    pub delta_star: f64,
    /// θ0 = α + π, the immobilizing orientation.
    pub theta0: f64,
    /// The contact sinusoid.
    pub sinusoid: Sinusoid,
    /// The contact-line constants of the three pins.
    pub lines: [PinLine; 3],
    /// The contact segments of the three pins as (η, δ) chains.
    pub chains: [FaceChains; 3],
    /// The event that fixes δ*.
    pub critical: Critical,
}

/// Computes the maximal ICS of a grasp: its range of orientations, contact segments and δ*.
/// Degenerate grasps (a horizontal face, parallel contact lines) get δ* = δ0.
pub fn compute(input: &IcsInput) -> Ics {
    let sinusoid = Sinusoid::new(input);
    let lines = PinLine::all(input);
    let chains = [0, 1, 2].map(|i| FaceChains::new(&input.faces[i], &lines[i]));
    let critical = delta_star::delta_star(&sinusoid, &lines, &chains);
    Ics {
        delta0: sinusoid.delta0,
        delta_star: critical.delta,
        theta0: sinusoid.theta0,
        sinusoid,
        lines,
        chains,
        critical,
    }
}

impl Ics {
    /// Whether θ is in the closed range of orientations at δ (E(δ, θ) ≥ −1e-9).
    pub fn range_contains(&self, theta: f64, delta: f64) -> bool {
        self.sinusoid.contains(theta, delta)
    }

    /// The range of orientations at δ.
    pub fn range(&self, delta: f64) -> OrientationRange {
        self.sinusoid.range(delta)
    }

    /// N_i(θ) = (cos(θ + α_i), sin(θ + α_i)) for the three pins ((0, 0) for a horizontal
    /// face).
    pub fn edge_normals(&self, theta: f64) -> [[f64; 2]; 3] {
        self.lines.map(|l| l.normal(theta))
    }

    /// y_i = (q_i, r_i)·N_i + e_i − d_i δ, so that C_i(x, y, θ, δ) ≥ 0 ⇔ (x, y)·N_i ≥ y_i:
    /// the slice T(δ, θ) is {(x, y) : (x, y)·N_i ≥ y_i, i = 1, 2, 3}. For a horizontal face
    /// N_i = 0 and y_i = c_i + h_i − δ.
    pub fn thresholds(&self, theta: f64, delta: f64) -> [f64; 3] {
        self.lines.map(|l| l.threshold(theta, delta))
    }

    /// C_i(x, y, θ, δ) of the three pins (C_i/d_i for a horizontal face).
    pub fn contacts(&self, x: f64, y: f64, theta: f64, delta: f64) -> [f64; 3] {
        self.lines.map(|l| l.contact(x, y, theta, delta))
    }

    /// Whether the pose is in the closed region V(δ) with θ in range:
    /// `range_contains(θ, δ)` and C_i ≥ −[`POSE_EPS`] for i = 1, 2, 3.
    pub fn contains_pose(&self, x: f64, y: f64, theta: f64, delta: f64) -> bool {
        self.range_contains(theta, delta)
            && self
                .contacts(x, y, theta, delta)
                .iter()
                .all(|&c| c >= -POSE_EPS)
    }

    /// The region of the same grasp with every pin moved by (dq, dr). Because
    /// Σ μ_i (a_i, b_i)/l_i = 0, C and S of eq. (6) do not change, nor do the pin
    /// differences of eq. (11): δ0, θ0, the range and δ* are shift invariant, and only the
    /// thresholds move, y_i ↦ y_i + (dq, dr)·N_i (x0, y0 move by (dq, dr)).
    pub fn shifted(&self, dq: f64, dr: f64) -> Ics {
        let mut out = self.clone();
        for l in &mut out.lines {
            l.q += dq;
            l.r += dr;
        }
        out
    }
}
