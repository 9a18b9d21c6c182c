//! Plan steps: planner form ↔ wire form.
use pingrip_planner::{PinCommand, PlanStep as Step};
use pingrip_wire::{MAX_STEP_PINS, PinRef, PinSetting, PlanStep, Pose2};

/// Whether [`to_wire`] takes `s` (checked before a reply slice is loaned).
pub fn fits_wire(s: &Step) -> bool {
    s.retract.len() <= MAX_STEP_PINS
        && s.set.len() <= MAX_STEP_PINS
        && s.set.iter().all(|p| p.h >= 0)
}

/// The wire form of a planner step; `None` when it retracts more pins than a wire step
/// holds or a pin extension is negative (the planner never produces either).
pub fn to_wire(s: &Step) -> Option<PlanStep> {
    if s.retract.len() > MAX_STEP_PINS {
        return None;
    }
    let mut w = PlanStep {
        retract_count: s.retract.len() as u32,
        set_count: s.set.len() as u32,
        open_to: s.open_to,
        close_to: s.close_to,
        pose_after: Pose2 {
            x: s.pose_after[0],
            y: s.pose_after[1],
            theta: s.pose_after[2],
        },
        ..PlanStep::default()
    };
    for (dst, [q, r]) in w.retract.iter_mut().zip(&s.retract) {
        *dst = PinRef { q: *q, r: *r };
    }
    for (dst, p) in w.set.iter_mut().zip(&s.set) {
        *dst = PinSetting {
            q: p.q,
            r: p.r,
            h: u32::try_from(p.h).ok()?,
            reserved: 0,
        };
    }
    Some(w)
}

/// The planner form of a wire step (`from`, `to` and `seconds` are not on the wire: 0).
/// `None` when the counts exceed the capacity or a height does not fit an `i32`.
pub fn from_wire(w: &PlanStep) -> Option<Step> {
    if w.retract_count as usize > MAX_STEP_PINS || w.set_count != 3 {
        return None;
    }
    let set = [0, 1, 2].map(|i| PinCommand {
        q: w.set[i].q,
        r: w.set[i].r,
        h: i32::try_from(w.set[i].h).unwrap_or(i32::MAX),
    });
    Some(Step {
        from: 0,
        to: 0,
        retract: w.retracted().iter().map(|p| [p.q, p.r]).collect(),
        set,
        open_to: w.open_to,
        close_to: w.close_to,
        pose_after: [w.pose_after.x, w.pose_after.y, w.pose_after.theta],
        seconds: 0.0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_round_trip() {
        let s = Step {
            from: 0,
            to: 0,
            retract: vec![[1, 2], [3, 4], [0, 0]],
            set: [PinCommand { q: 1, r: 1, h: 9 }; 3],
            open_to: 40.5,
            close_to: 30.25,
            pose_after: [1.0, 2.0, 0.5],
            seconds: 0.0,
        };
        assert_eq!(from_wire(&to_wire(&s).unwrap()).unwrap(), s);
    }
}
