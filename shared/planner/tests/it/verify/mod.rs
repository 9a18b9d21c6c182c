//! An independent verifier of one grasp, from the raw mesh, in the gripper frame.
//!
//! It uses only the part's vertices, faces, triangles and hull facets, the bottom's
//! frame (`BottomFrame::to_object`) and the grasp's discrete and continuous parameters;
//! none of the planner's formulas. For a grasp it checks:
//! - the discrete parameters: pins normalised (min q = min r = min h = 0), on the K×K
//!   plate, within H levels, three distinct positions on three distinct faces;
//! - the part rests on the plate: every vertex at w >= −1e-7, the support facet's
//!   vertices at w = 0 (1e-7);
//! - every pin tip sphere, centre (q, r, δ − h·step) and radius ρ, is tangent to the
//!   plane of its face from outside (1e-7), the tangent point lies strictly inside the
//!   face polygon and is the grasp's contact point (1e-6 mm), the face points up, the
//!   planner's object-frame centre maps to the same point, and no sphere penetrates a
//!   triangle of the part (Lemma 1 ignores this: with `paper`, or in a grasp judged
//!   infeasible, a penetration is reported in the verdict instead of failing);
//! - eq. (1): the 6-D wrench equilibrium LP with the pin forces along the inward face
//!   normals and +w forces at the support vertices has a solution with every pin λ
//!   strictly positive (max–min pin λ > 1e-9); its pin λ agree with the closed form
//!   λ_i = M μ_i, and the centre of pressure lies strictly inside the support polygon
//!   (and equals the grasp's);
//! - eq. (2) and (8): the first-order free motions (null space of the contact matrix)
//!   are rotations about the vertical axis, the relative curvature form restricted to
//!   them is negative definite (eigenvalues < −1e-12), and nᵀ𝒦n equals the closed form
//!   A·M·cos(θ − α) with θ = α + π (Lemma 1 (1));
//! - physical feasibility (docs/CONVENTIONS.md): the execution offset and jaw; with
//!   `paper` the verdict is "feasible"; otherwise a feasible grasp keeps every vertex
//!   below the retracted tips, every pin shaft at >= ρ from the part and the jaw in
//!   range, and an infeasible one has a reason and really fails one of those.
//!
//! Submodules: `geom` (distances, margins), `equilibrium` (the LP), `curvature` (free
//! motions and eq. (2)), `physical` (the feasibility verdict), and `independent`, a
//! from-scratch Lemma 1 enumerator for completeness checks.

pub mod curvature;
pub mod equilibrium;
pub mod geom;
pub mod independent;

use equilibrium::Contact;
use nalgebra::{Matrix3, Point3, Vector3};
use pingrip_geometry::Part;
use pingrip_planner::CanonicalKey;
use pingrip_planner::{Grasp, Gripper, PreparedPart};

type V = Vector3<f64>;

/// Tolerance on lengths that must vanish (tangency, resting on the plate), grid units.
pub const LENGTH_TOL: f64 = 1e-7;
/// Tolerance on the contact point against the grasp's (mm).
pub const CONTACT_TOL_MM: f64 = 1e-6;
/// Smallest pin λ accepted as strictly positive.
pub const MIN_PIN_LAMBDA: f64 = 1e-9;
/// Largest eigenvalue accepted as strictly negative.
pub const MAX_EIGENVALUE: f64 = -1e-12;

/// What a grasp is checked against.
#[derive(Debug, Clone, Copy)]
pub struct Setup<'a> {
    /// The part as loaded (mm, mesh frame).
    pub part: &'a Part,
    /// The part prepared for the gripper (only the bottoms' frames are used).
    pub prep: &'a PreparedPart,
    /// The gripper.
    pub gripper: &'a Gripper,
    /// Whether the grasps were enumerated with `paper` (physical checks skipped).
    pub paper: bool,
}

/// Quantities of a verified grasp, for summaries.
#[derive(Debug, Clone)]
#[allow(
    dead_code,
    reason = "`ntkn` and the margins are computed for the summaries; no test reads them yet"
)]
pub struct Verdict {
    /// The smallest pin λ of the max–min equilibrium.
    pub min_pin_lambda: f64,
    /// Eigenvalues of the curvature form on the free motions (one per free motion).
    pub eigenvalues: Vec<f64>,
    /// nᵀ𝒦n (numeric).
    pub ntkn: f64,
    /// Smallest in-face margin of the three contacts (grid units).
    pub face_margin: f64,
    /// Margin of the centre of pressure in the support polygon (grid units).
    pub cop_margin: f64,
    /// A pin sphere cutting a triangle of the part (allowed only with `paper`, where
    /// Lemma 1 ignores it, or in a grasp judged infeasible), in words.
    pub penetration: Option<String>,
}

/// The keys only one of two sorted key sets holds: (in `want` only, in `got` only), at
/// most `show` of each, and the full counts.
pub fn key_difference(got: &[CanonicalKey], want: &[CanonicalKey], show: usize) -> String {
    let only = |a: &[CanonicalKey], b: &[CanonicalKey]| -> (usize, Vec<CanonicalKey>) {
        let v: Vec<_> = a
            .iter()
            .filter(|k| b.binary_search(k).is_err())
            .cloned()
            .collect();
        (v.len(), v.into_iter().take(show).collect())
    };
    let (nm, missing) = only(want, got);
    let (ne, extra) = only(got, want);
    format!("missing ({nm}): {missing:?}\nextra ({ne}): {extra:?}")
}

/// A grasp's identity for messages.
pub fn describe(g: &Grasp) -> String {
    let pins: Vec<String> = g
        .pins
        .iter()
        .map(|p| format!("(q{} r{} h{} face {})", p.q, p.r, p.h, p.face))
        .collect();
    format!(
        "bottom {} pins {} θ={:.9} x={:.9} y={:.9} δ={:.9}",
        g.bottom,
        pins.join(" "),
        g.theta,
        g.x,
        g.y,
        g.delta
    )
}

/// [`verify`] on every grasp, on two threads (the suite's share of the machine), in
/// the grasps' order.
pub fn verify_all(s: &Setup, grasps: &[Grasp]) -> Vec<Result<Verdict, String>> {
    let chunk = grasps.len().div_ceil(2).max(1);
    std::thread::scope(|scope| {
        let workers: Vec<_> = grasps
            .chunks(chunk)
            .map(|part| scope.spawn(move || part.iter().map(|g| verify(s, g)).collect::<Vec<_>>()))
            .collect();
        workers
            .into_iter()
            .flat_map(|w| w.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    })
}

macro_rules! ensure {
    ($cond:expr, $($msg:tt)+) => {
        let ok: bool = $cond;
        if !ok {
            return Err(format!($($msg)+));
        }
    };
}

mod physical;

/// Verifies one grasp; `Err` says which check failed, with the numbers.
pub fn verify(s: &Setup, g: &Grasp) -> Result<Verdict, String> {
    let (part, grip) = (s.part, s.gripper);
    let bottom = s
        .prep
        .bottoms
        .get(g.bottom as usize)
        .ok_or_else(|| format!("bottom {} does not exist", g.bottom))?;
    let facet = part
        .hull
        .get(g.bottom as usize)
        .ok_or_else(|| format!("hull facet {} does not exist", g.bottom))?;
    let frame = &bottom.frame;
    let rho = grip.pin_radius / grip.pitch;
    let step = grip.height_step / grip.pitch;
    let (sn, cs) = g.theta.sin_cos();
    let rot = |o: &V| V::new(cs * o.x - sn * o.y, sn * o.x + cs * o.y, o.z);
    let to_grip = |p: &Point3<f64>| rot(&frame.to_object(p)) + V::new(g.x, g.y, 0.0);
    let verts: Vec<V> = part.vertices.iter().map(to_grip).collect();
    let tris: Vec<[V; 3]> = part.triangles.iter().map(|t| t.map(|i| verts[i])).collect();

    check_discrete(grip, g)?;

    // The part rests on the plate.
    let wmin = verts.iter().map(|v| v.z).fold(f64::INFINITY, f64::min);
    ensure!(
        wmin >= -LENGTH_TOL,
        "part below the plate: min w = {wmin:e}"
    );
    ensure!(
        wmin <= LENGTH_TOL,
        "part does not touch the plate: min w = {wmin:e}"
    );
    for &v in &facet.vertices {
        let w = verts[v].z;
        ensure!(
            w.abs() <= LENGTH_TOL,
            "support vertex {v} at w = {w:e}, not 0"
        );
    }

    // The pins touch their faces.
    let mut pins = Vec::with_capacity(3);
    let mut tips = Vec::with_capacity(3);
    let mut face_margin = f64::INFINITY;
    let mut penetration = None;
    for (i, pin) in g.pins.iter().enumerate() {
        let c = V::new(pin.q as f64, pin.r as f64, g.delta - pin.h as f64 * step);
        let planner_c = rot(&V::from(pin.centre)) + V::new(g.x, g.y, 0.0);
        ensure!(
            (planner_c - c).norm() <= 1e-9,
            "pin {i}: the planner's centre maps to {planner_c:?}, the tip is at {c:?}"
        );
        let face = part
            .faces
            .get(pin.face as usize)
            .ok_or_else(|| format!("pin {i}: face {} does not exist", pin.face))?;
        let poly: Vec<V> = face.vertices.iter().map(|&v| verts[v]).collect();
        let n_out = geom::newell_normal(&poly);
        let centroid = poly.iter().sum::<V>() / poly.len() as f64;
        let flat = poly
            .iter()
            .map(|p| (p - centroid).dot(&n_out).abs())
            .fold(0.0, f64::max);
        // A face merged from coplanar triangles is flat within the load's length
        // tolerance (float32 CAD exports are not flatter); the checks against its plane
        // below allow that much more.
        let flat_tol = 1e-9 + part.report.repairs.length_tolerance_mm / grip.pitch;
        ensure!(
            flat <= flat_tol,
            "pin {i}: face {} is not planar ({flat:e}, tolerance {flat_tol:e})",
            pin.face
        );
        ensure!(
            n_out.z > 1e-9,
            "pin {i}: face {} does not face up (n = {n_out:?})",
            pin.face
        );
        let d = (c - centroid).dot(&n_out);
        ensure!(
            (d - rho).abs() <= LENGTH_TOL + flat,
            "pin {i}: centre at {d:.12} from the plane of face {}, not ρ = {rho}",
            pin.face
        );
        let tp = c - n_out * rho;
        let m = geom::polygon_margin(&tp, &poly, &n_out);
        ensure!(
            m > -flat,
            "pin {i}: contact outside face {} (margin {m:e})",
            pin.face
        );
        face_margin = face_margin.min(m);
        let planner_tp = to_grip(&Point3::from(pin.contact));
        let off_mm = (planner_tp - tp).norm() * grip.pitch;
        ensure!(
            off_mm <= CONTACT_TOL_MM + 2.0 * flat * grip.pitch,
            "pin {i}: contact differs from the tangent point by {off_mm:e} mm"
        );
        let (k, dist) = tris
            .iter()
            .map(|t| geom::point_triangle(&c, t))
            .enumerate()
            .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
        if dist < rho - LENGTH_TOL - flat {
            // Lemma 1 looks at the contact only: with `paper` a tip may cut another
            // face of a non-convex part; without it the grasp must be infeasible.
            ensure!(
                s.paper || !g.feasible(),
                "pin {i}: sphere penetrates triangle {k} (distance {dist:.12}, ρ = {rho}) \
                 in a grasp judged feasible"
            );
            penetration = Some(format!("pin {i} triangle {k} distance {dist:.12}"));
        }
        pins.push(Contact { p: tp, n: -n_out });
        tips.push(c);
    }

    // Equilibrium, eq. (1).
    let mut contacts = pins.clone();
    contacts.extend(facet.vertices.iter().map(|&v| Contact {
        p: verts[v],
        n: V::z(),
    }));
    let eq = equilibrium::max_min_weight(&contacts, &[0, 1, 2])?;
    ensure!(
        eq.min_of_subset > MIN_PIN_LAMBDA,
        "no equilibrium with every pin force positive (max–min pin λ = {:e})",
        eq.min_of_subset
    );
    let mut residual = [0.0; 6];
    for (c, l) in contacts.iter().zip(&eq.lambda) {
        for (r, w) in residual.iter_mut().zip(c.wrench()) {
            *r += l * w;
        }
    }
    let res = residual.iter().map(|r| r.abs()).fold(0.0, f64::max);
    ensure!(res <= 1e-6, "equilibrium LP residual {res:e}");

    // Closed forms: μ, M, λ_i = M μ_i, A and α of eq. (6).
    let nmat = Matrix3::from_columns(&[pins[0].n, pins[1].n, pins[2].n]);
    let mu = nmat
        .lu()
        .solve(&V::new(0.0, 0.0, -1.0))
        .ok_or("the three pin normals are linearly dependent")?;
    ensure!(mu.iter().all(|&m| m > 0.0), "μ = {mu:?} not positive");
    let mm = 1.0 / (1.0 + mu.sum());
    for i in 0..3 {
        let (lp, closed) = (eq.lambda[i], mm * mu[i]);
        ensure!(
            (lp - closed).abs() <= 1e-6,
            "pin {i}: LP λ = {lp} but M μ = {closed}"
        );
    }
    let (mut cc, mut ss) = (0.0, 0.0);
    for (i, pin) in g.pins.iter().enumerate() {
        // Inward normal in the object frame: (a, b, −1)/l.
        let n = pins[i].n;
        let no = V::new(cs * n.x + sn * n.y, -sn * n.x + cs * n.y, n.z);
        let (a, b, l) = (-no.x / no.z, -no.y / no.z, -1.0 / no.z);
        let (q, r) = (pin.q as f64, pin.r as f64);
        cc += mu[i] / l * (a * q + b * r);
        ss += mu[i] / l * (-b * q + a * r);
    }
    let (amp, alpha) = (cc.hypot(ss), ss.atan2(cc));
    // α = atan2(S, C) is known to about (rounding of C and S) / A: on a nearly degenerate
    // triple (A ~ 1e-7 on a CAD part) that is more than 1e-9.
    ensure!(
        (g.theta - alpha).sin().abs() <= 1e-9 + 1e-14 / amp && (g.theta - alpha).cos() < 0.0,
        "θ = {} is not α + π (α = {alpha}, A = {amp:e})",
        g.theta
    );
    let closed_ntkn = amp * mm * (g.theta - alpha).cos();

    // Centre of pressure of the bottom forces, from the pin forces λ_i = M μ_i.
    let moment: V = (0..3)
        .map(|i| pins[i].p.cross(&pins[i].n) * (mm * mu[i]))
        .sum();
    let cop = V::new(moment.y / mm, -moment.x / mm, 0.0);
    let support: Vec<V> = facet.vertices.iter().map(|&v| verts[v]).collect();
    let cop_margin = geom::polygon_margin(&cop, &geom::hull_2d(&support), &V::z());
    ensure!(
        cop_margin > 0.0,
        "centre of pressure outside the support (margin {cop_margin:e})"
    );
    let planner_cop = rot(&V::new(g.cop[0], g.cop[1], 0.0)) + V::new(g.x, g.y, 0.0);
    ensure!(
        (planner_cop - cop).norm() <= 1e-6,
        "centre of pressure {cop:?}, the grasp says {planner_cop:?}"
    );

    // Immobility, eq. (2) on the free motions, and eq. (8) against its closed form.
    let k = curvature::curvature_form(&pins, &eq.lambda[..3], rho);
    let ntkn = k[(2, 2)];
    ensure!(
        (ntkn - closed_ntkn).abs() <= 1e-6 * (1.0 + closed_ntkn.abs()) && ntkn < 0.0,
        "nᵀ𝒦n = {ntkn:e}, closed form A·M·cos(θ − α) = {closed_ntkn:e}"
    );
    let (basis, sv) = curvature::free_motions(&contacts);
    ensure!(
        !basis.is_empty(),
        "no first-order free motion (singular values {sv:?})"
    );
    for t in &basis {
        let om = V::new(t[3], t[4], t[5]);
        ensure!(
            om.norm() > 1e-6 && om.xy().norm() <= 1e-6 * om.norm() && t[2].abs() <= 1e-6,
            "free motion {t:?} is not a rotation about the vertical (singular values {sv:?})"
        );
    }
    let eigenvalues = curvature::restricted_eigenvalues(&k, &basis)?;
    ensure!(
        eigenvalues.iter().all(|&e| e < MAX_EIGENVALUE),
        "curvature form not negative definite on the free motions: {eigenvalues:?}"
    );

    physical::check(s, g, &verts, &tris, &tips, rho, step)?;
    Ok(Verdict {
        min_pin_lambda: eq.min_of_subset,
        eigenvalues,
        ntkn,
        face_margin,
        cop_margin,
        penetration,
    })
}

fn check_discrete(grip: &Gripper, g: &Grasp) -> Result<(), String> {
    let k = grip.grid as i32;
    let top = grip.height_levels as i32 - 1;
    let min = |f: fn(&pingrip_planner::Pin) -> i32| g.pins.iter().map(f).min();
    let max = |f: fn(&pingrip_planner::Pin) -> i32| g.pins.iter().map(f).max();
    ensure!(
        min(|p| p.q) == Some(0) && min(|p| p.r) == Some(0) && min(|p| p.h) == Some(0),
        "pins not normalised"
    );
    ensure!(
        max(|p| p.q) <= Some(k - 1) && max(|p| p.r) <= Some(k - 1),
        "prototype does not fit the {k}×{k} plate"
    );
    ensure!(
        max(|p| p.h) <= Some(top),
        "heights exceed {} levels",
        top + 1
    );
    for i in 0..3 {
        for j in i + 1..3 {
            let (a, b) = (&g.pins[i], &g.pins[j]);
            ensure!(
                (a.q, a.r) != (b.q, b.r),
                "pins {i} and {j} share a position"
            );
            ensure!(a.face != b.face, "pins {i} and {j} share face {}", a.face);
        }
    }
    Ok(())
}
