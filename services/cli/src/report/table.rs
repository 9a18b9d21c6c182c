//! The human summary of `pingrip grasps`: part, cell, one Table-1 style row per bottom
//! support, totals, why a bottom has no grasp, and the elapsed time.

use std::io::{self, Write};
use std::time::Duration;

use pingrip_geometry::{Part, Repairs};
use pingrip_planner::Estimate;
use pingrip_planner::GraspSet;

use crate::enumeration::estimate_line;

use super::why_none::why_no_grasp;
use crate::gripper_args::Cell;

/// What the summary shows.
#[derive(Debug)]
pub struct Summary<'a> {
    /// The loaded part.
    pub part: &'a Part,
    /// The cell in force.
    pub cell: &'a Cell,
    /// The enumeration's result.
    pub set: &'a GraspSet,
    /// What was estimated before it ran.
    pub estimate: &'a Estimate,
    /// Physical checks skipped.
    pub paper: bool,
    /// Time to load and validate the part.
    pub load_time: Duration,
    /// Time of the enumeration.
    pub enumerate_time: Duration,
}

const HEADER: [&str; 8] = ["bottom", "kind", "grasps", "feasible", "G", "N", "S", "P+S"];

/// Writes the summary.
pub fn write_summary(out: &mut dyn Write, s: &Summary<'_>) -> io::Result<()> {
    write_part(out, s.part)?;
    write_cell(out, s.cell, s.paper)?;
    writeln!(out, "work:    {}", estimate_line(s.estimate))?;
    writeln!(out)?;
    write_table(out, s)?;
    write_diagnostics(out, s)?;
    if let Some(p) = &s.set.partial {
        writeln!(
            out,
            "PARTIAL: stopped by the {} after {:.1} s, {} of {} work units done: the counts \
             above are of those units only",
            p.limit, p.seconds, p.units_done, p.units_total
        )?;
    }
    writeln!(
        out,
        "elapsed: {:.3} s (load {:.3} s, enumerate {:.3} s)",
        (s.load_time + s.enumerate_time).as_secs_f64(),
        s.load_time.as_secs_f64(),
        s.enumerate_time.as_secs_f64()
    )
}

/// The `part:` line (and its notes).
pub fn write_part(out: &mut dyn Write, part: &Part) -> io::Result<()> {
    let r = &part.report;
    writeln!(
        out,
        "part:    {}: {} triangles, {} planar faces after merging, {} convex faces, \
         {} bottom supports",
        part.name,
        r.triangles_in,
        r.planar_faces,
        r.convex_faces,
        part.hull.len()
    )?;
    writeln!(out, "repairs: {}", repairs_line(&r.repairs))?;
    for note in &r.remarks {
        writeln!(out, "note:    {note}")?;
    }
    Ok(())
}

/// The `repairs:` line: each count that is not zero, and the tolerances used.
pub fn repairs_line(r: &Repairs) -> String {
    let counts = [
        (r.vertices_merged, "vertices at equal positions merged"),
        (r.vertices_welded, "vertices welded"),
        (r.degenerate_dropped, "collapsed faces dropped"),
        (r.slivers_collapsed, "slivers collapsed"),
        (r.slivers_flipped, "slivers flipped"),
        (r.slivers_removed, "slivers dropped"),
        (r.unused_vertices, "unused vertices ignored"),
        (usize::from(r.inverted_fixed), "orientation flipped"),
    ];
    let made: Vec<String> = counts
        .iter()
        .filter(|(n, _)| *n > 0)
        .map(|(n, what)| format!("{n} {what}"))
        .collect();
    let made = if made.is_empty() {
        "none".to_owned()
    } else {
        made.join(", ")
    };
    format!(
        "{made} (weld {}, zero height {})",
        length(r.weld_mm),
        length(r.length_tolerance_mm)
    )
}

/// A small length in mm, `0 mm` or three significant digits.
fn length(mm: f64) -> String {
    if mm == 0.0 {
        "0 mm".to_owned()
    } else {
        format!("{mm:.3e} mm")
    }
}

/// The `cell:`, `gripper:` and `mode:` lines.
pub fn write_cell(out: &mut dyn Write, cell: &Cell, paper: bool) -> io::Result<()> {
    let g = &cell.gripper;
    let overrides = if cell.overrides.is_empty() {
        String::new()
    } else {
        format!(", overridden by {}", cell.overrides.join(" "))
    };
    writeln!(out, "cell:    {}{overrides}", cell.source)?;
    writeln!(
        out,
        "gripper: {k}×{k} pins, pitch {} mm, pin radius {} mm, {} heights × {} mm, jaw {}–{} mm",
        g.pitch,
        g.pin_radius,
        g.height_levels,
        g.height_step,
        g.jaw_min,
        g.jaw_max,
        k = g.grid
    )?;
    let mode = if paper {
        "paper (Lemma 1 only, physical checks skipped)"
    } else {
        "Lemma 1 + physical checks (jaw range, plate and shaft clearance)"
    };
    writeln!(out, "mode:    {mode}")
}

fn write_table(out: &mut dyn Write, s: &Summary<'_>) -> io::Result<()> {
    let mut rows: Vec<[String; 8]> = s
        .set
        .per_bottom
        .iter()
        .map(|b| {
            [
                b.bottom.to_string(),
                b.kind.as_str().to_owned(),
                b.grasps.to_string(),
                b.feasible_grasps.to_string(),
                b.prototypes.to_string(),
                b.candidates.none.to_string(),
                b.candidates.shell.to_string(),
                b.candidates.projection_shell.to_string(),
            ]
        })
        .collect();
    let sum = |f: &dyn Fn(&pingrip_planner::BottomSummary) -> u64| -> String {
        s.set.per_bottom.iter().map(f).sum::<u64>().to_string()
    };
    let total = [
        "total".to_owned(),
        String::new(),
        s.set.grasps.len().to_string(),
        s.set.feasible().to_string(),
        s.set.prototypes().to_string(),
        sum(&|b| b.candidates.none),
        sum(&|b| b.candidates.shell),
        sum(&|b| b.candidates.projection_shell),
    ];
    let header = HEADER.map(str::to_owned);
    let mut widths = header.clone().map(|h| h.chars().count());
    for row in rows.iter().chain([&total]) {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let line = |out: &mut dyn Write, row: &[String; 8]| -> io::Result<()> {
        let mut text = String::new();
        for (i, (cell, w)) in row.iter().zip(widths).enumerate() {
            if i > 0 {
                text.push_str("  ");
            }
            // The kind is text: left-aligned; every other column is a number.
            if i == 1 {
                text.push_str(&format!("{cell:<w$}"));
            } else {
                text.push_str(&format!("{cell:>w$}"));
            }
        }
        writeln!(out, "{}", text.trim_end())
    };
    line(out, &header)?;
    let rule: usize = widths.iter().sum::<usize>() + 2 * (widths.len() - 1);
    writeln!(out, "{}", "-".repeat(rule))?;
    for row in &mut rows {
        line(out, row)?;
    }
    writeln!(out, "{}", "-".repeat(rule))?;
    line(out, &total)
}

fn write_diagnostics(out: &mut dyn Write, s: &Summary<'_>) -> io::Result<()> {
    let g = &s.cell.gripper;
    if s.set.per_bottom.is_empty() {
        return writeln!(out, "no grasp: the part has no bottom support");
    }
    if s.set.grasps.is_empty() {
        writeln!(out, "no grasp on any bottom support:")?;
    }
    for b in &s.set.per_bottom {
        if b.grasps == 0 {
            writeln!(out, "bottom {}: no grasp: {}", b.bottom, why_no_grasp(b, g))?;
        } else if b.feasible_grasps == 0 {
            let first = s
                .set
                .grasps
                .iter()
                .find(|x| x.bottom == b.bottom)
                .map_or_else(
                    || "unknown".to_owned(),
                    |x| x.feasibility.reason.to_string(),
                );
            writeln!(
                out,
                "bottom {}: {} grasps, none physically feasible (first: {first})",
                b.bottom, b.grasps
            )?;
        }
    }
    Ok(())
}
