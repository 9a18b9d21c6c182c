//! Unit checks of the pieces of the ICS computation, each against a direct computation:
//! the input identities (δ0, θ0, contacts), the range of orientations against the sign of
//! E and the non-emptiness of the triangle, the (η, δ) chains against a direct
//! polygon–line intersection, the critical sinusoids against "endpoint of E_i on L_j"
//! computed from the plane equations, the dominance-mapping helpers against C_i, the shift
//! invariance, and the degenerate grasps (horizontal face, parallel lines, B_ij = 0).

use crate::ics_twin as twin;

use pingrip_planner::ics::{
    self, CriticalKind, IcsInput,
    critical::{CriticalSinusoid, PairTerms, critical_sinusoids},
    input::{polygon_margin, to_object},
    sample::{SplitMix64, random_input},
    segments::ChainSide,
    sinusoid::wrap_angle,
};
use proptest::prelude::*;

fn grasp(seed: u64) -> IcsInput {
    let mut rng = SplitMix64::new(seed);
    loop {
        if let Some(i) = random_input(&mut rng) {
            return i;
        }
    }
}

/// C_j of pin j at gripper position t and orientation θ, from the plane equation:
/// d_j (δ − h_j − a_j u − b_j v − c_j) with (u, v) the pin in the object frame.
fn raw_contact(input: &IcsInput, j: usize, t: [f64; 2], theta: f64, delta: f64) -> f64 {
    let f = &input.faces[j];
    let [u, v] = to_object(input.pins[j], t, theta);
    (delta - input.heights[j] - f.a * u - f.b * v - f.c) / f.a.hypot(f.b)
}

/// The gripper position t at which pin i sits at object point (u, v): p_i − Rot(θ)(u, v).
fn pose_for(input: &IcsInput, i: usize, uv: [f64; 2], theta: f64) -> [f64; 2] {
    let (s, c) = theta.sin_cos();
    let p = input.pins[i];
    [
        p[0] - (c * uv[0] - s * uv[1]),
        p[1] - (s * uv[0] + c * uv[1]),
    ]
}

/// [η', η''] of the line {δ fixed} ∩ face, by clipping the parametrised line against each
/// edge of the polygon in the (u, v) plane.
fn direct_eta_range(input: &IcsInput, i: usize, delta: f64) -> Option<[f64; 2]> {
    let region = ics::compute(input);
    let l = region.lines[i];
    let base = l.object_point(delta, 0.0);
    let dir = [
        l.object_point(delta, 1.0)[0] - base[0],
        l.object_point(delta, 1.0)[1] - base[1],
    ];
    let poly = &input.faces[i].polygon;
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for k in 0..poly.len() {
        let a = poly[k];
        let b = poly[(k + 1) % poly.len()];
        let e = [b[0] - a[0], b[1] - a[1]];
        // cross(e, base + η dir − a) ≥ 0
        let c0 = e[0] * (base[1] - a[1]) - e[1] * (base[0] - a[0]);
        let c1 = e[0] * dir[1] - e[1] * dir[0];
        if c1.abs() < 1e-300 {
            if c0 < 0.0 {
                return None;
            }
        } else if c1 > 0.0 {
            lo = lo.max(-c0 / c1);
        } else {
            hi = hi.min(-c0 / c1);
        }
    }
    (lo <= hi).then_some([lo, hi])
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn ics_input_identities_hold(seed in any::<u64>()) {
        let input = grasp(seed);
        prop_assert!(input.check(1e-9).is_ok());
        let r = ics::compute(&input);
        prop_assert!((r.delta0 - input.delta0).abs() < 1e-9);
        prop_assert!(wrap_angle(r.theta0 - input.theta0).abs() < 1e-9);
        for c in r.contacts(input.x0, input.y0, input.theta0, input.delta0) {
            prop_assert!(c.abs() < 1e-9, "C_i = {c}");
        }
        prop_assert!(r.contains_pose(input.x0, input.y0, input.theta0, input.delta0));
        prop_assert!(r.delta_star >= r.delta0 && r.delta_star.is_finite());
        prop_assert!(r.critical.theta.abs() <= std::f64::consts::PI, "θ* = {} not wrapped", r.critical.theta);
        prop_assert!(r.range_contains(r.critical.theta, r.delta_star));
        prop_assert!((r.sinusoid.delta_max - r.sinusoid.offset - r.sinusoid.amplitude).abs() < 1e-12);
    }

    #[test]
    fn ics_range_of_orientations_is_the_sign_of_e(seed in any::<u64>(), t in -4.0f64..4.0, s in -0.5f64..2.5) {
        let input = grasp(seed);
        let r = ics::compute(&input);
        let sin = r.sinusoid;
        let delta = sin.delta0 + s * (sin.delta_max - sin.delta0);
        let e = sin.value(t, delta);
        prop_assert_eq!(r.range_contains(t, delta), e >= -ics::sinusoid::RANGE_EPS);
        if e.abs() > 1e-9 {
            prop_assert_eq!(r.range(delta).contains(t), e > 0.0);
            // T(δ, θ) ≠ ∅ ⇔ E ≥ 0, directly: vertex of lines 1, 2 on the free side of line 3.
            let t01 = twin::Twin::new(&input).vertex(0, 1, t, delta);
            prop_assert_eq!(raw_contact(&input, 2, t01, t, delta) >= 0.0, e > 0.0);
        }
    }

    #[test]
    fn ics_chains_reproduce_the_polygon(seed in any::<u64>(), i in 0usize..3, s in -0.1f64..1.1) {
        let input = grasp(seed);
        let r = ics::compute(&input);
        let ch = &r.chains[i];
        let delta = ch.delta_min + s * (ch.delta_max - ch.delta_min);
        let direct = direct_eta_range(&input, i, delta);
        match (ch.eta_range(delta), direct) {
            (Some([a, b]), Some([c, d])) => {
                prop_assert!(a <= b + 1e-12);
                prop_assert!((a - c).abs() < 1e-9 && (b - d).abs() < 1e-9, "{a} {b} vs {c} {d}");
            }
            (None, None) => {}
            (None, Some([c, d])) => prop_assert!(d - c < 1e-9, "missed [{c}, {d}] at {delta}"),
            (Some([a, b]), None) => prop_assert!(false, "spurious [{a}, {b}] at {delta}"),
        }
        // The chain pieces are consistent: increasing δ, contiguous, f/g reproduce the ends.
        for side in [ChainSide::Lower, ChainSide::Upper] {
            let pieces = ch.chain(side);
            prop_assert!(!pieces.is_empty());
            prop_assert!((pieces[0].delta_a - ch.delta_min).abs() < 1e-12);
            prop_assert!((pieces[pieces.len() - 1].delta_b - ch.delta_max).abs() < 1e-12);
            for w in pieces.windows(2) {
                prop_assert!(w[0].delta_b == w[1].delta_a);
            }
            for p in pieces {
                prop_assert!(p.delta_a < p.delta_b);
                let scale = 1.0 + p.f.abs() * p.delta_b.abs();
                prop_assert!((p.f * p.delta_a + p.g - p.eta_a).abs() < 1e-9 * scale);
                prop_assert!((p.f * p.delta_b + p.g - p.eta_b).abs() < 1e-9 * scale);
                // Piece ends are polygon vertices: on the boundary of the face.
                let uv = r.lines[i].object_point(p.delta_a, p.eta_a);
                prop_assert!(polygon_margin(&input.faces[i].polygon, uv).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn ics_critical_sinusoid_is_endpoint_on_other_line(seed in any::<u64>(), t in -4.0f64..4.0, s in 0.0f64..1.0) {
        let input = grasp(seed);
        let r = ics::compute(&input);
        for c in critical_sinusoids(&r.lines, &r.chains) {
            let piece = r.chains[c.i].chain(c.side)[c.piece];
            let delta = c.delta_a + s * (c.delta_b - c.delta_a);
            // The endpoint of E_i, directly: the face boundary point reached at δ, placed
            // in the gripper by the pose, then C_j from pin j's plane equation.
            let uv = r.lines[c.i].object_point(delta, piece.eta(delta));
            prop_assert!(polygon_margin(&input.faces[c.i].polygon, uv).abs() < 1e-8);
            let x = pose_for(&input, c.i, uv, t);
            prop_assert!(raw_contact(&input, c.i, x, t, delta).abs() < 1e-9);
            let cj = raw_contact(&input, c.j, x, t, delta);
            let scale = 1.0 + c.b.abs() * (1.0 + delta.abs());
            prop_assert!((c.value(t, delta) - cj).abs() < 1e-9 * scale, "{} vs {cj}", c.value(t, delta));
            // On the zero set: the critical δ at θ puts the endpoint on L_j.
            if let Some(dc) = c.delta_at(t)
                && c.delta_a <= dc
                && dc <= c.delta_b
            {
                let uv = r.lines[c.i].object_point(dc, piece.eta(dc));
                let x = pose_for(&input, c.i, uv, t);
                prop_assert!(raw_contact(&input, c.j, x, t, dc).abs() < 1e-8 * scale);
            }
            // At the piece ends (kinks) the solutions put the polygon vertex on L_j.
            for (end, d_end, eta_end) in [(false, c.delta_a, piece.eta_a), (true, c.delta_b, piece.eta_b)] {
                for th in c.thetas_at_end(end) {
                    let uv = r.lines[c.i].object_point(d_end, eta_end);
                    let x = pose_for(&input, c.i, uv, th);
                    prop_assert!(raw_contact(&input, c.j, x, th, d_end).abs() < 1e-8);
                }
            }
            // The vertex v_ij = L_i ∩ L_j has parameter η_ij on L_i.
            let terms = PairTerms::new(&r.lines[c.i], &r.lines[c.j]);
            let v = r.lines[c.i].point(t, delta, terms.vertex_eta(t, delta));
            let direct = twin::Twin::new(&input).vertex(c.i, c.j, t, delta);
            prop_assert!((v[0] - direct[0]).abs() < 1e-8 && (v[1] - direct[1]).abs() < 1e-8);
        }
    }

    #[test]
    fn ics_dominance_helpers_match_contacts(seed in any::<u64>(), x in -5.0f64..10.0, y in -5.0f64..10.0,
                                        t in -4.0f64..4.0, s in 0.0f64..1.0) {
        let input = grasp(seed);
        let r = ics::compute(&input);
        let delta = r.delta0 + s * (r.delta_star - r.delta0 + 0.5);
        let n = r.edge_normals(t);
        let y_i = r.thresholds(t, delta);
        let c = r.contacts(x, y, t, delta);
        for i in 0..3 {
            prop_assert!((n[i][0].hypot(n[i][1]) - 1.0).abs() < 1e-12);
            // C_i = (x, y)·N_i − y_i exactly (same affine function).
            prop_assert!((c[i] - (x * n[i][0] + y * n[i][1] - y_i[i])).abs() < 1e-9);
            prop_assert!((c[i] - raw_contact(&input, i, [x, y], t, delta)).abs() < 1e-9);
        }
        let inside = r.range_contains(t, delta) && c.iter().all(|&v| v >= -1e-9);
        prop_assert_eq!(r.contains_pose(x, y, t, delta), inside);
    }

    #[test]
    fn ics_shift_invariance(seed in any::<u64>(), dq in -4i32..4, dr in -4i32..4, t in -4.0f64..4.0) {
        let input = grasp(seed);
        let r = ics::compute(&input);
        let (dq, dr) = (dq as f64, dr as f64);
        let mut moved = input.clone();
        for p in &mut moved.pins {
            p[0] += dq;
            p[1] += dr;
        }
        let rm = ics::compute(&moved);
        let rs = r.shifted(dq, dr);
        prop_assert!((rm.delta_star - r.delta_star).abs() < 1e-9);
        prop_assert!((rm.delta0 - r.delta0).abs() < 1e-9);
        prop_assert!(wrap_angle(rm.theta0 - r.theta0).abs() < 1e-9);
        let d = r.delta_star;
        let (a, b, n) = (rm.thresholds(t, d), rs.thresholds(t, d), r.edge_normals(t));
        let base = r.thresholds(t, d);
        for i in 0..3 {
            prop_assert!((a[i] - b[i]).abs() < 1e-9);
            prop_assert!((b[i] - base[i] - (dq * n[i][0] + dr * n[i][1])).abs() < 1e-9);
        }
        prop_assert!(rs.contains_pose(input.x0 + dq, input.y0 + dr, input.theta0, input.delta0));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Arbitrary (not necessarily consistent) inputs, clockwise polygons included: no
    /// panic, no NaN, δ* ≥ δ0.
    #[test]
    fn ics_arbitrary_inputs_stay_finite(
        grads in proptest::array::uniform3((-3.0f64..3.0, -3.0f64..3.0)),
        pins in proptest::array::uniform3((0i32..7, 0i32..7)),
        cs in proptest::array::uniform3(-2.0f64..2.0),
        mu in proptest::array::uniform3(0.01f64..2.0),
        radius in 0.1f64..3.0,
        clockwise in any::<bool>(),
    ) {
        let mut square = vec![[-radius, -radius], [radius, -radius], [radius, radius], [-radius, radius]];
        if clockwise {
            square.reverse();
        }
        let faces = [0, 1, 2].map(|k| ics::PinFace {
            a: grads[k].0,
            b: grads[k].1,
            c: cs[k],
            polygon: square.clone(),
        });
        let input = IcsInput {
            pins: pins.map(|(q, r)| [q as f64, r as f64]),
            heights: [0.0, 0.4, 0.8],
            faces,
            mu,
            theta0: 0.0,
            x0: 0.0,
            y0: 0.0,
            delta0: 0.0,
        };
        let r = ics::compute(&input);
        assert_finite(&r);
        prop_assert!(r.delta_star >= r.delta0);
    }
}

/// All numbers of a region are finite.
fn assert_finite(r: &ics::Ics) {
    let mut v = vec![
        r.delta0,
        r.delta_star,
        r.theta0,
        r.critical.theta,
        r.sinusoid.amplitude,
        r.sinusoid.alpha,
    ];
    for l in &r.lines {
        v.extend([l.alpha(), l.d, l.e, l.level]);
    }
    for t in [-3.0, 0.0, 1.0, 3.0] {
        v.extend(r.edge_normals(t).iter().flatten());
        v.extend(r.thresholds(t, r.delta_star));
        v.extend(r.contacts(0.5, 0.5, t, r.delta_star));
    }
    assert!(v.iter().all(|x| x.is_finite()), "{v:?}");
}

#[test]
fn ics_horizontal_face_has_no_region() {
    let mut input = grasp(3);
    input.faces[1].a = 0.0;
    input.faces[1].b = 0.0;
    let r = ics::compute(&input);
    assert_eq!(r.critical.kind, CriticalKind::HorizontalFace);
    assert_eq!(r.delta_star, r.delta0);
    assert_finite(&r);
    assert!(r.chains[1].eta_range(r.delta0).is_none());
    assert!(
        critical_sinusoids(&r.lines, &r.chains)
            .iter()
            .all(|c| c.i != 1 && c.j != 1)
    );
    assert_eq!(r.edge_normals(0.3)[1], [0.0, 0.0]);
}

#[test]
fn ics_parallel_lines_have_no_region() {
    let mut input = grasp(4);
    input.faces[2].a = 2.0 * input.faces[0].a;
    input.faces[2].b = 2.0 * input.faces[0].b;
    let r = ics::compute(&input);
    assert_eq!(r.critical.kind, CriticalKind::ParallelLines);
    assert_eq!(r.delta_star, r.delta0);
    assert_finite(&r);
}

#[test]
fn ics_vertical_critical_set_when_b_is_zero() {
    let c = CriticalSinusoid {
        i: 0,
        j: 1,
        side: ChainSide::Upper,
        piece: 0,
        amplitude: 2.0,
        beta_cos: 0.3f64.cos(),
        beta_sin: 0.3f64.sin(),
        b: 0.0,
        c: 1.0,
        delta_a: 0.0,
        delta_b: 1.0,
        const_a: 1.0,
        const_b: 1.0,
    };
    assert_eq!(c.delta_at(0.1), None);
    for end in [false, true] {
        let th: Vec<f64> = c.thetas_at_end(end).collect();
        assert_eq!(th.len(), 2);
        for t in th {
            assert!(c.value(t, 0.5).abs() < 1e-12, "vertical line θ = {t}");
        }
    }
}

/// A face whose slanted edges make B_ij = 0 for the pair (0, 1): the critical set of both
/// chains of pin 0 is (numerically) a set of vertical lines θ = const. δ* must still match
/// the bisection twin and stay finite.
#[test]
fn ics_b_zero_faces_match_the_twin() {
    let mut checked = 0;
    for seed in 0..200u64 {
        let mut input = grasp(1000 + seed);
        let r0 = ics::compute(&input);
        let (li, lj) = (r0.lines[0], r0.lines[1]);
        let t = PairTerms::new(&li, &lj);
        // B = d_j − d_i cos Δ + f sin Δ = 0.
        let f = -t.b0 / t.sin;
        let (sa, ca) = li.alpha().sin_cos();
        // Object-frame direction of increasing δ along η = f δ + g, and the η direction.
        let u1 = [li.d * ca + f * sa, li.d * sa - f * ca];
        let u1n = u1[0].hypot(u1[1]);
        let u1 = [u1[0] / u1n, u1[1] / u1n];
        let u2 = if u1[0] * ca + u1[1] * sa > 0.0 {
            [sa, -ca]
        } else {
            [-sa, ca]
        };
        let u2 = if u1[0] * u2[1] - u1[1] * u2[0] > 0.0 {
            u2
        } else {
            [-u2[0], -u2[1]]
        };
        let cen = input.contact_point(0);
        let (a, b) = (0.4 + 0.01 * seed as f64 % 1.0, 0.3);
        input.faces[0].polygon = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .iter()
            .map(|&(s1, s2)| {
                [
                    cen[0] + s1 * a * u1[0] + s2 * b * u2[0],
                    cen[1] + s1 * a * u1[1] + s2 * b * u2[1],
                ]
            })
            .collect();
        if input.check(1e-9).is_err() {
            continue;
        }
        let r = ics::compute(&input);
        assert_finite(&r);
        for c in critical_sinusoids(&r.lines, &r.chains) {
            // The slanted sides; the others are horizontal up to rounding (giant slopes).
            if c.i == 0 && c.j == 1 && c.delta_b - c.delta_a > 1e-6 {
                assert!(c.b.abs() < 1e-9, "B = {}", c.b);
            }
        }
        let numeric = twin::Twin::new(&input).delta_star(40);
        assert!(
            (r.delta_star - numeric).abs() < 1e-6,
            "seed {seed}: {} vs {numeric} ({:?})",
            r.delta_star,
            r.critical
        );
        checked += 1;
    }
    assert!(checked > 50, "only {checked} B = 0 cases built");
}

#[test]
fn ics_check_rejects_inconsistent_inputs() {
    use pingrip_planner::ics::InputError;
    let input = grasp(5);
    assert_eq!(input.check(1e-9), Ok(()));
    let mut m = input.clone();
    m.mu = m.mu.map(|v| 2.0 * v);
    assert!(matches!(m.check(1e-9), Err(InputError::Unbalanced(..))));
    let mut m = input.clone();
    m.mu[1] = -m.mu[1];
    assert!(matches!(
        m.check(1e-9),
        Err(InputError::NonPositiveMu { pin: 1, .. })
    ));
    let mut m = input.clone();
    m.delta0 += 1e-6;
    assert!(matches!(
        m.check(1e-9),
        Err(InputError::SinusoidMismatch {
            field: "delta0",
            ..
        })
    ));
    let mut m = input.clone();
    m.x0 += 1e-6;
    assert!(matches!(m.check(1e-9), Err(InputError::NoContact { .. })));
    let mut m = input.clone();
    let far = m.contact_point(2);
    m.faces[2].polygon = vec![
        [far[0] + 1.0, far[1]],
        [far[0] + 2.0, far[1]],
        [far[0] + 1.5, far[1] + 1.0],
    ];
    assert!(matches!(
        m.check(1e-9),
        Err(InputError::OutsideFace { pin: 2, .. })
    ));
    // Rebuilding the configuration from the grasp gives the same fields.
    let rebuilt =
        IcsInput::immobilizing(input.pins, input.heights, input.faces.clone(), input.mu).unwrap();
    assert!((rebuilt.delta0 - input.delta0).abs() < 1e-12 && (rebuilt.x0 - input.x0).abs() < 1e-12);
}
