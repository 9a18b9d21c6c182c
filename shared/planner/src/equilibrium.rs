//! Step (1) of the planner (section 2.2.1): the μ test, the equilibrium feasibility LP
//! and the projection of the equilibrium polytope onto each pin face (clarabel).
//!
//! Unknowns: the three grown contact points `(u_i, v_i)`. Constraints: each point in
//! its grown face; the vertical moment balances, `Σ (μ_i/l_i)(b_i u_i − a_i v_i) = 0`;
//! the centre of pressure `c = (M_v, −M_u)` with `M = Σ μ_i p_i × n_i` lies in the
//! support polygon. Eliminating the support weights λ this way gives the paper's
//! 5-dimensional polytope as a polytope in the 6 contact coordinates.

use crate::prepared::PinFace;
use crate::spanning::spans;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use pingrip_geometry::polygon::ConvexPolygon;

/// Number of LPs solved (for benchmarks and diagnostics).
pub static LP_COUNT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// Outward margin added to a computed projection so solver error never loses a grasp
/// (grid units).
pub const PROJECTION_SLACK: f64 = 1e-6;

/// μ with `n = −Σ μ_i n_i`, `n = (0,0,1)`, if all three are strictly positive.
///
/// With `p_i = (a_i, b_i)` and `w_i = μ_i / l_i` the condition reads `Σ w_i = 1`,
/// `Σ w_i p_i = 0`: the `w_i` are the barycentric coordinates of the origin in the
/// triangle of the three points, and μ exists exactly when the origin is strictly
/// inside. That is decided on the directions of the points ([`spans`]), which stays
/// sound where CAD parts are degenerate (mirrored faces, faces parallel to the bottom),
/// and μ then comes from the barycentric coordinates.
pub fn positive_mu(faces: [&PinFace; 3]) -> Option<[f64; 3]> {
    let p = faces.map(|f| [f.a, f.b]);
    if !spans(p) {
        return None;
    }
    let cross = |a: [f64; 2], b: [f64; 2]| a[0] * b[1] - a[1] * b[0];
    let w = [cross(p[1], p[2]), cross(p[2], p[0]), cross(p[0], p[1])];
    let sum: f64 = w.iter().sum();
    let mu = [0, 1, 2].map(|i| w[i] / sum * faces[i].l);
    mu.iter().all(|&x| x.is_finite() && x > 0.0).then_some(mu)
}

/// The linear map from the six contact coordinates to the centre of pressure, and the
/// vertical-moment row: `cop = G·z + g0`, `moment_w = m·z`.
#[derive(Debug, Clone)]
pub struct EquilibriumMap {
    /// Rows of the centre-of-pressure map (u then v).
    pub g: [[f64; 6]; 2],
    /// Constant part of the centre of pressure.
    pub g0: [f64; 2],
    /// Vertical moment row.
    pub m: [f64; 6],
}

impl EquilibriumMap {
    /// Builds the map for three faces and their μ.
    pub fn new(faces: [&PinFace; 3], mu: [f64; 3]) -> Self {
        let mut g = [[0.0; 6]; 2];
        let mut g0 = [0.0; 2];
        let mut m = [0.0; 6];
        for (i, f) in faces.iter().enumerate() {
            let k = mu[i] / f.l;
            let (a, b, c) = (f.a, f.b, f.c);
            // c_u = M_v = Σ k ((a u + b v + c) a + u)
            g[0][2 * i] += k * (a * a + 1.0);
            g[0][2 * i + 1] += k * a * b;
            g0[0] += k * c * a;
            // c_v = −M_u = Σ k (v + (a u + b v + c) b)
            g[1][2 * i] += k * a * b;
            g[1][2 * i + 1] += k * (b * b + 1.0);
            g0[1] += k * c * b;
            m[2 * i] = k * b;
            m[2 * i + 1] = -k * a;
        }
        EquilibriumMap { g, g0, m }
    }

    /// Centre of pressure for contact coordinates `z`.
    pub fn cop(&self, z: &[f64; 6]) -> [f64; 2] {
        let dot = |r: &[f64; 6]| r.iter().zip(z).map(|(a, b)| a * b).sum::<f64>();
        [dot(&self.g[0]) + self.g0[0], dot(&self.g[1]) + self.g0[1]]
    }
}

/// The equilibrium polytope of one quadruple as a clarabel LP.
pub struct EquilibriumLp {
    solver: DefaultSolver<f64>,
    /// The constraint rows `rows·z (=|<=) rhs`, the equality first.
    rows: Vec<[f64; 6]>,
    rhs: Vec<f64>,
}

impl std::fmt::Debug for EquilibriumLp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("EquilibriumLp")
    }
}

fn settings() -> DefaultSettings<f64> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .presolve_enable(false)
        .max_iter(100)
        .build()
        .expect("static clarabel settings are valid")
}

fn dense_to_csc<const N: usize>(rows: &[[f64; N]]) -> CscMatrix<f64> {
    let mut colptr = vec![0usize];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for c in 0..N {
        for (r, row) in rows.iter().enumerate() {
            if row[c] != 0.0 {
                rowval.push(r);
                nzval.push(row[c]);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(rows.len(), N, colptr, rowval, nzval)
}

impl EquilibriumLp {
    /// Builds the LP for the support polygon and three faces.
    pub fn new(support: &ConvexPolygon, faces: [&PinFace; 3], map: &EquilibriumMap) -> Self {
        let mut rows: Vec<[f64; 6]> = vec![map.m];
        let mut rhs = vec![0.0];
        for (i, f) in faces.iter().enumerate() {
            for (n, c) in f.polygon.halfplanes() {
                let mut r = [0.0; 6];
                r[2 * i] = n[0];
                r[2 * i + 1] = n[1];
                rows.push(r);
                rhs.push(c);
            }
        }
        for (n, c) in support.halfplanes() {
            let mut r = [0.0; 6];
            for (k, rk) in r.iter_mut().enumerate() {
                *rk = n[0] * map.g[0][k] + n[1] * map.g[1][k];
            }
            rows.push(r);
            rhs.push(c - n[0] * map.g0[0] - n[1] * map.g0[1]);
        }
        let a = dense_to_csc(&rows);
        let p = CscMatrix::zeros((6, 6));
        let cones = [
            SupportedConeT::ZeroConeT(1),
            SupportedConeT::NonnegativeConeT(rows.len() - 1),
        ];
        let solver = DefaultSolver::new(&p, &[0.0; 6], &a, &rhs, &cones, settings())
            .expect("equilibrium LP dimensions are consistent");
        EquilibriumLp { solver, rows, rhs }
    }

    /// The L∞ distance from `p` to the projection of the polytope on face `i`'s plane:
    /// `min t` with `|z_i − p|∞ <= t` over the polytope (its own LP, well conditioned
    /// where the projection has sharp corners); `None` when the polytope is empty.
    pub fn distance(&self, i: usize, p: [f64; 2]) -> Option<f64> {
        LP_COUNT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let mut rows: Vec<[f64; 7]> = self
            .rows
            .iter()
            .map(|r| [r[0], r[1], r[2], r[3], r[4], r[5], 0.0])
            .collect();
        let mut rhs = self.rhs.clone();
        for (k, sign) in [(0, 1.0), (1, 1.0), (0, -1.0), (1, -1.0)] {
            // sign·(z_ik − p_k) − t <= 0
            let mut r = [0.0; 7];
            r[2 * i + k] = sign;
            r[6] = -1.0;
            rows.push(r);
            rhs.push(sign * p[k]);
        }
        let a = dense_to_csc(&rows);
        let cones = [
            SupportedConeT::ZeroConeT(1),
            SupportedConeT::NonnegativeConeT(rows.len() - 1),
        ];
        let mut q = [0.0; 7];
        q[6] = 1.0;
        let mut solver =
            DefaultSolver::new(&CscMatrix::zeros((7, 7)), &q, &a, &rhs, &cones, settings())
                .expect("distance LP dimensions are consistent");
        solver.solve();
        matches!(
            solver.solution.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        )
        .then(|| solver.solution.x[6].max(0.0))
    }

    /// Maximises `q·z`; the maximiser, or `None` when the polytope is empty.
    fn maximise(&mut self, q: [f64; 6]) -> Option<[f64; 6]> {
        LP_COUNT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let neg: Vec<f64> = q.iter().map(|x| -x).collect();
        self.solver.update_q(&neg).ok()?;
        self.solver.solve();
        match self.solver.solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {
                let x = &self.solver.solution.x;
                Some([x[0], x[1], x[2], x[3], x[4], x[5]])
            }
            _ => None,
        }
    }

    /// Whether the polytope has a point (and one of them).
    pub fn feasible(&mut self) -> Option<[f64; 6]> {
        self.maximise([0.0; 6])
    }

    /// The projection of the polytope on the `(u_i, v_i)` plane of face `i`, by
    /// support-function refinement: exact up to the LP tolerance, then widened by
    /// [`PROJECTION_SLACK`].
    pub fn project(&mut self, i: usize) -> ConvexPolygon {
        let dir = |d: [f64; 2]| {
            let mut q = [0.0; 6];
            q[2 * i] = d[0];
            q[2 * i + 1] = d[1];
            q
        };
        let mut pts: Vec<[f64; 2]> = Vec::new();
        for d in [[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]] {
            if let Some(z) = self.maximise(dir(d)) {
                pts.push([z[2 * i], z[2 * i + 1]]);
            }
        }
        let mut hull = ConvexPolygon::hull_of(&pts);
        let mut confirmed: Vec<([f64; 2], f64)> = Vec::new();
        for _ in 0..64 {
            let mut added = false;
            for (n, c) in hull.halfplanes() {
                if confirmed.iter().any(|(m, k)| {
                    (m[0] - n[0]).abs() + (m[1] - n[1]).abs() < 1e-9 && (k - c).abs() < 1e-9
                }) {
                    continue;
                }
                let Some(z) = self.maximise(dir(n)) else {
                    continue;
                };
                let p = [z[2 * i], z[2 * i + 1]];
                if n[0] * p[0] + n[1] * p[1] > c + 1e-7 {
                    pts.push(p);
                    added = true;
                } else {
                    confirmed.push((n, c));
                }
            }
            if !added {
                break;
            }
            hull = ConvexPolygon::hull_of(&pts);
        }
        if hull.pts.len() < 3 {
            // A segment or a point: keep a thin box around it.
            let Some((lo, hi)) = hull.bounds() else {
                return hull;
            };
            let s = PROJECTION_SLACK;
            return ConvexPolygon::new(vec![
                [lo[0] - s, lo[1] - s],
                [hi[0] + s, lo[1] - s],
                [hi[0] + s, hi[1] + s],
                [lo[0] - s, hi[1] + s],
            ]);
        }
        hull.offset(PROJECTION_SLACK)
    }
}
