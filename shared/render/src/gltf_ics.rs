//! The inescapable region V(δ*) as a 3-D surface in (x, y, θ), for a glTF viewer: the
//! boundaries of the slices T(δ*, θ) at [`RINGS`] orientations across the range, each
//! resampled at [`RING`] points by arc length and joined ring to ring, with a cap at
//! both ends. x and y are in mm; the height is θ − θ0 in radians times the pitch (mm), so
//! one radian reads as one pin pitch. Written as binary glTF (`.glb`).

use crate::glb::GlbBuilder;
use crate::ics_svg::slice;
use crate::png::RenderError;
use pingrip_planner::ics::{Ics, OrientationRange};
use std::f64::consts::PI;

/// Slices (rings) across the range of orientations.
pub const RINGS: usize = 33;

/// Points per ring.
pub const RING: usize = 48;

/// `n` points evenly spaced by arc length along the closed polygon `p` (at least three
/// vertices), starting at its first vertex.
fn resample(p: &[[f64; 2]], n: usize) -> Vec<[f64; 2]> {
    let edges: Vec<f64> = (0..p.len())
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % p.len()]);
            (b[0] - a[0]).hypot(b[1] - a[1])
        })
        .collect();
    let total: f64 = edges.iter().sum();
    let mut out = Vec::with_capacity(n);
    let (mut edge, mut start) = (0, 0.0);
    for k in 0..n {
        let at = total * k as f64 / n as f64;
        while edge + 1 < p.len() && start + edges[edge] < at {
            start += edges[edge];
            edge += 1;
        }
        let t = if edges[edge] > 0.0 {
            ((at - start) / edges[edge]).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (a, b) = (p[edge], p[(edge + 1) % p.len()]);
        out.push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
    }
    out
}

/// The orientations of the rings.
fn ring_thetas(ics: &Ics) -> Vec<f64> {
    match ics.range(ics.delta_star) {
        OrientationRange::Empty => Vec::new(),
        OrientationRange::Full => (0..RINGS)
            .map(|k| ics.theta0 - PI + 2.0 * PI * k as f64 / (RINGS - 1) as f64)
            .collect(),
        OrientationRange::Arc { centre, half_width } => (0..RINGS)
            .map(|k| centre - half_width + 2.0 * half_width * k as f64 / (RINGS - 1) as f64)
            .collect(),
    }
}

/// The surface's vertices (x mm, y mm, height) and triangles.
pub fn ics_surface(ics: &Ics, x0: f64, y0: f64, pitch: f64) -> (Vec<[f32; 3]>, Vec<u32>) {
    let rings: Vec<(f64, Vec<[f64; 2]>)> = ring_thetas(ics)
        .into_iter()
        .map(|t| (t, slice(ics, t, ics.delta_star, [x0, y0], 2.0).pts))
        .filter(|(_, p)| p.len() >= 3)
        .collect();
    let mut verts = Vec::new();
    let mut tris = Vec::new();
    for (r, (t, p)) in rings.iter().enumerate() {
        let z = ((t - ics.theta0) * pitch) as f32;
        verts.extend(
            resample(p, RING)
                .iter()
                .map(|q| [(q[0] * pitch) as f32, (q[1] * pitch) as f32, z]),
        );
        if r > 0 {
            let (a, b) = (((r - 1) * RING) as u32, (r * RING) as u32);
            for k in 0..RING as u32 {
                let k1 = (k + 1) % RING as u32;
                tris.extend([a + k, a + k1, b + k1, a + k, b + k1, b + k]);
            }
        }
    }
    // Caps: a fan from each end ring's centroid.
    for (end, flip) in [(0usize, true), (rings.len().saturating_sub(1), false)] {
        if rings.is_empty() {
            break;
        }
        let first = end * RING;
        let ring = &verts[first..first + RING];
        let c = ring
            .iter()
            .fold([0.0f32; 3], |s, v| [s[0] + v[0], s[1] + v[1], s[2] + v[2]]);
        let n = RING as f32;
        let centre = verts.len() as u32;
        verts.push([c[0] / n, c[1] / n, c[2] / n]);
        for k in 0..RING as u32 {
            let (a, b) = (first as u32 + k, first as u32 + (k + 1) % RING as u32);
            tris.extend(if flip { [centre, b, a] } else { [centre, a, b] });
        }
    }
    (verts, tris)
}

/// The binary glTF of the surface of [`ics_surface`]: one mesh, one triangle primitive.
pub fn ics_glb(ics: &Ics, x0: f64, y0: f64, pitch: f64) -> Result<Vec<u8>, RenderError> {
    let (verts, tris) = ics_surface(ics, x0, y0, pitch);
    if verts.is_empty() {
        return Err(RenderError::Parse("the region has no slice to draw".into()));
    }
    let mut glb = GlbBuilder::default();
    glb.mesh("inescapable region", &verts, &tris);
    glb.finish()
}
