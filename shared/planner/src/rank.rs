//! Ranking grasps by how robust they are on this gripper.
//!
//! Four margins, all in mm: the capture margin δ* − δ0 (how far the part may be off
//! and still be captured by closing), the smallest distance of a contact to its face
//! boundary, the centre of pressure's distance to the support boundary, and the
//! clearance of the part under the retracted pin tips at the executed jaw. `combined`
//! is the mean of the four, each divided by its best value over the ranked set.

use crate::grasp::Grasp;
use crate::gripper::Gripper;
use crate::ics::Ics;
use crate::prepared::PreparedPart;
use serde::{Deserialize, Serialize};
use std::str::FromStr;

/// The margins of one grasp (mm) and its combined score (0..1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Scores {
    /// δ* − δ0.
    pub capture: f64,
    /// Smallest contact-to-face-boundary distance.
    pub contact: f64,
    /// Centre of pressure to support boundary.
    pub cop: f64,
    /// Part top to the retracted pin tips.
    pub clearance: f64,
    /// Mean of the normalised margins.
    pub combined: f64,
}

/// What to rank by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Metric {
    /// `Scores::capture`.
    Capture,
    /// `Scores::contact`.
    Contact,
    /// `Scores::cop`.
    Cop,
    /// `Scores::clearance`.
    Clearance,
    /// `Scores::combined`.
    Combined,
}

/// A metric name that is not one of [`Metric`]'s.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown metric '{0}': use capture, contact, cop, clearance or combined")]
pub struct UnknownMetric(pub String);

impl FromStr for Metric {
    type Err = UnknownMetric;
    fn from_str(s: &str) -> Result<Self, UnknownMetric> {
        Ok(match s {
            "capture" => Metric::Capture,
            "contact" => Metric::Contact,
            "cop" => Metric::Cop,
            "clearance" => Metric::Clearance,
            "combined" => Metric::Combined,
            other => return Err(UnknownMetric(other.to_owned())),
        })
    }
}

impl Scores {
    /// The value of one metric.
    pub fn get(&self, m: Metric) -> f64 {
        match m {
            Metric::Capture => self.capture,
            Metric::Contact => self.contact,
            Metric::Cop => self.cop,
            Metric::Clearance => self.clearance,
            Metric::Combined => self.combined,
        }
    }
}

/// Scores every grasp (`regions[i]` is the ICS of `grasps[i]`).
pub fn score_all(
    prep: &PreparedPart,
    grasps: &[Grasp],
    regions: &[Ics],
    gripper: &Gripper,
) -> Vec<Scores> {
    let mm = gripper.pitch;
    let mut out: Vec<Scores> = grasps
        .iter()
        .zip(regions)
        .map(|(g, r)| {
            let bottom = &prep.bottoms[g.bottom as usize];
            let contact = g
                .pins
                .iter()
                .map(|p| {
                    bottom
                        .pin_faces
                        .iter()
                        .find(|f| f.face as u32 == p.face)
                        .map_or(0.0, |f| {
                            f.polygon.inside_distance([p.centre[0], p.centre[1]])
                        })
                })
                .fold(f64::INFINITY, f64::min);
            let delta_abs = g.feasibility.jaw_mm / mm;
            Scores {
                capture: (r.delta_star - r.delta0) * mm,
                contact: contact * mm,
                cop: bottom.support.inside_distance(g.cop) * mm,
                clearance: (delta_abs - prep.rho - bottom.top) * mm,
                combined: 0.0,
            }
        })
        .collect();
    let best = |f: fn(&Scores) -> f64| out.iter().map(f).fold(f64::MIN_POSITIVE, f64::max);
    let b = [
        best(|s| s.capture),
        best(|s| s.contact),
        best(|s| s.cop),
        best(|s| s.clearance),
    ];
    for s in &mut out {
        s.combined =
            (s.capture / b[0] + s.contact / b[1] + s.cop / b[2] + s.clearance / b[3]) / 4.0;
    }
    out
}

/// Indices of the `n` best grasps by `metric`, best first (ties by index).
pub fn best(scores: &[Scores], n: usize, metric: Metric) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..scores.len()).collect();
    idx.sort_by(|&a, &b| {
        scores[b]
            .get(metric)
            .total_cmp(&scores[a].get(metric))
            .then(a.cmp(&b))
    });
    idx.truncate(n);
    idx
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(c: f64) -> Scores {
        Scores {
            capture: c,
            contact: 1.0,
            cop: 1.0,
            clearance: 1.0,
            combined: c,
        }
    }

    #[test]
    fn best_orders_descending_and_truncates() {
        let v = [s(1.0), s(3.0), s(2.0), s(3.0)];
        assert_eq!(best(&v, 3, Metric::Capture), vec![1, 3, 2]);
    }

    #[test]
    fn metric_names_parse() {
        assert_eq!("cop".parse::<Metric>(), Ok(Metric::Cop));
        assert_eq!("nope".parse::<Metric>(), Err(UnknownMetric("nope".into())));
    }
}
