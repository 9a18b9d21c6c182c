//! `pingrip verify-graph PART`: random edges of the manipulation graph (or all of them)
//! executed in the simulated gripper, and how many reach their planned pose.

use std::io::Write;

use anyhow::anyhow;
use pingrip_gripper::sim::Timing;
use pingrip_gripper::verify::{StepRun, run_edge};
use rayon::prelude::*;

use crate::graph_source;
use crate::json_out::{JsonOut, emit, write_doc};
use crate::report::verify_json::VerifyDoc;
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
    let runs: Vec<StepRun> = edges
        .par_iter()
        .map(|&(s, t)| {
            run_edge(
                &run.part,
                &run.graph,
                gripper,
                s,
                t,
                timing,
                args.tolerance_mm,
            )
            .map_err(|e| anyhow!("edge {s} → {t}: {e}"))
        })
        .collect::<anyhow::Result<_>>()?;
    let doc = VerifyDoc::new(&runs);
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
                args.tolerance_mm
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
            Ok(())
        },
    )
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
