//! A from-scratch Lemma 1 enumerator (docs/CONVENTIONS.md, "The Lemma 1 test"),
//! sharing no code with the planner: every bottom (hull facet), every unordered
//! triple of faces pointing up, every pin-position triple on the K×K plate and every
//! height combination within H levels; θ = α + π from eq. (6), (x, y, δ) from the three
//! tangency conditions, the tangent points strictly inside their faces and the centre
//! of pressure strictly inside the support (margin 1e-9, in the (u, v) projection as the
//! planner measures it). The result is the set of canonical keys (docs/CONVENTIONS.md,
//! "Canonical identity of a grasp"), so that
//! it can be compared with the planner's (completeness, not only soundness).

use super::geom;
use nalgebra::{Matrix3, Vector3};
use pingrip_geometry::Part;
use pingrip_planner::CanonicalKey;
use pingrip_planner::{Gripper, PreparedPart};

type V = Vector3<f64>;

/// Strictness margin of the in-face and centre-of-pressure tests (grid units).
const MARGIN: f64 = 1e-9;

/// A face that can take a pin, in the object frame of one bottom.
struct UpFace {
    /// The polygon (object frame), counter-clockwise seen from outside.
    poly: Vec<V>,
    /// Outward unit normal.
    n: V,
    /// `n · centroid`: the plane is `n · p = offset`.
    offset: f64,
}

/// Signed distance of `(u, v)` inside the projection of the polygon (its projection is
/// counter-clockwise seen from +w since the face points up).
fn margin_2d(p: [f64; 2], poly: &[V]) -> f64 {
    let flat: Vec<V> = poly.iter().map(|v| V::new(v.x, v.y, 0.0)).collect();
    geom::polygon_margin(&V::new(p[0], p[1], 0.0), &flat, &V::z())
}

fn quantise(x: f64) -> i64 {
    (x * 1e6).round() as i64
}

/// Canonical keys of every Lemma-1 grasp of `part` (sorted, with duplicates kept).
pub fn lemma1_keys(part: &Part, prep: &PreparedPart, grip: &Gripper) -> Vec<CanonicalKey> {
    let rho = grip.pin_radius / grip.pitch;
    let step = grip.height_step / grip.pitch;
    let k = grip.grid as i64;
    let top = grip.height_levels as i64 - 1;
    let mut keys = Vec::new();
    for (b, facet) in part.hull.iter().enumerate() {
        let frame = &prep.bottoms[b].frame;
        let verts: Vec<V> = part.vertices.iter().map(|p| frame.to_object(p)).collect();
        let support = geom::hull_2d(&facet.vertices.iter().map(|&v| verts[v]).collect::<Vec<_>>());
        let faces: Vec<UpFace> = part
            .faces
            .iter()
            .filter_map(|f| {
                let poly: Vec<V> = f.vertices.iter().map(|&v| verts[v]).collect();
                let n = geom::newell_normal(&poly);
                let centroid = poly.iter().sum::<V>() / poly.len() as f64;
                (n.z > 1e-9).then(|| {
                    let offset = n.dot(&centroid);
                    UpFace { poly, n, offset }
                })
            })
            .collect();
        let normal = facet.normal.map(quantise);
        let nf = faces.len();
        for i in 0..nf {
            for j in i + 1..nf {
                for l in j + 1..nf {
                    let tri = [&faces[i], &faces[j], &faces[l]];
                    quadruple(tri, rho, step, k, top, &support, |pins| {
                        let pins = pins.map(|(q, r, h, t): (i64, i64, i64, V)| {
                            let c = frame.to_mesh(&t);
                            (q, r, h, [c.x, c.y, c.z].map(quantise))
                        });
                        let (mq, mr, mh) = (
                            pins.iter().map(|p| p.0).min().unwrap_or(0),
                            pins.iter().map(|p| p.1).min().unwrap_or(0),
                            pins.iter().map(|p| p.2).min().unwrap_or(0),
                        );
                        let mut out = pins.map(|p| {
                            ((p.0 - mq) as i32, (p.1 - mr) as i32, (p.2 - mh) as i32, p.3)
                        });
                        out.sort_unstable();
                        keys.push(CanonicalKey {
                            normal: [normal.x, normal.y, normal.z],
                            pins: out,
                        });
                    });
                }
            }
        }
    }
    keys.sort_unstable();
    keys
}

/// Every grasp of one bottom and face triple: `found` gets, per pin, (q, r, h, tangent
/// point in the object frame), pin 1 at (0, 0) with h = 0.
fn quadruple(
    f: [&UpFace; 3],
    rho: f64,
    step: f64,
    k: i64,
    top: i64,
    support: &[V],
    mut found: impl FnMut([(i64, i64, i64, V); 3]),
) {
    // μ with n = −Σ μ_i n_i for the inward normals n_i = −f_i.n, n = (0, 0, 1).
    let inward = Matrix3::from_columns(&[-f[0].n, -f[1].n, -f[2].n]);
    let Some(mu) = inward.lu().solve(&V::new(0.0, 0.0, -1.0)) else {
        return;
    };
    if !mu.iter().all(|&m| m.is_finite() && m > 1e-12) {
        return;
    }
    let mm = 1.0 / (1.0 + mu.sum());
    // Inward normal (a, b, −1)/l: a = −n.x/n.z, b = −n.y/n.z, l = 1/n.z.
    let grad = f.map(|x| (-x.n.x / x.n.z, -x.n.y / x.n.z, 1.0 / x.n.z));
    let m = k - 1;
    for r2 in -m..=m {
        for q2 in -m..=m {
            if (q2, r2) == (0, 0) {
                continue;
            }
            for r3 in r2.max(0) - m..=r2.min(0) + m {
                for q3 in q2.max(0) - m..=q2.min(0) + m {
                    if (q3, r3) == (0, 0) || (q3, r3) == (q2, r2) {
                        continue;
                    }
                    let pos = [(0, 0), (q2, r2), (q3, r3)];
                    positions(f, mu, mm, grad, pos, rho, step, top, support, &mut found);
                }
            }
        }
    }
}

#[allow(clippy::too_many_arguments)] // the fixed data of one quadruple, passed down once
fn positions(
    f: [&UpFace; 3],
    mu: V,
    mm: f64,
    grad: [(f64, f64, f64); 3],
    pos: [(i64, i64); 3],
    rho: f64,
    step: f64,
    top: i64,
    support: &[V],
    found: &mut impl FnMut([(i64, i64, i64, V); 3]),
) {
    let (mut cc, mut ss) = (0.0, 0.0);
    for i in 0..3 {
        let (a, b, l) = grad[i];
        let (q, r) = (pos[i].0 as f64, pos[i].1 as f64);
        cc += mu[i] / l * (a * q + b * r);
        ss += mu[i] / l * (-b * q + a * r);
    }
    if cc.hypot(ss) < 1e-12 {
        return;
    }
    let theta = ss.atan2(cc) + std::f64::consts::PI;
    let (sn, cs) = theta.sin_cos();
    // Object-frame point of gripper point (X, Y): Rz(−θ)(X − x, Y − y).
    let to_obj = |x: f64, y: f64| [cs * x + sn * y, -sn * x + cs * y];
    // Tangency n·(p_i) = offset + ρ with p_i = (Rz(−θ)(q_i − t), δ − h_i·step).
    let mut a = Matrix3::zeros();
    let mut rhs0 = V::zeros();
    for i in 0..3 {
        let n = f[i].n;
        let rn = [cs * n.x - sn * n.y, sn * n.x + cs * n.y]; // Rz(θ)·n_xy
        a[(i, 0)] = -rn[0];
        a[(i, 1)] = -rn[1];
        a[(i, 2)] = n.z;
        let qo = to_obj(pos[i].0 as f64, pos[i].1 as f64);
        rhs0[i] = f[i].offset + rho - qo[0] * n.x - qo[1] * n.y;
    }
    let Some(inv) = a.try_inverse() else {
        return;
    };
    for h2 in -top..=top {
        for h3 in -top..=top {
            if 0.max(h2).max(h3) - 0.min(h2).min(h3) > top {
                continue;
            }
            let h = [0, h2, h3];
            let rhs = rhs0 + V::from_fn(|i, _| h[i] as f64 * step * f[i].n.z);
            let xyd = inv * rhs;
            let mut tangent = [V::zeros(); 3];
            let mut inside = true;
            for i in 0..3 {
                let uv = to_obj(pos[i].0 as f64 - xyd.x, pos[i].1 as f64 - xyd.y);
                let centre = V::new(uv[0], uv[1], xyd.z - h[i] as f64 * step);
                tangent[i] = centre - f[i].n * rho;
                if margin_2d([tangent[i].x, tangent[i].y], &f[i].poly) <= MARGIN {
                    inside = false;
                    break;
                }
            }
            if !inside {
                continue;
            }
            // Centre of pressure of the bottom force M at (c_u, c_v, 0) balancing the
            // pin forces M μ_i (−f_i.n) at the tangent points.
            let moment: V = (0..3)
                .map(|i| tangent[i].cross(&(-f[i].n)) * (mm * mu[i]))
                .sum();
            let cop = [moment.y / mm, -moment.x / mm];
            if geom::polygon_margin(&V::new(cop[0], cop[1], 0.0), support, &V::z()) <= MARGIN {
                continue;
            }
            found(std::array::from_fn(|i| {
                (pos[i].0, pos[i].1, h[i], tangent[i])
            }));
        }
    }
}
