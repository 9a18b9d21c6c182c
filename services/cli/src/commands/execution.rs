//! What `pingrip execute` shows while the actuator runs a plan: a bar over the plan's
//! steps on a terminal (a line per step on stderr otherwise), and at the end how far
//! the part ended from the plan's last pose.

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use pingrip_wire::{GripperState, Pose2};

/// Progress of a plan being executed, step by step.
#[derive(Debug)]
pub struct StepProgress {
    total: u64,
    bar: Option<ProgressBar>,
}

impl StepProgress {
    /// Progress over `total` steps: a bar when stderr is a terminal, else lines.
    pub fn new(total: usize) -> Self {
        let total = total as u64;
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
            if let Ok(style) = ProgressStyle::with_template(
                "executing [{bar:40}] step {pos}/{len}, {elapsed} {msg}",
            ) {
                bar.set_style(style.progress_chars("=> "));
            }
            bar
        });
        StepProgress { total, bar }
    }

    /// A step reported done by the actuator.
    pub fn step(&self, s: &GripperState) {
        let line = step_line(s, self.total);
        match &self.bar {
            Some(bar) => {
                bar.set_position(u64::from(s.step) + 1);
                bar.set_message(format!("(jaw {:.3} mm)", s.jaw_opening));
            }
            None => eprintln!("{line}"),
        }
    }

    /// Removes the bar (the summary follows on stdout).
    pub fn finish(self) {
        if let Some(bar) = self.bar {
            bar.finish_and_clear();
        }
    }
}

/// `step 3/15 done: jaw 41.250 mm, part at (30.001, 29.998) mm 12.00°`.
pub fn step_line(s: &GripperState, total: u64) -> String {
    format!(
        "step {}/{total} done: jaw {:.3} mm, part at ({:.3}, {:.3}) mm {:.2}°",
        u64::from(s.step) + 1,
        s.jaw_opening,
        s.pose.x,
        s.pose.y,
        s.pose.theta.to_degrees()
    )
}

/// How far a pose lies from the planned one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseError {
    /// Distance in the plane between the two positions (mm).
    pub position_mm: f64,
    /// Angle from the planned to the reached orientation, in (−180°, 180°].
    pub angle_deg: f64,
}

/// The error of `reached` against `planned` (angles compared modulo a turn).
pub fn pose_error(planned: Pose2, reached: Pose2) -> PoseError {
    let tau = std::f64::consts::TAU;
    let mut d = (reached.theta - planned.theta).rem_euclid(tau);
    if d > std::f64::consts::PI {
        d -= tau;
    }
    PoseError {
        position_mm: (reached.x - planned.x).hypot(reached.y - planned.y),
        angle_deg: d.to_degrees(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pose(x: f64, y: f64, theta: f64) -> Pose2 {
        Pose2 { x, y, theta }
    }

    #[test]
    fn the_pose_error_is_the_planar_distance_and_the_wrapped_angle() {
        let e = pose_error(pose(10.0, 20.0, 0.1), pose(13.0, 24.0, 0.1));
        assert!(
            (e.position_mm - 5.0).abs() < 1e-12 && e.angle_deg.abs() < 1e-12,
            "{e:?}"
        );
        // A whole turn apart is no error; just under a turn is a small negative one.
        let tau = std::f64::consts::TAU;
        let e = pose_error(pose(0.0, 0.0, 0.5), pose(0.0, 0.0, 0.5 + tau));
        assert!(e.angle_deg.abs() < 1e-9, "{e:?}");
        let e = pose_error(pose(0.0, 0.0, 0.0), pose(0.0, 0.0, tau - 0.01));
        assert!((e.angle_deg + 0.01f64.to_degrees()).abs() < 1e-9, "{e:?}");
    }

    #[test]
    fn a_step_line_counts_from_one() {
        let s = GripperState {
            step: 2,
            jaw_opening: 41.25,
            pose: pose(30.0, 29.5, std::f64::consts::FRAC_PI_2),
            ..GripperState::default()
        };
        assert_eq!(
            step_line(&s, 15),
            "step 3/15 done: jaw 41.250 mm, part at (30.000, 29.500) mm 90.00°"
        );
    }
}
