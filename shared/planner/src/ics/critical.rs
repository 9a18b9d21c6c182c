//! Critical sinusoids (eq. 11): the (θ, δ) at which an endpoint of E_i lies on L_j.
//!
//! # Derivation
//!
//! Write p_k = (q_k, r_k), N_k = (cos(θ + α_k), sin(θ + α_k)) and
//! N_k^⊥ = (−sin(θ + α_k), cos(θ + α_k)). The endpoint of E_i on a chain piece
//! η = f δ + g is
//!
//! t = p_i + (e_i − d_i δ) N_i + (f δ + g) N_i^⊥                                  (10)
//!
//! and it lies on L_j iff C_j(t) = (t − p_j)·N_j + d_j δ − e_j = 0. With Δ = α_j − α_i,
//! N_i·N_j = cos Δ and N_i^⊥·N_j = cos(θ + α_i) sin(θ + α_j) − sin(θ + α_i) cos(θ + α_j)
//! = sin Δ, both independent of θ, and with p_i − p_j = A_ij (cos γ, sin γ), γ = atan2(r_i − r_j, q_i − q_j),
//! (p_i − p_j)·N_j = A_ij cos(θ + α_j − γ). Hence
//!
//! C_j(t) = A_ij cos(θ + β_ij) + B_ij δ + C_ij,    β_ij = α_j − γ,
//! B_ij = d_j − d_i cos Δ + f sin Δ,   C_ij = −e_j + e_i cos Δ + g sin Δ.            (11)
//!
//! Putting a free η instead of f δ + g and solving C_j = 0 gives the parameter on L_i of
//! the vertex v_ij = L_i ∩ L_j of T(δ, θ):
//! η_ij(δ, θ) = −[A_ij cos(θ + β_ij) + (d_j − d_i cos Δ) δ + e_i cos Δ − e_j]/sin Δ,
//! so that C_j(t) = sin Δ (f δ + g − η_ij): the critical sinusoid is exactly the set where
//! the vertex v_ij crosses that endpoint of E_i, and its sign tells on which side of the
//! endpoint the vertex is. sin Δ ≠ 0 because L_i and L_j are not parallel.

use serde::{Deserialize, Serialize};

use super::line::PinLine;
use super::segments::{ChainSide, FaceChains};

/// Below this |sin Δ| two contact lines count as parallel (no vertex v_ij).
pub const PARALLEL_EPS: f64 = 1e-9;

/// The angular part A_ij cos(θ + β_ij) and the pose-independent constants of a pair.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PairTerms {
    /// A_ij = |p_i − p_j|.
    pub amplitude: f64,
    /// cos β_ij, β_ij = α_j − atan2(r_i − r_j, q_i − q_j).
    pub beta_cos: f64,
    /// sin β_ij.
    pub beta_sin: f64,
    /// cos Δ, Δ = α_j − α_i.
    pub cos: f64,
    /// sin Δ.
    pub sin: f64,
    /// d_j − d_i cos Δ (the δ coefficient without the chain slope).
    pub b0: f64,
    /// e_i cos Δ − e_j (the constant without the chain intercept).
    pub c0: f64,
}

impl PairTerms {
    /// The terms of the ordered pair (i, j) of contact lines.
    pub fn new(li: &PinLine, lj: &PinLine) -> PairTerms {
        // Δ = α_j − α_i and β = α_j − γ from the unit vectors: no trigonometry.
        let (ci, si, cj, sj) = (li.cos_alpha, li.sin_alpha, lj.cos_alpha, lj.sin_alpha);
        let cos = ci * cj + si * sj;
        let sin = sj * ci - cj * si;
        let dq = li.q - lj.q;
        let dr = li.r - lj.r;
        let amplitude = (dq * dq + dr * dr).sqrt();
        // γ = atan2(dr, dq) (0 for coincident pins, as atan2(0, 0)).
        let (cg, sg) = if amplitude > 0.0 {
            (dq / amplitude, dr / amplitude)
        } else {
            (1.0, 0.0)
        };
        PairTerms {
            amplitude,
            beta_cos: cj * cg + sj * sg,
            beta_sin: sj * cg - cj * sg,
            cos,
            sin,
            b0: lj.d - li.d * cos,
            c0: li.e * cos - lj.e,
        }
    }

    /// Whether the lines are (nearly) parallel: no vertex, no critical sinusoid.
    pub fn parallel(&self) -> bool {
        self.sin.abs() < PARALLEL_EPS || self.sin.is_nan()
    }

    /// η_ij(δ, θ): the parameter on L_i of the vertex L_i ∩ L_j.
    pub fn vertex_eta(&self, theta: f64, delta: f64) -> f64 {
        let cos = cos_plus(theta, self.beta_cos, self.beta_sin);
        -(self.amplitude * cos + self.b0 * delta + self.c0) / self.sin
    }
}

/// One critical sinusoid A_ij cos(θ + β_ij) + B_ij δ + C_ij = 0, valid for δ in the
/// piece's interval [δ_a, δ_b].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CriticalSinusoid {
    /// The pin whose segment endpoint moves.
    pub i: usize,
    /// The pin whose line the endpoint reaches.
    pub j: usize,
    /// Which endpoint of E_i.
    pub side: ChainSide,
    /// Index of the piece in that chain.
    pub piece: usize,
    /// A_ij.
    pub amplitude: f64,
    /// cos β_ij.
    pub beta_cos: f64,
    /// sin β_ij.
    pub beta_sin: f64,
    /// B_ij.
    pub b: f64,
    /// C_ij.
    pub c: f64,
    /// Lower end of the piece's δ interval.
    pub delta_a: f64,
    /// Upper end of the piece's δ interval.
    pub delta_b: f64,
    /// B_ij δ_a + C_ij evaluated from the vertex η at δ_a (no cancellation on steep pieces).
    pub const_a: f64,
    /// B_ij δ_b + C_ij evaluated from the vertex η at δ_b.
    pub const_b: f64,
}

impl CriticalSinusoid {
    /// A_ij cos(θ + β_ij) + B_ij δ + C_ij = C_j at the segment endpoint.
    pub fn value(&self, theta: f64, delta: f64) -> f64 {
        self.amplitude * cos_plus(theta, self.beta_cos, self.beta_sin) + self.b * delta + self.c
    }

    /// The critical δ at θ, −(A_ij cos(θ + β_ij) + C_ij)/B_ij, or `None` when B_ij = 0
    /// (the critical set is then a union of lines θ = const).
    pub fn delta_at(&self, theta: f64) -> Option<f64> {
        if self.b == 0.0 {
            return None;
        }
        let d = -(self.amplitude * cos_plus(theta, self.beta_cos, self.beta_sin) + self.c) / self.b;
        d.is_finite().then_some(d)
    }

    /// The orientations at which the curve passes through the piece end δ_a (`false`) or
    /// δ_b (`true`): the solutions of A_ij cos(θ + β_ij) = −(B_ij δ_end + C_ij).
    pub fn thetas_at_end(&self, upper_end: bool) -> impl Iterator<Item = f64> {
        let k = if upper_end {
            self.const_b
        } else {
            self.const_a
        };
        solve_cos_dir(self.amplitude, [self.beta_cos, self.beta_sin], -k).map(dir_angle)
    }
}

/// The critical sinusoids of a grasp, inline up to 24 (six pairs of triangles' chains):
/// computing δ* allocates nothing for them.
pub type CriticalSet = smallvec::SmallVec<[CriticalSinusoid; 24]>;

/// All critical sinusoids of a grasp: six ordered pairs × the pieces of both chains of
/// E_i. Pairs of (nearly) parallel lines and horizontal faces contribute none.
pub fn critical_sinusoids(lines: &[PinLine; 3], chains: &[FaceChains; 3]) -> CriticalSet {
    let mut out = CriticalSet::new();
    for i in 0..3 {
        for j in 0..3 {
            if i == j || lines[i].horizontal || lines[j].horizontal {
                continue;
            }
            let t = PairTerms::new(&lines[i], &lines[j]);
            if t.parallel() {
                continue;
            }
            for side in [ChainSide::Lower, ChainSide::Upper] {
                for (piece, p) in chains[i].chain(side).iter().enumerate() {
                    out.push(CriticalSinusoid {
                        i,
                        j,
                        side,
                        piece,
                        amplitude: t.amplitude,
                        beta_cos: t.beta_cos,
                        beta_sin: t.beta_sin,
                        b: t.b0 + p.f * t.sin,
                        c: t.c0 + p.g * t.sin,
                        delta_a: p.delta_a,
                        delta_b: p.delta_b,
                        const_a: t.b0 * p.delta_a + t.c0 + p.eta_a * t.sin,
                        const_b: t.b0 * p.delta_b + t.c0 + p.eta_b * t.sin,
                    });
                }
            }
        }
    }
    out
}

/// The solutions of `amp`·cos(θ + φ) = `rhs` as unit vectors (cos θ, sin θ), given
/// (cos φ, sin φ): none if |rhs| > amp, one double root when |rhs| = amp. No angle is
/// evaluated, so that a candidate can be tested (and usually rejected) before its θ is
/// needed ([`dir_angle`] gives θ ∈ (−π, π]).
pub fn solve_cos_dir(amp: f64, phase: [f64; 2], rhs: f64) -> impl Iterator<Item = [f64; 2]> {
    let mut out = [None, None];
    if amp > 0.0 && rhs.is_finite() && rhs.abs() <= amp {
        let k = (rhs / amp).clamp(-1.0, 1.0);
        let s = (1.0 - k * k).max(0.0).sqrt();
        let [pc, ps] = phase;
        // θ = ±w − φ with cos w = k, sin w = s.
        let plus = [k * pc + s * ps, s * pc - k * ps];
        let minus = [k * pc - s * ps, -s * pc - k * ps];
        out = [Some(plus), (s > 0.0).then_some(minus)];
    }
    out.into_iter().flatten()
}

/// The angle in (−π, π] of a unit vector (cos θ, sin θ).
pub fn dir_angle(dir: [f64; 2]) -> f64 {
    super::sinusoid::wrap_angle(dir[1].atan2(dir[0]))
}

/// cos(θ + β) from cos β and sin β.
fn cos_plus(theta: f64, cos_b: f64, sin_b: f64) -> f64 {
    let (s, c) = theta.sin_cos();
    c * cos_b - s * sin_b
}
