//! `pingrip plan PART --from NODE --to NODE`: the regrasps from one node to another
//! (fewest by default, fastest with `--fastest`), checked against the cell; or
//! `--reach NODE`, what a node can reach. With `--robust` the plan keeps to edges that
//! survive the plate's friction and the actuators' errors in the simulator.

use std::io::Write;

use anyhow::{anyhow, bail};
use pingrip_planner::check_limits;
use pingrip_planner::search::{components, reachable_from};
use pingrip_planner::{Objective, Plan};

use crate::cli::PlanArgs;
use crate::graph_source::{self, GraphRun};
use crate::json_out::{JsonOut, emit, write_doc};
use crate::node_spec::{NodeSpec, node_label};
use crate::reach::Reach;
use crate::report::graph_summary::write_graph_lines;
use crate::report::plan_json::PlanDoc;
use crate::report::plan_text::{PlanText, write_plan};
use crate::report::reach_text::write_reach;
use crate::robust_search::{RobustPlan, margins, robust_plan};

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
    let Some(nominal) = pingrip_planner::plan(graph, gripper, a, b, objective) else {
        return Err(unreachable(&run, a, b, &labels));
    };
    let robust = if args.robust {
        Some(robust_search(&run, (a, b), args, &nominal)?)
    } else {
        None
    };
    let plan = match robust.as_ref().and_then(|r| r.plan.as_ref()) {
        Some(p) => p,
        None => &nominal,
    };
    let limits = check_limits(plan, gripper);
    tracing::info!(steps = plan.steps.len(), seconds = plan.seconds, "planned");
    let mut doc = PlanDoc::new(
        &run.part.name,
        a,
        b,
        args.fastest,
        plan,
        limits.as_ref().err().map(ToString::to_string),
    );
    doc.robust = robust.as_ref();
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
                    plan,
                    fastest: args.fastest,
                    limits: &limits,
                },
            )?;
            match &robust {
                Some(r) => write_robust(w, r, nominal.steps.len()),
                None => Ok(()),
            }
        },
    )?;
    limits.map_err(|e| anyhow!("the plan exceeds the cell's limits: {e}"))
}

/// The `--robust` search; an error when no plan survives the demands.
fn robust_search(
    run: &GraphRun,
    (a, b): (u32, u32),
    args: &PlanArgs,
    nominal: &Plan,
) -> anyhow::Result<RobustPlan> {
    let demands = args.demands.demands(&run.cell.actuation);
    let found = robust_plan(run, (a, b), args.fastest, &demands, |checked, rejected| {
        tracing::info!(checked, rejected, "robust search: edges simulated");
    })?;
    if found.plan.is_none() {
        bail!(
            "no robust plan from node {a} to node {b}: every path has an edge that fails \
             under plate friction {}, jaw ±{} mm, pins ±{} mm and tolerance {} mm \
             ({} edges simulated, {} rejected; the nominal plan has {} steps)",
            demands.friction,
            demands.jaw_error_mm,
            demands.pin_error_mm,
            demands.tolerance_mm,
            found.checked,
            found.rejected,
            nominal.steps.len()
        );
    }
    Ok(found)
}

/// The robust search's lines: the demands, the search's cost and each step's margins.
fn write_robust(w: &mut dyn Write, r: &RobustPlan, nominal_steps: usize) -> std::io::Result<()> {
    let d = &r.demands;
    writeln!(
        w,
        "robust:  every step survives plate friction {}, jaw ±{} mm, pins ±{} mm \
         (tolerance {} mm)",
        d.friction, d.jaw_error_mm, d.pin_error_mm, d.tolerance_mm
    )?;
    writeln!(
        w,
        "search:  {} edges simulated, {} rejected, {} rounds; the nominal plan has {} steps",
        r.checked, r.rejected, r.rounds, nominal_steps
    )?;
    for (i, e) in r.steps.iter().enumerate() {
        writeln!(w, "  step {}: {}", i + 1, margins(e))?;
    }
    Ok(())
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
