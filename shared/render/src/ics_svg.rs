//! The picture of a grasp's maximal inescapable region (section 3.1): on the left the
//! slices T(δ*, θ) of V(δ*) for orientations across the range at δ*, in the plane of the
//! part's position (x, y) (mm), with the immobilizing position; on the right the (θ, δ)
//! plane (degrees, mm) with the contact sinusoid, the critical sinusoids of their pieces'
//! δ intervals, δ0 at θ0 and δ* as a line.
//!
//! Slices carry `data-theta` (radians) and their polygons; the curves carry their
//! sample points, so a test can check them against the region's own functions.

use crate::svg_grasp::PANEL_MARGIN;
use pingrip_geometry::polygon::ConvexPolygon;
use pingrip_planner::ics::critical::critical_sinusoids;
use pingrip_planner::ics::{Ics, OrientationRange};
use std::f64::consts::PI;
use svg::Document;
use svg::node::element::{Circle, Group, Line, Polygon, Polyline, Text};

/// Slices drawn across the range of orientations at δ*.
pub const SLICES: usize = 9;

/// Size of each panel of the picture (SVG units).
const PANEL: f64 = 60.0;

/// Orientations of the slices: evenly across the arc at δ* (both ends included), or
/// around the full turn when every orientation is in range.
pub fn slice_thetas(ics: &Ics) -> Vec<f64> {
    match ics.range(ics.delta_star) {
        OrientationRange::Empty => Vec::new(),
        OrientationRange::Full => (0..SLICES)
            .map(|k| ics.theta0 - PI + 2.0 * PI * k as f64 / SLICES as f64)
            .collect(),
        OrientationRange::Arc { centre, half_width } => (0..SLICES)
            .map(|k| centre - half_width + 2.0 * half_width * k as f64 / (SLICES - 1) as f64)
            .collect(),
    }
}

/// T(δ, θ) = {(x, y) : (x, y)·N_i ≥ y_i} in grid units, bounded by a box of `reach`
/// around (x0, y0) where it is unbounded.
pub fn slice(ics: &Ics, theta: f64, delta: f64, centre: [f64; 2], reach: f64) -> ConvexPolygon {
    let mut p = ConvexPolygon::new(vec![
        [centre[0] - reach, centre[1] - reach],
        [centre[0] + reach, centre[1] - reach],
        [centre[0] + reach, centre[1] + reach],
        [centre[0] - reach, centre[1] + reach],
    ]);
    let n = ics.edge_normals(theta);
    let y = ics.thresholds(theta, delta);
    for i in 0..3 {
        if n[i] != [0.0, 0.0] {
            p = p.clip([-n[i][0], -n[i][1]], -y[i]);
        }
    }
    p
}

fn pts(p: &[[f64; 2]]) -> String {
    p.iter()
        .map(|q| format!("{:.5},{:.5}", q[0], -q[1]))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The SVG of `ics` (a grasp at position (x0, y0), grid units), lengths drawn in mm at
/// `pitch` mm per grid unit.
pub fn ics_svg(ics: &Ics, x0: f64, y0: f64, pitch: f64, title: &str) -> String {
    let m = PANEL_MARGIN;
    let slices: Vec<(f64, Vec<[f64; 2]>)> = slice_thetas(ics)
        .into_iter()
        .map(|t| {
            let s = slice(ics, t, ics.delta_star, [x0, y0], 2.0);
            (
                t,
                s.pts.iter().map(|p| [p[0] * pitch, p[1] * pitch]).collect(),
            )
        })
        .collect();
    let all = slices
        .iter()
        .flat_map(|(_, p)| p.iter().copied())
        .chain([[x0 * pitch, y0 * pitch]]);
    let b = all.fold(
        [
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ],
        |b, p| {
            [
                b[0].min(p[0]),
                b[1].max(p[0]),
                b[2].min(p[1]),
                b[3].max(p[1]),
            ]
        },
    );
    // The slices are drawn magnified to a PANEL-wide square; their points stay in mm.
    let scale = PANEL / (b[1] - b[0]).max(b[3] - b[2]).max(1e-9);
    // The (θ, δ) panel: θ in degrees over one turn centred on θ0, δ in mm.
    let (d_lo, d_hi) = (
        ics.delta0 * pitch,
        (ics.delta_star + 0.5 * (ics.delta_star - ics.delta0).max(0.05)) * pitch,
    );
    let dy = PANEL / (d_hi - d_lo);
    let left = PANEL + 3.0 * m;
    let width_deg = 2.0 * PANEL;
    let to_plot = |theta: f64, delta_mm: f64| {
        let dt = pingrip_planner::ics::sinusoid::wrap_angle(theta - ics.theta0).to_degrees();
        [
            left + (dt + 180.0) / 360.0 * width_deg,
            (delta_mm - d_lo) * dy,
        ]
    };
    let (w, h) = (left + width_deg + 2.0 * m, PANEL + 4.0 * m);
    let mut doc = Document::new()
        .set("viewBox", (-m, -(PANEL + 2.5 * m), w, h))
        .set("width", w)
        .set("height", h)
        .add(svg::node::element::Title::new(title));
    let text = |x: f64, y: f64, s: String| {
        Text::new(s)
            .set("x", x)
            .set("y", -y)
            .set("font-size", 3.5)
            .set("font-family", "sans-serif")
    };
    doc = doc.add(text(
        0.0,
        PANEL + m,
        format!(
            "{title}: T(δ*, θ), δ* = {:.3} mm; the panel is {:.3} mm wide",
            ics.delta_star * pitch,
            (b[1] - b[0]).max(b[3] - b[2])
        ),
    ));
    let mut g = Group::new()
        .set("id", "slices")
        .set("data-scale", scale)
        .set(
            "transform",
            format!(
                "translate({:.6},{:.6}) scale({scale:.6})",
                -b[0] * scale,
                b[2] * scale
            ),
        );
    for (k, (t, p)) in slices.iter().enumerate() {
        let hue = 240.0 * k as f64 / SLICES.max(2) as f64;
        g = g.add(
            Polygon::new()
                .set("class", "slice")
                .set("data-theta", *t)
                .set("points", pts(p))
                .set("fill", "none")
                .set("stroke", format!("hsl({hue:.0},70%,40%)"))
                .set("stroke-width", 0.4 / scale),
        );
    }
    g = g.add(
        Circle::new()
            .set("class", "immobilizing")
            .set("cx", x0 * pitch)
            .set("cy", -y0 * pitch)
            .set("r", 0.6 / scale)
            .set("fill", "#000"),
    );
    doc = doc.add(g);

    let mut g = Group::new().set("id", "theta-delta");
    g = g.add(text(
        left,
        PANEL + m,
        "(θ, δ): contact sinusoid (blue), critical sinusoids (red)".into(),
    ));
    let curve = |class: &str, colour: &str, samples: Vec<(f64, f64)>| {
        let p: Vec<[f64; 2]> = samples
            .iter()
            .map(|&(t, d)| to_plot(t, d * pitch))
            .collect();
        Polyline::new()
            .set("class", class.to_owned())
            .set(
                "data-samples",
                samples
                    .iter()
                    .map(|(t, d)| format!("{t:.9},{d:.9}"))
                    .collect::<Vec<_>>()
                    .join(" "),
            )
            .set("points", pts(&p))
            .set("fill", "none")
            .set("stroke", colour.to_owned())
            .set("stroke-width", 0.3)
    };
    let thetas = (0..=360).map(|k| ics.theta0 - PI + 2.0 * PI * f64::from(k) / 360.0);
    let contact: Vec<(f64, f64)> = thetas
        .clone()
        .map(|t| (t, ics.sinusoid.delta_at(t)))
        .filter(|&(_, d)| d * pitch <= d_hi)
        .collect();
    g = g.add(curve("contact-sinusoid", "#2b5fad", contact));
    for c in critical_sinusoids(&ics.lines, &ics.chains) {
        let s: Vec<(f64, f64)> = thetas
            .clone()
            .filter_map(|t| c.delta_at(t).map(|d| (t, d)))
            .filter(|&(_, d)| {
                d >= c.delta_a && d <= c.delta_b && d * pitch >= d_lo && d * pitch <= d_hi
            })
            .collect();
        if s.len() > 1 {
            g = g.add(curve("critical-sinusoid", "#c62828", s));
        }
    }
    let [x1, y1] = to_plot(ics.theta0 - PI + 1e-9, ics.delta_star * pitch);
    let [x2, _] = to_plot(ics.theta0 + PI - 1e-9, ics.delta_star * pitch);
    g = g.add(
        Line::new()
            .set("class", "delta-star")
            .set("data-delta", ics.delta_star * pitch)
            .set("x1", x1)
            .set("y1", -y1)
            .set("x2", x2)
            .set("y2", -y1)
            .set("stroke", "#000")
            .set("stroke-width", 0.2)
            .set("stroke-dasharray", "1 1"),
    );
    let [cx, cy] = to_plot(ics.theta0, ics.delta0 * pitch);
    g = g.add(
        Circle::new()
            .set("class", "delta0")
            .set("data-delta", ics.delta0 * pitch)
            .set("cx", cx)
            .set("cy", -cy)
            .set("r", 0.6)
            .set("fill", "#000"),
    );
    doc.add(g).to_string()
}
