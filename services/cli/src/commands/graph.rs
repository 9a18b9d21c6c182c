//! `pingrip graph PART`: build or load the manipulation graph, print its summary,
//! optionally its JSON (`pingrip/graph@1`).

use std::io::Write;

use pingrip_planner::search::components;

use crate::cli::GraphArgs;
use crate::graph_source;
use crate::json_out::{JsonOut, emit, write_doc};
use crate::report::graph_json::GraphDoc;
use crate::report::graph_summary::write_graph_summary;

/// Builds (or loads) the graph and reports it.
pub fn run(args: &GraphArgs, out: &mut dyn Write, err: &mut dyn Write) -> anyhow::Result<()> {
    let json = JsonOut::open(args.json.as_deref())?;
    let run = graph_source::obtain(&args.source)?;
    let (count, _) = components(&run.graph.edges);
    let doc = GraphDoc::new(
        &run.part.name,
        &run.cell.gripper,
        &run.graph,
        run.paper,
        count,
    );
    emit(
        json,
        out,
        err,
        &format!("{} grasps", run.graph.grasps.len()),
        |w| write_doc(&doc, w),
        |w| write_graph_summary(w, &run, count),
    )
}
