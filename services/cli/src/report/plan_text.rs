//! The human form of a plan: one block per regrasp, the totals and the limit check.

use std::io::{self, Write};

use pingrip_planner::Gripper;
use pingrip_planner::ManipulationGraph;
use pingrip_planner::{LimitError, Plan};

use super::columns::mm;
use crate::node_spec::node_label;

/// What the plan text shows.
#[derive(Debug)]
pub struct PlanText<'a> {
    /// The graph the plan is in.
    pub graph: &'a ManipulationGraph,
    /// The gripper.
    pub gripper: &'a Gripper,
    /// The plan.
    pub plan: &'a Plan,
    /// Dijkstra on time (else BFS).
    pub fastest: bool,
    /// The check against the cell.
    pub limits: &'a Result<(), LimitError>,
}

/// Writes the plan.
pub fn write_plan(out: &mut dyn Write, p: &PlanText<'_>) -> io::Result<()> {
    let name = |n: u32| format!("node {n} ({})", node_label(p.graph, n));
    let (from, to) = match (p.plan.nodes.first(), p.plan.nodes.last()) {
        (Some(&a), Some(&b)) => (a, b),
        _ => return writeln!(out, "plan:    empty"),
    };
    let how = if p.fastest {
        "least actuation time, Dijkstra"
    } else {
        "fewest regrasps, BFS"
    };
    writeln!(
        out,
        "plan:    {} → {}: {} steps ({how}), {:.3} s",
        name(from),
        name(to),
        p.plan.steps.len(),
        p.plan.seconds
    )?;
    if p.plan.steps.is_empty() {
        writeln!(out, "         the part is already there: nothing to do")?;
    }
    for (i, s) in p.plan.steps.iter().enumerate() {
        writeln!(
            out,
            "step {}:  {} → {}, {:.3} s",
            i + 1,
            name(s.from),
            name(s.to),
            s.seconds
        )?;
        let retract: Vec<String> = s
            .retract
            .iter()
            .map(|[q, r]| format!("({q},{r})"))
            .collect();
        writeln!(out, "  retract   {}", retract.join(" "))?;
        let set: Vec<String> = s
            .set
            .iter()
            .map(|c| format!("(q {}, r {}, h {})", c.q, c.r, c.h))
            .collect();
        writeln!(out, "  set       {}", set.join(" "))?;
        writeln!(out, "  open to   {} mm (δ*′)", mm(s.open_to))?;
        writeln!(out, "  close to  {} mm (δ′0)", mm(s.close_to))?;
        let [x, y, th] = s.pose_after;
        writeln!(
            out,
            "  pose      x {} mm, y {} mm, θ {:.2}°",
            mm(x),
            mm(y),
            th.to_degrees()
        )?;
    }
    writeln!(
        out,
        "total:   {} steps, {:.3} s actuation",
        p.plan.steps.len(),
        p.plan.seconds
    )?;
    let g = p.gripper;
    match p.limits {
        Ok(()) => writeln!(
            out,
            "limits:  within the cell (jaw {}–{} mm, {k}×{k} plate, extensions 0..{})",
            g.jaw_min,
            g.jaw_max,
            g.height_levels.saturating_sub(1),
            k = g.grid
        ),
        Err(e) => writeln!(out, "limits:  VIOLATED: {e}"),
    }
}
