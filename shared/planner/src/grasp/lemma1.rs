//! The exact test of Lemma 1 for one pin-position triple and one height combination
//! (docs/CONVENTIONS.md, "The Lemma 1 test").

use crate::equilibrium::EquilibriumMap;
use crate::prepared::PinFace;
use nalgebra::{Matrix3, Vector3};
use pingrip_geometry::polygon::Edges;

/// Strictness margin of the in-face and centre-of-pressure tests (grid units).
pub const MARGIN: f64 = 1e-9;

/// What is fixed once the pin positions are: θ0, the rotated gradients and the inverse
/// of the system (9).
#[derive(Debug, Clone)]
pub struct Orientation {
    /// θ0 = α + π.
    pub theta: f64,
    /// Pin positions (pin 1 at the origin).
    pub q: [[f64; 2]; 3],
    /// Rotated gradients `(a_i', b_i')`.
    pub grad: [[f64; 2]; 3],
    /// `(x, y, δ) = inv · rhs`.
    pub inv: Matrix3<f64>,
    /// Constant part of the right-hand side of (9) (heights 0).
    pub rhs0: Vector3<f64>,
}

/// θ0 = α + π for pins at `q` (eq. 6); `None` when A = 0 or (9) is singular.
pub fn orientation(faces: [&PinFace; 3], mu: [f64; 3], q: [[f64; 2]; 3]) -> Option<Orientation> {
    let (mut c, mut s) = (0.0, 0.0);
    for i in 0..3 {
        let k = mu[i] / faces[i].l;
        c += k * (faces[i].a * q[i][0] + faces[i].b * q[i][1]);
        s += k * (-faces[i].b * q[i][0] + faces[i].a * q[i][1]);
    }
    if c.hypot(s) < 1e-12 {
        return None;
    }
    let theta = s.atan2(c) + std::f64::consts::PI;
    let (sn, cs) = theta.sin_cos();
    let grad = faces.map(|f| [cs * f.a - sn * f.b, sn * f.a + cs * f.b]);
    let m = Matrix3::from_fn(|i, j| if j < 2 { grad[i][j] } else { 1.0 });
    let inv = m.try_inverse()?;
    if !inv.iter().all(|x| x.is_finite()) {
        return None;
    }
    let rhs0 = Vector3::from_fn(|i, _| faces[i].c + grad[i][0] * q[i][0] + grad[i][1] * q[i][1]);
    Some(Orientation {
        theta,
        q,
        grad,
        inv,
        rhs0,
    })
}

/// A combination that passed Lemma 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution {
    /// Object position (x, y) and jaw separation δ (grid units, pin 1 at the origin,
    /// heights as given).
    pub xyd: [f64; 3],
    /// Pin centres in the object frame.
    pub centres: [[f64; 3]; 3],
    /// Centre of pressure on the support.
    pub cop: [f64; 2],
}

/// Why a combination failed Lemma 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Failure {
    /// A pin centre is not strictly inside its grown face.
    Face,
    /// The centre of pressure is not strictly inside the support.
    Cop,
}

/// Tests heights `h` (lengths, grid units) for the orientation `o`: solves (9), checks
/// every pin strictly inside its grown face and the centre of pressure strictly inside
/// the support.
pub fn check(
    faces: [&PinFace; 3],
    support: &Edges,
    map: &EquilibriumMap,
    o: &Orientation,
    h: [f64; 3],
) -> Result<Solution, Failure> {
    let rhs = o.rhs0 + Vector3::new(h[0], h[1], h[2]);
    let xyd = o.inv * rhs;
    let (sn, cs) = o.theta.sin_cos();
    let mut z = [0.0; 6];
    let mut centres = [[0.0; 3]; 3];
    for i in 0..3 {
        let dx = o.q[i][0] - xyd.x;
        let dy = o.q[i][1] - xyd.y;
        // Rot(−θ)·(q_i − t)
        let u = cs * dx + sn * dy;
        let v = -sn * dx + cs * dy;
        if faces[i].edges.inside_distance([u, v]) <= MARGIN {
            return Err(Failure::Face);
        }
        z[2 * i] = u;
        z[2 * i + 1] = v;
        centres[i] = [u, v, xyd.z - h[i]];
    }
    let cop = map.cop(&z);
    if support.inside_distance(cop) <= MARGIN {
        return Err(Failure::Cop);
    }
    Ok(Solution {
        xyd: [xyd.x, xyd.y, xyd.z],
        centres,
        cop,
    })
}
