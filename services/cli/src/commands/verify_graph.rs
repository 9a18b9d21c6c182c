//! `pingrip verify-graph PART`: random edges of the manipulation graph (or all of them)
//! executed in the simulated gripper, and how many reach their planned pose.

use std::io::Write;

use anyhow::anyhow;
use pingrip_gripper::robust::{EdgeRobustness, edge_analysis};
use pingrip_gripper::sim::Timing;
use pingrip_gripper::verify::StepRun;
use rayon::prelude::*;

use std::sync::atomic::Ordering;

use crate::graph_source;
use crate::json_out::{JsonOut, emit, write_doc};
use crate::progress::with_progress;
use crate::report::verify_json::VerifyDoc;
use crate::robust_search::margins;
use crate::sim_args::VerifyGraphArgs;

/// Failures listed in the text output.
const SHOWN: usize = 10;

/// Simulates the sampled edges and reports.
pub fn run(args: &VerifyGraphArgs, out: &mut dyn Write, err: &mut dyn Write) -> anyhow::Result<()> {
    let json = JsonOut::open(args.json.as_deref())?;
    let run = graph_source::obtain(&args.source)?;
    let gripper = &run.cell.gripper;
    let mut edges: Vec<(u32, u32)> = run.graph.edges.edges().collect();
    if !args.all {
        sample(&mut edges, args.sample, args.seed);
    }
    let timing = Timing::of(gripper, run.cell.actuation.settle_s);
    let demands = args.demands.demands(&run.cell.actuation);
    let analysed: Vec<(StepRun, EdgeRobustness)> =
        with_progress(edges.len() as u64, "simulating edges", |done| {
            edges
                .par_iter()
                .map(|&e| {
                    let r = edge_analysis(&run.part, &run.graph, gripper, e, timing, &demands)
                        .map_err(|err| anyhow!("edge {} → {}: {err}", e.0, e.1));
                    done.fetch_add(1, Ordering::Relaxed);
                    r
                })
                .collect::<anyhow::Result<_>>()
        })?;
    let (runs, robust): (Vec<StepRun>, Vec<EdgeRobustness>) = analysed.into_iter().unzip();
    let doc = VerifyDoc::new(&runs, robust, demands);
    let total = run.graph.edges.num_edges();
    emit(
        json,
        out,
        err,
        &format!("{} edges verified", doc.sampled),
        |w| write_doc(&doc, w),
        |w| {
            writeln!(
                w,
                "part:       {} ({} nodes, {total} edges)",
                run.part.name,
                run.graph.nodes.nodes.len()
            )?;
            writeln!(
                w,
                "simulated:  {} edges{} (tolerance {} mm)",
                doc.sampled,
                if args.all { ", all" } else { " at random" },
                demands.tolerance_mm
            )?;
            writeln!(w, "reached:    {}", doc.reached)?;
            writeln!(w, "other pose: {}", doc.other_pose)?;
            writeln!(w, "jammed:     {}", doc.jammed)?;
            writeln!(
                w,
                "max error:  {:.4} mm (edges that did not jam)",
                doc.max_error_mm
            )?;
            for f in doc.failures.iter().take(SHOWN) {
                writeln!(
                    w,
                    "  {:>6} → {:<6} {:<10} {:.4} mm",
                    f.from, f.to, f.outcome, f.error_mm
                )?;
            }
            if doc.failures.len() > SHOWN {
                writeln!(w, "  … {} more failures", doc.failures.len() - SHOWN)?;
            }
            write_robustness(w, &doc)
        },
    )
}

/// The robustness lines: survivors of the demands and of each listed friction, and
/// the least robust edges.
fn write_robustness(w: &mut dyn Write, doc: &VerifyDoc) -> std::io::Result<()> {
    let d = &doc.demands;
    writeln!(
        w,
        "robust:     {} edges survive friction {}, jaw ±{} mm, pins ±{} mm",
        doc.survivors, d.friction, d.jaw_error_mm, d.pin_error_mm
    )?;
    let at: Vec<String> = doc
        .friction_survivors
        .iter()
        .map(|f| format!("μ {}: {}", f.friction, f.edges))
        .collect();
    writeln!(w, "friction:   edges that still work at {}", at.join(", "))?;
    let mut weakest: Vec<&EdgeRobustness> = doc
        .edges
        .iter()
        .filter(|e| e.outcome == pingrip_gripper::verify::Outcome::Reached)
        .collect();
    weakest.sort_by(|a, b| tolerance(a).total_cmp(&tolerance(b)));
    for e in weakest.iter().take(SHOWN) {
        writeln!(w, "  {:>6} → {:<6} {}", e.from, e.to, margins(e))?;
    }
    Ok(())
}

/// The friction an edge tolerates, `None` (any) as infinity.
fn tolerance(e: &EdgeRobustness) -> f64 {
    e.friction_tolerance.unwrap_or(f64::INFINITY)
}

/// Keeps `n` of `edges` chosen at random (a seeded partial Fisher–Yates shuffle), in
/// graph order.
fn sample(edges: &mut Vec<(u32, u32)>, n: usize, seed: u64) {
    if n >= edges.len() {
        return;
    }
    let mut state = seed;
    let mut next = || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    for i in 0..n {
        let j = i + (next() % (edges.len() - i) as u64) as usize;
        edges.swap(i, j);
    }
    edges.truncate(n);
    edges.sort_unstable();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sample_is_a_subset_without_repeats_and_depends_on_the_seed() {
        let all: Vec<(u32, u32)> = (0..50).map(|i| (i, i + 1)).collect();
        let mut a = all.clone();
        sample(&mut a, 10, 1);
        assert_eq!(a.len(), 10);
        assert!(a.windows(2).all(|w| w[0] < w[1]));
        assert!(a.iter().all(|e| all.contains(e)));
        let mut b = all.clone();
        sample(&mut b, 10, 2);
        assert_ne!(a, b);
        let mut c = all.clone();
        sample(&mut c, 80, 1);
        assert_eq!(c, all);
    }
}
