//! δ* means what it says: below it every sampled slice T(δ, θ) of the range is enclosed by
//! the three contact segments (each triangle vertex v_ij on its segment E_i), just above it
//! some orientation in range opens the triangle (a witness θ is found). Uses the raw
//! geometry of `ics_twin.rs` only, against the closed form of `ics::compute`.
//! `ICS_ESCAPE_CASES=6000` for a heavier run.

use crate::ics_twin::{Twin, golden};
use pingrip_planner::ics::{
    self, CriticalKind,
    sample::{SplitMix64, random_input},
};
use rayon::prelude::*;

/// Random grasps checked by default; `ICS_ESCAPE_CASES` overrides.
const DEFAULT_CASES: usize = 400;
/// Offset from δ* of the two probes (grid units).
const EPS: f64 = 1e-6;
/// Uniform θ samples on top of the twin's refined margin.
const DENSE: usize = 400;

fn grasp(k: usize) -> ics::IcsInput {
    let mut rng = SplitMix64::new(0x00E5_CA9E ^ (k as u64).wrapping_mul(0x2545_F491_4F6C_DD1D));
    loop {
        if let Some(i) = random_input(&mut rng) {
            return i;
        }
    }
}

/// The worst margin over the range at δ with dense uniform samples plus the twin's refined
/// search, or `None` below the range.
fn worst_margin(twin: &Twin, delta: f64) -> Option<f64> {
    let [lo, hi] = twin.range(delta)?;
    let dense = (0..=DENSE)
        .map(|k| twin.margin_at(lo + (hi - lo) * k as f64 / DENSE as f64, delta))
        .fold(f64::INFINITY, f64::min);
    Some(dense.min(twin.margin(delta)?.0))
}

/// A θ in range at δ where the enclosure fails, searched near the closed form's witness
/// orientation and over the whole range.
fn witness(twin: &Twin, delta: f64, hint: f64) -> Option<f64> {
    let [lo, hi] = twin.range(delta)?;
    let mid = 0.5 * (lo + hi);
    let hint = mid + (hint - mid + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
        - std::f64::consts::PI;
    let mut tries = vec![hint.clamp(lo, hi), lo, hi];
    for w in [1e-6, 1e-4, 1e-2] {
        let (_, t) = golden(
            |t| twin.margin_at(t, delta),
            (hint - w).max(lo),
            (hint + w).min(hi),
        );
        tries.push(t);
    }
    tries.push(twin.margin(delta)?.1);
    tries.into_iter().find(|&t| twin.margin_at(t, delta) < 0.0)
}

#[test]
fn ics_enclosed_below_delta_star_and_open_above() {
    let cases: usize = std::env::var("ICS_ESCAPE_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(DEFAULT_CASES);
    let failures: Vec<String> = (0..cases)
        .into_par_iter()
        .filter_map(|k| {
            let input = grasp(k);
            let region = ics::compute(&input);
            let twin = Twin::new(&input);
            let star = region.delta_star;
            let crit = region.critical;
            // Enclosed on [δ0, δ* − ε] (eight levels, the last one at δ* − ε).
            for l in 1..=8 {
                let d = region.delta0 + (star - EPS - region.delta0) * l as f64 / 8.0;
                match worst_margin(&twin, d) {
                    Some(m) if m >= -1e-12 => {}
                    m => {
                        return Some(format!(
                            "case {k}: escape at δ = {d} < δ* = {star}: {m:?} ({crit:?})"
                        ));
                    }
                }
            }
            // Open at δ* + ε, with a witness orientation in the range.
            let hint = if crit.kind == CriticalKind::FaceTop {
                region.theta0
            } else {
                crit.theta
            };
            match witness(&twin, star + EPS, hint) {
                Some(t) => {
                    if !region.range_contains(t, star + EPS) {
                        return Some(format!(
                            "case {k}: witness θ = {t} not in the closed-form range"
                        ));
                    }
                    None
                }
                None => Some(format!(
                    "case {k}: no escape at δ* + ε = {} ({crit:?})",
                    star + EPS
                )),
            }
        })
        .collect();
    assert!(
        failures.is_empty(),
        "{} of {cases} fail:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
