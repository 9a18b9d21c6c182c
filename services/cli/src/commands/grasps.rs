//! `pingrip grasps PART`: every immobilizing grasp, a summary table and optional JSON.

use std::io::{BufWriter, Write};
use std::path::Path;
use std::time::Instant;

use anyhow::Context;
use pingrip_planner::grasp::enumerate::{enumerate, quadruples};
use pingrip_planner::{EnumerateOptions, PreparedPart};

use crate::cli::GraspsArgs;
use crate::output_file::OutputFile;
use crate::progress::with_progress;
use crate::report::grasps_json::GraspsDoc;
use crate::report::table::{Summary, write_summary};

/// Where `--json` goes.
enum JsonTarget {
    Stdout,
    File(OutputFile, String),
}

/// Runs the enumeration and reports. The summary goes to `out`, or to `err` when the
/// JSON goes to stdout (`--json -`), so that stdout stays valid JSON.
pub fn run(args: &GraspsArgs, out: &mut dyn Write, err: &mut dyn Write) -> anyhow::Result<()> {
    let cell = args.gripper.resolve()?;
    let t0 = Instant::now();
    let part = args.part.load(cell.coplanar_tolerance)?;
    let load_time = t0.elapsed();
    tracing::info!(part = %part.name, faces = part.faces.len(), bottoms = part.hull.len(), "part loaded");

    // Create the JSON file before the (possibly long) enumeration: a bad path fails
    // fast, and a failed run leaves no partial file (see `OutputFile`).
    let json = match args.json.as_deref() {
        None => None,
        Some(p) if p == Path::new("-") => Some(JsonTarget::Stdout),
        Some(p) => {
            let f = OutputFile::create(p)
                .with_context(|| format!("--json {}: cannot create the file", p.display()))?;
            Some(JsonTarget::File(f, p.display().to_string()))
        }
    };

    let t1 = Instant::now();
    let prep = PreparedPart::new(&part, &cell.gripper);
    let total = quadruples(&prep).len() as u64;
    let opts = EnumerateOptions::default();
    tracing::info!(quadruples = total, paper = args.paper, "enumerating");
    let set = with_progress(total, "grasps", |done| {
        enumerate(&prep, &cell.gripper, &opts, args.paper, Some(done))
    });
    let enumerate_time = t1.elapsed();
    tracing::info!(
        quadruples = total,
        grasps = set.grasps.len(),
        seconds = enumerate_time.as_secs_f64(),
        "enumeration done"
    );

    let summary = Summary {
        part: &part,
        cell: &cell,
        set: &set,
        paper: args.paper,
        load_time,
        enumerate_time,
    };
    let doc = GraspsDoc::new(&part.name, &cell.gripper, &set, args.paper);
    match json {
        None => write_summary(out, &summary).context("writing the summary")?,
        Some(JsonTarget::Stdout) => {
            doc.write(BufWriter::new(&mut *out))
                .context("writing the JSON to stdout")?;
            write_summary(err, &summary).context("writing the summary")?;
        }
        Some(JsonTarget::File(mut file, name)) => {
            doc.write(file.writer())
                .and_then(|()| file.commit())
                .with_context(|| format!("--json {name}: writing the file"))?;
            write_summary(out, &summary).context("writing the summary")?;
            writeln!(out, "json:    {name} ({} grasps)", set.grasps.len())
                .context("writing the summary")?;
        }
    }
    Ok(())
}
