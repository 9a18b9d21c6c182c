//! The smallest pose change that removes every penetration, to first order: a QP with
//! three unknowns solved by clarabel.
//!
//! Unknowns z = (Δc_u, Δc_v, R·Δθ): the move of the part's (u, v) centroid c and its
//! turn about c, scaled by the part's radius R so that all three are lengths and
//! "smallest" weighs a turn by how far it moves the part's rim. A point p of the part
//! (gripper frame) moves by dp = (Δc_u − Δθ (p_y − c_y), Δc_v + Δθ (p_x − c_x), 0); the
//! gap of a contact with unit normal n (part → pin) changes by −n·dp. So each contact
//! gives a·z ≤ gap with a = (n_x, n_y, (n_y (p_x − c_x) − n_x (p_y − c_y)) / R), and
//! the trust region |z_i| ≤ T keeps the step where the linearization holds.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

use super::gaps::Contact;

/// What the QP found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Projection {
    /// The pose change: (Δc_u, Δc_v, Δθ) (mm, mm, rad).
    Move([f64; 3]),
    /// No pose change (within the trust region, when one is given) removes every
    /// penetration.
    Infeasible,
}

/// The smallest change of the part's pose that makes every linearized gap ≥ 0, with
/// the centroid `c` (gripper frame), the part's radius `radius` and, when `trust` is
/// given, each of z's components bounded by it (mm).
pub fn project(contacts: &[Contact], c: [f64; 2], radius: f64, trust: Option<f64>) -> Projection {
    let radius = radius.max(1e-9);
    let mut rows: Vec<[f64; 3]> = Vec::with_capacity(contacts.len() + 6);
    let mut rhs = Vec::with_capacity(contacts.len() + 6);
    for k in contacts {
        let [nx, ny, _] = k.normal;
        let (px, py) = (k.point[0] - c[0], k.point[1] - c[1]);
        let a = [nx, ny, (ny * px - nx * py) / radius];
        // A contact the plane of motion cannot relieve (a face normal to the plate
        // under a vertical push) makes the QP infeasible whatever the solver's tolerance.
        if a.iter().map(|x| x * x).sum::<f64>() < 1e-20 {
            if k.gap < 0.0 {
                return Projection::Infeasible;
            }
            continue;
        }
        rows.push(a);
        rhs.push(k.gap);
    }
    if let Some(t) = trust {
        for i in 0..3 {
            for sign in [1.0, -1.0] {
                let mut r = [0.0; 3];
                r[i] = sign;
                rows.push(r);
                rhs.push(t);
            }
        }
    }
    if rows.is_empty() {
        return Projection::Move([0.0; 3]);
    }
    let a = dense_to_csc(&rows);
    let p = CscMatrix::new(3, 3, vec![0, 1, 2, 3], vec![0, 1, 2], vec![1.0; 3]);
    let cones = [SupportedConeT::NonnegativeConeT(rows.len())];
    let Ok(settings) = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(200)
        .build()
    else {
        return Projection::Infeasible;
    };
    let Ok(mut solver) = DefaultSolver::new(&p, &[0.0; 3], &a, &rhs, &cones, settings) else {
        return Projection::Infeasible;
    };
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            let z = &solver.solution.x;
            Projection::Move([z[0], z[1], z[2] / radius])
        }
        _ => Projection::Infeasible,
    }
}

fn dense_to_csc(rows: &[[f64; 3]]) -> CscMatrix<f64> {
    let mut colptr = vec![0usize];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for c in 0..3 {
        for (r, row) in rows.iter().enumerate() {
            if row[c] != 0.0 {
                rowval.push(r);
                nzval.push(row[c]);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(rows.len(), 3, colptr, rowval, nzval)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contact(point: [f64; 2], normal: [f64; 2], gap: f64) -> Contact {
        Contact {
            pin: (0, 0),
            face: 0,
            gap,
            point: [point[0], point[1], 0.0],
            normal: [normal[0], normal[1], 0.0],
        }
    }

    #[test]
    fn one_push_through_the_centroid_moves_the_part_straight_back() {
        // A pin 0.2 mm into a wall at x = 5 (normal +x, part → pin): the part moves
        // 0.2 mm in −x and does not turn.
        let z = project(
            &[contact([5.0, 0.0], [1.0, 0.0], -0.2)],
            [0.0, 0.0],
            5.0,
            None,
        );
        let Projection::Move([dx, dy, dt]) = z else {
            panic!("{z:?}")
        };
        assert!(
            (dx + 0.2).abs() < 1e-6 && dy.abs() < 1e-6 && dt.abs() < 1e-7,
            "{z:?}"
        );
    }

    #[test]
    fn an_off_centre_push_is_shared_between_sliding_and_turning() {
        // Normal +x at (5, 5): a = (1, 0, −5/R); with R = 5, z = −0.2·a/|a|² spreads
        // the move equally over Δc_u and R·Δθ.
        let z = project(
            &[contact([5.0, 5.0], [1.0, 0.0], -0.2)],
            [0.0, 0.0],
            5.0,
            None,
        );
        let Projection::Move([dx, _, dt]) = z else {
            panic!("{z:?}")
        };
        assert!((dx + 0.1).abs() < 1e-6, "{z:?}");
        assert!((dt * 5.0 - 0.1).abs() < 1e-6, "{z:?}");
    }

    #[test]
    fn opposed_pushes_are_infeasible() {
        let ks = [
            contact([5.0, 0.0], [1.0, 0.0], -0.1),
            contact([-5.0, 0.0], [-1.0, 0.0], -0.1),
        ];
        assert_eq!(project(&ks, [0.0, 0.0], 5.0, None), Projection::Infeasible);
        // A vertical push on a horizontal face: nothing in the plane helps.
        let down = [Contact {
            normal: [0.0, 0.0, 1.0],
            ..contact([1.0, 1.0], [0.0, 0.0], -0.01)
        }];
        assert_eq!(
            project(&down, [0.0, 0.0], 5.0, None),
            Projection::Infeasible
        );
    }

    #[test]
    fn the_trust_region_bounds_the_move() {
        let z = project(
            &[contact([5.0, 0.0], [1.0, 0.0], -2.0)],
            [0.0, 0.0],
            5.0,
            Some(0.5),
        );
        assert_eq!(z, Projection::Infeasible);
    }
}
