//! The gripper's state as the journal and the published state record it: pin
//! extensions, jaw separation, part pose. The service fills it from the device
//! (`crate::device::record`) after every step; `step_seconds` and `apply` are the
//! planner's timing model and the plan's own outcome, kept for callers that want the
//! planned state without a simulation.
use std::collections::BTreeMap;

use pingrip_planner::Gripper;
use pingrip_planner::PlanStep;
use serde::{Deserialize, Serialize};

/// State of the simulated gripper.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SimGripper {
    /// Extended pins: (q, r) → extension steps (a list of `[q, r, h]` in the journal).
    #[serde(with = "pin_list")]
    pub pins: BTreeMap<(i32, i32), i32>,
    /// Jaw separation (mm).
    pub jaw: f64,
    /// Part pose x, y (mm), θ (rad).
    pub pose: [f64; 3],
}

impl SimGripper {
    /// Actuation time (s) of `step` from the current state: retract, jaw to the open
    /// separation, set the pins, close.
    pub fn step_seconds(&self, step: &PlanStep, g: &Gripper) -> f64 {
        let travel = |h: i32| f64::from(h.max(0)) * g.height_step / g.pin_speed;
        let retract = step
            .retract
            .iter()
            .map(|[q, r]| travel(self.pins.get(&(*q, *r)).copied().unwrap_or(0)))
            .fold(0.0, f64::max);
        let set = step.set.iter().map(|p| travel(p.h)).fold(0.0, f64::max);
        let jaw =
            ((step.open_to - self.jaw).abs() + (step.open_to - step.close_to).abs()) / g.jaw_speed;
        retract + set + jaw
    }

    /// Applies `step`.
    pub fn apply(&mut self, step: &PlanStep) {
        for [q, r] in &step.retract {
            self.pins.remove(&(*q, *r));
        }
        for p in &step.set {
            self.pins.insert((p.q, p.r), p.h);
        }
        self.jaw = step.close_to;
        self.pose = step.pose_after;
    }
}

mod pin_list {
    use std::collections::BTreeMap;

    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(
        m: &BTreeMap<(i32, i32), i32>,
        s: S,
    ) -> Result<S::Ok, S::Error> {
        m.iter()
            .map(|((q, r), h)| [*q, *r, *h])
            .collect::<Vec<_>>()
            .serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<BTreeMap<(i32, i32), i32>, D::Error> {
        Ok(Vec::<[i32; 3]>::deserialize(d)?
            .into_iter()
            .map(|[q, r, h]| ((q, r), h))
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn state_round_trips_through_json() {
        let mut g = SimGripper::default();
        g.pins.insert((1, 2), 3);
        g.jaw = 4.5;
        let back: SimGripper = serde_json::from_str(&serde_json::to_string(&g).unwrap()).unwrap();
        assert_eq!(back, g);
    }
}
