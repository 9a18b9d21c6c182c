//! `pingrip report PART --out FILE.html`: one self-contained page to check a part's
//! grasps by: the part and cell, the Table-1 style counts per bottom, a gallery of
//! grasps, one grasp's inescapable region, the graph's statistics, a plan with one frame
//! per step, and the time of each phase. Every picture is inline SVG: the page needs
//! nothing but itself.

use std::fmt::Write as _;
use std::io::Write;
use std::time::Instant;

use anyhow::Context;
use pingrip_planner::ManipulationGraph;
use pingrip_planner::ics_input;
use pingrip_planner::search::components;
use pingrip_planner::{Objective, PreparedPart, build_graph};
use pingrip_render::{GraspScene, grasp_svg, ics_svg, plan_frames};

use crate::enumeration::enumerate_within;
use crate::render_args::ReportArgs;
use crate::report::table::{Summary, write_summary};

/// Grasps in the gallery, at most.
pub const GALLERY: usize = 6;

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Builds the page and writes it to `--out`.
pub fn run(args: &ReportArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let started = Instant::now();
    let cell = args.input.gripper.resolve()?;
    let t = Instant::now();
    let part = args.input.part.load(cell.coplanar_tolerance)?;
    let load_time = t.elapsed();
    let g = &cell.gripper;
    let t = Instant::now();
    let prep = PreparedPart::new(&part, g);
    let run = enumerate_within(&prep, g, &args.input.limits, args.input.paper);
    let enumerate_time = t.elapsed();
    let mut counts = Vec::new();
    write_summary(
        &mut counts,
        &Summary {
            part: &part,
            cell: &cell,
            set: &run.set,
            estimate: &run.estimate,
            paper: args.input.paper,
            load_time,
            enumerate_time,
        },
    )?;
    let set = run.set;
    let shown: Vec<usize> = {
        let pool: Vec<usize> = (0..set.grasps.len())
            .filter(|&i| args.input.paper || set.grasps[i].feasible())
            .collect();
        let pool = if pool.is_empty() {
            (0..set.grasps.len()).collect()
        } else {
            pool
        };
        let step = pool.len().div_ceil(GALLERY).max(1);
        pool.into_iter().step_by(step).take(GALLERY).collect()
    };
    let gallery: Vec<(usize, String)> = shown
        .iter()
        .map(|&i| {
            let scene = GraspScene::new(&part, &prep, g, &set.grasps[i]);
            (i, grasp_svg(&scene, &format!("grasp {i}")))
        })
        .collect();
    let ics = shown.first().map(|&i| {
        let grasp = &set.grasps[i];
        let region = pingrip_planner::ics::compute(&ics_input(&prep, grasp, g.step()));
        (
            i,
            region.delta0 * g.pitch,
            region.delta_star * g.pitch,
            ics_svg(&region, grasp.x, grasp.y, g.pitch, &format!("grasp {i}")),
        )
    });

    let t = Instant::now();
    let graph = build_graph(&prep, set, g, args.input.limits.budget());
    let graph_time = t.elapsed();

    let mut html = String::new();
    let title = format!("pingrip report: {}", part.name);
    let _ = write!(
        html,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title>\n\
         <style>body{{font-family:sans-serif;margin:2em;max-width:80em}}pre{{background:#f4f4f4;\
         padding:1em;overflow-x:auto}}figure{{display:inline-block;margin:0.5em;vertical-align:top}}\
         figure svg{{width:28em;height:auto;border:1px solid #ddd}}</style></head><body>\n<h1>{}</h1>\n",
        escape(&title),
        escape(&title)
    );
    let _ = write!(
        html,
        "<h2>Part, cell and counts per bottom</h2>\n<pre>{}</pre>\n",
        escape(&String::from_utf8_lossy(&counts))
    );
    let _ = writeln!(html, "<h2>Grasps</h2>");
    if gallery.is_empty() {
        let _ = writeln!(html, "<p>The part has no grasp on this cell.</p>");
    }
    for (i, svg) in &gallery {
        let _ = writeln!(
            html,
            "<figure class=\"grasp\">{svg}<figcaption>grasp {i}</figcaption></figure>"
        );
    }
    if let Some((i, d0, ds, svg)) = &ics {
        let _ = writeln!(
            html,
            "<h2>Inescapable region of grasp {i}</h2>\n<p>δ0 = {d0:.3} mm, δ* = {ds:.3} mm.</p>\n<figure class=\"ics\">{svg}</figure>"
        );
    }
    let mut plan_seconds = 0.0;
    match &graph {
        Ok(graph) => {
            let (count, _) = components(&graph.edges);
            let _ = writeln!(
                html,
                "<h2>Manipulation graph</h2>\n<p>{} prototypes (layers), {} nodes, {} edges, {} weakly connected components.</p>",
                graph.num_layers(),
                graph.num_nodes(),
                graph.edges.num_edges(),
                count
            );
            let t = Instant::now();
            if let Some((from, to)) = deepest_pair(graph) {
                if let Some(plan) =
                    pingrip_planner::plan(graph, g, from, to, Objective::FewestRegrasps)
                {
                    let _ = writeln!(
                        html,
                        "<h2>A plan</h2>\n<p>Node {from} → node {to}: {} steps, {:.3} s of actuation.</p>",
                        plan.steps.len(),
                        plan.seconds
                    );
                    for (k, svg) in plan_frames(&part, &prep, g, graph, &plan, &part.name)
                        .iter()
                        .enumerate()
                    {
                        let _ = writeln!(
                            html,
                            "<figure class=\"step\">{svg}<figcaption>step {}</figcaption></figure>",
                            k + 1
                        );
                    }
                }
            } else {
                let _ = writeln!(html, "<p>The graph has no edge: no plan to show.</p>");
            }
            plan_seconds = t.elapsed().as_secs_f64();
        }
        Err(e) => {
            let _ = writeln!(
                html,
                "<h2>Manipulation graph</h2>\n<p>Not built: {}</p>",
                escape(&e.to_string())
            );
        }
    }
    let _ = writeln!(
        html,
        "<h2>Timings</h2>\n<p>load {:.3} s, enumeration {:.3} s, graph {:.3} s, plan and frames {:.3} s, whole report {:.3} s.</p>\n</body></html>",
        load_time.as_secs_f64(),
        enumerate_time.as_secs_f64(),
        graph_time.as_secs_f64(),
        plan_seconds,
        started.elapsed().as_secs_f64()
    );
    std::fs::write(&args.out, html).with_context(|| format!("--out {}", args.out.display()))?;
    writeln!(out, "wrote {}", args.out.display())?;
    Ok(())
}

/// A start node and the node farthest from it in edges (breadth first, up to 20 000
/// nodes visited from each of up to 32 starts spread over the nodes with an edge): a
/// plan of several steps to show. `None` without an edge.
fn deepest_pair(graph: &ManipulationGraph) -> Option<(u32, u32)> {
    let n = graph.num_nodes();
    let starts: Vec<u32> = (0..n)
        .filter(|&v| !graph.edges.neighbors(v).is_empty())
        .collect();
    let step = starts.len().div_ceil(32).max(1);
    let mut depth = vec![u32::MAX; n as usize];
    let mut best: Option<(u32, u32, u32)> = None;
    for &from in starts.iter().step_by(step) {
        let mut touched = vec![from];
        depth[from as usize] = 0;
        let mut queue = std::collections::VecDeque::from([from]);
        let mut last = from;
        while let Some(v) = queue.pop_front() {
            last = v;
            if touched.len() > 20_000 {
                break;
            }
            for &w in graph.edges.neighbors(v) {
                if depth[w as usize] == u32::MAX {
                    depth[w as usize] = depth[v as usize] + 1;
                    touched.push(w);
                    queue.push_back(w);
                }
            }
        }
        let d = depth[last as usize];
        if best.is_none_or(|b| d > b.2) {
            best = Some((from, last, d));
        }
        for v in touched {
            depth[v as usize] = u32::MAX;
        }
    }
    best.filter(|b| b.2 > 0).map(|b| (b.0, b.1))
}
