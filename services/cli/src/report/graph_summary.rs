//! The human summary of a manipulation graph: counts, phase times and the artifact.

use std::io::{self, Write};
use std::time::Duration;

use pingrip_planner::persist::Provenance;

use super::table::{write_cell, write_part};
use crate::graph_source::GraphRun;

/// Writes the part, the cell and [`write_graph_lines`].
pub fn write_graph_summary(out: &mut dyn Write, run: &GraphRun, components: u32) -> io::Result<()> {
    write_part(out, &run.part)?;
    write_cell(out, &run.cell, run.paper)?;
    write_graph_lines(out, run, components)
}

/// The `graph:`, `grasps:`, `times:` and `artifact:` lines.
pub fn write_graph_lines(out: &mut dyn Write, run: &GraphRun, components: u32) -> io::Result<()> {
    let g = &run.graph;
    writeln!(
        out,
        "graph:   {} prototypes (layers), {} nodes, {} edges, {} components (weakly connected)",
        g.num_layers(),
        g.num_nodes(),
        g.edges.num_edges(),
        components
    )?;
    let which = if run.paper {
        "--paper: every Lemma-1 grasp"
    } else {
        "physically feasible grasps only"
    };
    match run.enumerated {
        Some(n) => writeln!(
            out,
            "grasps:  {} in the graph, of {n} enumerated ({which})",
            g.grasps.len()
        )?,
        None => writeln!(out, "grasps:  {} in the graph ({which})", g.grasps.len())?,
    }
    writeln!(out, "times:   {}", times(run))?;
    match (&run.artifact, &run.provenance) {
        (Some(a), Provenance::Loaded) => writeln!(
            out,
            "artifact: {} ({} bytes), loaded",
            a.path.display(),
            a.bytes
        ),
        (Some(a), Provenance::Built(why)) => writeln!(
            out,
            "artifact: {} ({} bytes), rebuilt and written: {why}",
            a.path.display(),
            a.bytes
        ),
        (None, _) => writeln!(
            out,
            "artifact: none (built in memory; --artifact FILE keeps it)"
        ),
    }
}

fn times(run: &GraphRun) -> String {
    let t = &run.times;
    let s = |d: Duration| format!("{:.3} s", d.as_secs_f64());
    let mut parts = vec![format!("part {}", s(t.part))];
    if let Some(d) = t.enumeration {
        parts.push(format!("enumeration {}", s(d)));
    }
    if let Some(b) = t.build {
        parts.push(format!("ICS {}", s(b.ics)));
        parts.push(format!("nodes {}", s(b.nodes)));
        parts.push(format!("edges {}", s(b.edges)));
    }
    if let Some(d) = t.load {
        parts.push(format!("load {} (ICS recomputed)", s(d)));
    }
    if let Some(d) = t.save {
        parts.push(format!("save {}", s(d)));
    }
    parts.join(", ")
}
