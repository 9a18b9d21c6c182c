//! `pingrip plan PART --from NODE --to NODE`: the regrasps from one node to another
//! (fewest by default, fastest with `--fastest`), checked against the cell; or
//! `--reach NODE`, what a node can reach.

use std::io::Write;

use anyhow::{anyhow, bail};
use pingrip_planner::Objective;
use pingrip_planner::check_limits;
use pingrip_planner::search::{components, reachable_from};

use crate::cli::PlanArgs;
use crate::graph_source::{self, GraphRun};
use crate::json_out::{JsonOut, emit, write_doc};
use crate::node_spec::{NodeSpec, node_label};
use crate::reach::Reach;
use crate::report::graph_summary::write_graph_lines;
use crate::report::plan_json::PlanDoc;
use crate::report::plan_text::{PlanText, write_plan};
use crate::report::reach_text::write_reach;

/// Plans, or reports reachability.
pub fn run(args: &PlanArgs, out: &mut dyn Write, err: &mut dyn Write) -> anyhow::Result<()> {
    let json = JsonOut::open(args.json.as_deref())?;
    let run = graph_source::obtain(&args.source)?;
    let k = run.cell.gripper.grid;
    let resolve = |flag: &str, spec: &NodeSpec| {
        spec.resolve(&run.graph, k)
            .map_err(|e| anyhow!("--{flag} {e}"))
    };
    let (count, labels) = components(&run.graph.edges);
    if let Some(spec) = &args.reach {
        let node = resolve("reach", spec)?;
        let reach = Reach::new(&run.graph, node, &labels);
        return emit(
            json,
            out,
            err,
            &format!("{} reachable nodes", reach.reachable),
            |w| write_doc(&reach, w),
            |w| {
                write_graph_lines(w, &run, count)?;
                write_reach(w, &reach, &node_label(&run.graph, node))
            },
        );
    }
    let (Some(from), Some(to)) = (&args.from, &args.to) else {
        bail!("give --from NODE and --to NODE, or --reach NODE");
    };
    let (a, b) = (resolve("from", from)?, resolve("to", to)?);
    let (graph, gripper) = (&run.graph, &run.cell.gripper);
    let objective = if args.fastest {
        Objective::Fastest
    } else {
        Objective::FewestRegrasps
    };
    let Some(plan) = pingrip_planner::plan(graph, gripper, a, b, objective) else {
        return Err(unreachable(&run, a, b, &labels));
    };
    let limits = check_limits(&plan, gripper);
    tracing::info!(steps = plan.steps.len(), seconds = plan.seconds, "planned");
    let doc = PlanDoc::new(
        &run.part.name,
        a,
        b,
        args.fastest,
        &plan,
        limits.as_ref().err().map(ToString::to_string),
    );
    emit(
        json,
        out,
        err,
        &format!("{} steps", plan.steps.len()),
        |w| write_doc(&doc, w),
        |w| {
            write_graph_lines(w, &run, count)?;
            write_plan(
                w,
                &PlanText {
                    graph,
                    gripper,
                    plan: &plan,
                    fastest: args.fastest,
                    limits: &limits,
                },
            )
        },
    )?;
    limits.map_err(|e| anyhow!("the plan exceeds the cell's limits: {e}"))
}

/// Why there is no plan from `a` to `b`, with the sizes of their components.
fn unreachable(run: &GraphRun, a: u32, b: u32, labels: &[u32]) -> anyhow::Error {
    let g = &run.graph;
    let size = |n: u32| labels.iter().filter(|&&l| l == labels[n as usize]).count();
    let bottom = |n: u32| g.grasps[g.nodes.nodes[n as usize].grasp as usize].bottom;
    let reached = reachable_from(&g.edges, a).len();
    let why = if bottom(a) != bottom(b) {
        format!(
            "the start is on bottom {} and the goal on bottom {}, and regrasps never change \
             the bottom support",
            bottom(a),
            bottom(b)
        )
    } else if labels[a as usize] != labels[b as usize] {
        "they are in different weakly connected components".to_owned()
    } else {
        "they share a weak component, but no edge path leads from the start to the goal".to_owned()
    };
    anyhow!(
        "no plan from node {a} ({}) to node {b} ({}): the goal is unreachable: {why} \
         (start's component: {}, goal's component: {}; the start reaches {})",
        node_label(g, a),
        node_label(g, b),
        nodes(size(a)),
        nodes(size(b)),
        nodes(reached)
    )
}

/// `1 node`, `2 nodes`.
fn nodes(n: usize) -> String {
    format!("{n} node{}", if n == 1 { "" } else { "s" })
}
