//! Why a bottom support has no grasp, in words, from the planner's rejection counts.

use pingrip_planner::Gripper;
use pingrip_planner::{BottomSummary, Rejections};

/// The headline reason and the detailed counts for a bottom with no Lemma-1 grasp.
pub fn why_no_grasp(b: &BottomSummary, g: &Gripper) -> String {
    let r = &b.rejections;
    let headline = headline(r, g);
    let details = details(r, g);
    if details.is_empty() {
        headline
    } else {
        format!("{headline} ({details})")
    }
}

fn headline(r: &Rejections, g: &Gripper) -> String {
    let spanning = r.triples - r.not_spanning;
    let with_eq = spanning.saturating_sub(r.no_equilibrium);
    if r.triples == 0 {
        return "fewer than three faces can take a pin on this bottom".to_owned();
    }
    if spanning == 0 {
        return "no positively spanning face triple".to_owned();
    }
    if with_eq == 0 {
        return "no face triple has an equilibrium with the centre of pressure inside the \
                support"
            .to_owned();
    }
    if r.grid_too_small == with_eq {
        return format!(
            "grid too small for the part (or pitch too coarse): no pin-position triple \
             on the {k}×{k} grid reaches the three faces",
            k = g.grid
        );
    }
    let mut fails = Vec::new();
    if r.face_test > 0 {
        fails.push("the face test");
    }
    if r.cop_test > 0 {
        fails.push("the centre-of-pressure test");
    }
    if r.heights_out_of_range > 0 {
        fails.push("the height range");
    }
    if r.degenerate > 0 {
        fails.push("degeneracy");
    }
    if fails.is_empty() {
        "no candidate gave a grasp".to_owned()
    } else {
        format!("every candidate fails {}", join_or(&fails))
    }
}

fn details(r: &Rejections, g: &Gripper) -> String {
    let mut parts = vec![count(r.triples, "face triple", "face triples")];
    let mut push = |n: u64, what: String| {
        if n > 0 {
            parts.push(format!("{n} {what}"));
        }
    };
    push(r.not_spanning, "not positively spanning".to_owned());
    push(r.no_equilibrium, "without equilibrium".to_owned());
    push(
        r.grid_too_small,
        format!("with no candidate on the {k}×{k} grid", k = g.grid),
    );
    push(
        r.degenerate,
        if r.degenerate == 1 {
            "degenerate candidate"
        } else {
            "degenerate candidates"
        }
        .to_owned(),
    );
    push(r.face_test, "failing the face test".to_owned());
    push(r.cop_test, "failing the centre-of-pressure test".to_owned());
    push(
        r.heights_out_of_range,
        format!(
            "{} with no height combination within {} levels",
            if r.heights_out_of_range == 1 {
                "candidate"
            } else {
                "candidates"
            },
            g.height_levels
        ),
    );
    if r.triples == 0 {
        return String::new();
    }
    parts.join(", ")
}

/// `1 face triple`, `2 face triples`.
fn count(n: u64, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

fn join_or(items: &[&str]) -> String {
    match items {
        [] => String::new(),
        [one] => (*one).to_owned(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pingrip_geometry::SupportKind;

    fn bottom(r: Rejections) -> BottomSummary {
        BottomSummary {
            bottom: 0,
            kind: SupportKind::Face,
            normal: [0.0, 0.0, -1.0],
            grasps: 0,
            feasible_grasps: 0,
            prototypes: 0,
            candidates: Default::default(),
            rejections: r,
        }
    }

    #[test]
    fn grid_too_small_is_named() {
        let r = Rejections {
            triples: 1,
            grid_too_small: 1,
            ..Default::default()
        };
        let why = why_no_grasp(&bottom(r), &Gripper::default());
        assert!(why.starts_with("grid too small"), "{why}");
    }

    #[test]
    fn not_spanning_is_named_with_counts() {
        let r = Rejections {
            triples: 4,
            not_spanning: 4,
            ..Default::default()
        };
        let why = why_no_grasp(&bottom(r), &Gripper::default());
        assert!(
            why.starts_with("no positively spanning face triple"),
            "{why}"
        );
        assert!(why.contains("4 not positively spanning"), "{why}");
    }

    #[test]
    fn candidate_failures_are_listed() {
        let r = Rejections {
            triples: 1,
            face_test: 3,
            cop_test: 2,
            ..Default::default()
        };
        let why = why_no_grasp(&bottom(r), &Gripper::default());
        assert!(
            why.contains("the face test or the centre-of-pressure test"),
            "{why}"
        );
        assert!(
            why.contains("2 failing the centre-of-pressure test"),
            "{why}"
        );
    }
}
