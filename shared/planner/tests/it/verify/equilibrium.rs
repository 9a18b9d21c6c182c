//! The 6-D wrench equilibrium of eq. (1) as a linear programme (clarabel): contact force
//! magnitudes λ >= 0, Σ λ_j (n_j ; p_j × n_j) = 0, Σ λ_j = 1, maximising the smallest
//! λ over a chosen subset of the contacts.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::Vector3;

/// One frictionless point contact: a unit force direction at a point.
#[derive(Debug, Clone, Copy)]
pub struct Contact {
    /// Application point.
    pub p: Vector3<f64>,
    /// Unit force direction (the inward normal of the body's surface).
    pub n: Vector3<f64>,
}

impl Contact {
    /// The zero-pitch wrench (n ; p × n) of section 1.2.
    pub fn wrench(&self) -> [f64; 6] {
        let m = self.p.cross(&self.n);
        [self.n.x, self.n.y, self.n.z, m.x, m.y, m.z]
    }
}

/// The equilibrium weights found.
#[derive(Debug, Clone)]
pub struct Weights {
    /// λ of every contact, in the order given, summing to one.
    pub lambda: Vec<f64>,
    /// The smallest λ over the subset that was maximised.
    pub min_of_subset: f64,
}

/// Solves `max t` s.t. equilibrium, `Σ λ = 1`, `λ >= 0`, `λ_j >= t` for `j` in `subset`.
/// `Err` names the solver status when no solution is returned.
pub fn max_min_weight(contacts: &[Contact], subset: &[usize]) -> Result<Weights, String> {
    let n = contacts.len();
    let t = n; // index of the variable t
    let (mut rows, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
    let mut push = |r: usize, c: usize, v: f64| {
        if v != 0.0 {
            rows.push(r);
            cols.push(c);
            vals.push(v);
        }
    };
    for (j, c) in contacts.iter().enumerate() {
        for (r, w) in c.wrench().iter().enumerate() {
            push(r, j, *w);
        }
        push(6, j, 1.0);
        push(7 + j, j, -1.0);
    }
    for (k, &j) in subset.iter().enumerate() {
        push(7 + n + k, j, -1.0);
        push(7 + n + k, t, 1.0);
    }
    let m = 7 + n + subset.len();
    let a = CscMatrix::new_from_triplets(m, n + 1, rows, cols, vals);
    let mut b = vec![0.0; m];
    b[6] = 1.0;
    let mut q = vec![0.0; n + 1];
    q[t] = -1.0;
    let p = CscMatrix::zeros((n + 1, n + 1));
    let cones = [
        SupportedConeT::ZeroConeT(7),
        SupportedConeT::NonnegativeConeT(n + subset.len()),
    ];
    // Presolve and equilibration off: the data are well scaled and the solve is twice as
    // fast; the default settings are the fallback when that solve does not converge.
    let mut status = SolverStatus::Unsolved;
    for fast in [true, false] {
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .presolve_enable(!fast)
            .equilibrate_enable(!fast)
            .build()
            .map_err(|e| format!("clarabel settings: {e:?}"))?;
        let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings)
            .map_err(|e| format!("clarabel setup: {e:?}"))?;
        solver.solve();
        status = solver.solution.status;
        if status == SolverStatus::Solved {
            let x = &solver.solution.x;
            return Ok(Weights {
                lambda: x[..n].to_vec(),
                min_of_subset: x[t],
            });
        }
    }
    Err(format!("equilibrium LP: {status:?}"))
}
