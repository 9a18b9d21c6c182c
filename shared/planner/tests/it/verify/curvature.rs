//! Second-order immobility (section 1.2, eq. (2); section 2.1.3): the first-order free
//! motions (null space of the contact matrix, nalgebra SVD), the relative curvature form
//! of the pin contacts and its eigenvalues on those motions (faer).

use super::equilibrium::Contact;
use nalgebra::{DMatrix, Matrix3, Vector3};

/// Relative threshold on singular values of the contact matrix for the null space.
const NULL_TOL: f64 = 1e-8;

/// `[a×]`, the matrix of `x ↦ a × x`.
pub fn cross_matrix(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// 𝒦 = Σ λ_i {([n_i×]ᵀ[p_i×])^S − ρ [n_i×]ᵀ[n_i×]} over the pin contacts (eq. (2)).
pub fn curvature_form(pins: &[Contact], lambda: &[f64], rho: f64) -> Matrix3<f64> {
    let mut k = Matrix3::zeros();
    for (c, l) in pins.iter().zip(lambda) {
        let (nx, px) = (cross_matrix(&c.n), cross_matrix(&c.p));
        let a = nx.transpose() * px;
        k += (0.5 * (a + a.transpose()) - rho * nx.transpose() * nx) * *l;
    }
    k
}

/// The first-order free motions: an orthonormal basis (columns, twists `(v ; ω)`) of the
/// twists with `w_i · twist = 0` for every contact wrench, and the singular values.
pub fn free_motions(contacts: &[Contact]) -> (Vec<[f64; 6]>, Vec<f64>) {
    let rows: Vec<[f64; 6]> = contacts.iter().map(|c| c.wrench()).collect();
    // Pad to at least 6 rows so that the SVD's V is 6×6.
    let m = rows.len().max(6);
    let j = DMatrix::from_fn(m, 6, |r, c| rows.get(r).map_or(0.0, |w| w[c]));
    let svd = j.svd(false, true);
    let Some(vt) = svd.v_t else {
        return (Vec::new(), Vec::new());
    };
    let sv: Vec<f64> = svd.singular_values.iter().copied().collect();
    let smax = sv.iter().copied().fold(0.0, f64::max);
    let basis = (0..6)
        .filter(|&k| sv[k] <= NULL_TOL * smax)
        .map(|k| std::array::from_fn(|c| vt[(k, c)]))
        .collect();
    (basis, sv)
}

/// Eigenvalues (nondecreasing) of the form `ωᵀ𝒦ω` restricted to the free motions,
/// `Ωᵀ 𝒦 Ω` with `Ω` the ω parts of the orthonormal basis (faer, self-adjoint).
pub fn restricted_eigenvalues(k: &Matrix3<f64>, basis: &[[f64; 6]]) -> Result<Vec<f64>, String> {
    let om: Vec<Vector3<f64>> = basis
        .iter()
        .map(|t| Vector3::new(t[3], t[4], t[5]))
        .collect();
    let d = om.len();
    let r = faer::Mat::<f64>::from_fn(d, d, |i, j| om[i].dot(&(k * om[j])));
    r.self_adjoint_eigenvalues(faer::Side::Lower)
        .map_err(|e| format!("faer eigenvalues: {e:?}"))
}
