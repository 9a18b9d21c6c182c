//! `pingrip grasps PART`: every immobilizing grasp, a summary table and optional JSON;
//! with `--best N`, the N best by a ranking metric.

use std::io::Write;
use std::time::Instant;

use pingrip_planner::PreparedPart;

use crate::cli::GraspsArgs;
use crate::enumeration::enumerate_within;
use crate::json_out::{JsonOut, emit};
use crate::progress::with_spinner;
use crate::ranking::rank_best;
use crate::report::grasps_json::GraspsDoc;
use crate::report::ranked::write_ranking;
use crate::report::table::{Summary, write_summary};

/// Runs the enumeration and reports. The summary goes to `out`, or to `err` when the
/// JSON goes to stdout (`--json -`), so that stdout stays valid JSON.
pub fn run(args: &GraspsArgs, out: &mut dyn Write, err: &mut dyn Write) -> anyhow::Result<()> {
    let cell = args.input.gripper.resolve()?;
    let t0 = Instant::now();
    let part = args.input.part.load(cell.coplanar_tolerance)?;
    let load_time = t0.elapsed();
    tracing::info!(part = %part.name, faces = part.faces.len(), bottoms = part.hull.len(), "part loaded");

    // Create the JSON file before the (possibly long) enumeration: a bad path fails
    // fast, and a failed run leaves no partial file (see `OutputFile`).
    let json = JsonOut::open(args.json.as_deref())?;

    let t1 = Instant::now();
    let prep = PreparedPart::new(&part, &cell.gripper);
    let run = enumerate_within(&prep, &cell.gripper, &args.input.limits, args.input.paper);
    let set = run.set;
    let enumerate_time = t1.elapsed();
    tracing::info!(
        grasps = set.grasps.len(),
        seconds = enumerate_time.as_secs_f64(),
        "enumeration done"
    );

    let ranking = args.best.map(|n| {
        let t = Instant::now();
        let n = usize::try_from(n).unwrap_or(usize::MAX);
        let r = with_spinner("ranking (ICS of every grasp)", || {
            rank_best(&prep, &set, &cell.gripper, args.input.paper, n, args.by)
        });
        tracing::info!(
            ranked = r.ranked,
            seconds = t.elapsed().as_secs_f64(),
            "ranked"
        );
        r
    });

    let summary = Summary {
        part: &part,
        cell: &cell,
        set: &set,
        estimate: &run.estimate,
        paper: args.input.paper,
        load_time,
        enumerate_time,
    };
    let doc = GraspsDoc::new(
        &part.name,
        &cell.gripper,
        &set,
        args.input.paper,
        ranking.as_ref(),
    );
    let listed = ranking.as_ref().map_or(set.grasps.len(), |r| r.best.len());
    emit(
        json,
        out,
        err,
        &format!("{listed} grasps"),
        |w| doc.write(w),
        |w| {
            write_summary(w, &summary)?;
            if let Some(r) = &ranking {
                writeln!(w)?;
                write_ranking(w, r, &|id| set.grasps[id].bottom, cell.gripper.pitch)?;
            }
            Ok(())
        },
    )
}
