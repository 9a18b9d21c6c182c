//! `pingrip render grasp PART --grasp ID`: the picture of one grasp, SVG (and PNG);
//! `pingrip render plan PART --from NODE --to NODE`: one frame per step of a plan.

use std::io::Write;

use anyhow::{Context, bail};
use pingrip_planner::Objective;
use pingrip_planner::PreparedPart;
use pingrip_render::{GraspScene, grasp_svg, plan_frames, svg_to_png};

use crate::enumeration::enumerate_within;
use crate::graph_source;
use crate::render_args::{RenderGraspArgs, RenderPlanArgs, RenderWhat};

/// Runs `pingrip render …`.
pub fn run(what: &RenderWhat, out: &mut dyn Write) -> anyhow::Result<()> {
    match what {
        RenderWhat::Grasp(args) => grasp(args, out),
        RenderWhat::Plan(args) => plan(args, out),
    }
}

fn grasp(args: &RenderGraspArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let cell = args.gripper.resolve()?;
    let part = args.part.load(cell.coplanar_tolerance)?;
    let prep = PreparedPart::new(&part, &cell.gripper);
    let set = enumerate_within(&prep, &cell.gripper, &args.limits, args.paper).set;
    let Some(grasp) = set.grasps.get(args.grasp) else {
        let partial = if set.partial.is_some() {
            " (the enumeration stopped early: raise the limits)"
        } else {
            ""
        };
        bail!(
            "--grasp {}: the part has {} grasps on this cell, ids 0..{}{partial}",
            args.grasp,
            set.grasps.len(),
            set.grasps.len().saturating_sub(1)
        );
    };
    let scene = GraspScene::new(&part, &prep, &cell.gripper, grasp);
    let stem = args
        .part
        .part
        .file_stem()
        .map_or_else(|| "part".into(), |s| s.to_string_lossy().into_owned());
    let title = format!("{} grasp {}", part.name, args.grasp);
    let svg = grasp_svg(&scene, &title);
    let path = args
        .out
        .clone()
        .unwrap_or_else(|| format!("{stem}-grasp-{}.svg", args.grasp).into());
    std::fs::write(&path, &svg).with_context(|| format!("--out {}", path.display()))?;
    writeln!(out, "wrote {}", path.display())?;
    if let Some(png) = &args.png {
        let bytes = svg_to_png(&svg, args.px_per_mm).context("rasterising the picture")?;
        std::fs::write(png, bytes).with_context(|| format!("--png {}", png.display()))?;
        writeln!(out, "wrote {}", png.display())?;
    }
    let p = scene
        .pins
        .map(|p| format!("(q {}, r {}, h {})", p.q, p.r, p.h));
    writeln!(
        out,
        "grasp {}: bottom {}, pins {} {} {}, jaw {:.3} mm, {}",
        args.grasp,
        grasp.bottom,
        p[0],
        p[1],
        p[2],
        scene.jaw,
        match &grasp.feasibility.reason {
            None => "feasible".to_owned(),
            Some(r) => format!("not feasible: {r}"),
        }
    )?;
    Ok(())
}

fn plan(args: &RenderPlanArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let run = graph_source::obtain(&args.source)?;
    let (graph, gripper) = (&run.graph, &run.cell.gripper);
    let k = gripper.grid;
    let from = args
        .from
        .resolve(graph, k)
        .map_err(|e| anyhow::anyhow!("--from {e}"))?;
    let to = args
        .to
        .resolve(graph, k)
        .map_err(|e| anyhow::anyhow!("--to {e}"))?;
    let objective = if args.fastest {
        Objective::Fastest
    } else {
        Objective::FewestRegrasps
    };
    let Some(plan) = pingrip_planner::plan(graph, gripper, from, to, objective) else {
        bail!("node {to} cannot be reached from node {from}: no plan to draw");
    };
    std::fs::create_dir_all(&args.out_dir)
        .with_context(|| format!("--out-dir {}", args.out_dir.display()))?;
    let frames = plan_frames(&run.part, &run.prep, gripper, graph, &plan, &run.part.name);
    for (i, svg) in frames.iter().enumerate() {
        let path = args.out_dir.join(format!("step-{}.svg", i + 1));
        std::fs::write(&path, svg).with_context(|| format!("writing {}", path.display()))?;
        if args.png {
            let png = path.with_extension("png");
            let bytes = svg_to_png(svg, args.px_per_mm).context("rasterising a frame")?;
            std::fs::write(&png, bytes).with_context(|| format!("writing {}", png.display()))?;
        }
    }
    writeln!(
        out,
        "plan:    node {from} → node {to}: {} steps, {:.3} s; {} frames in {}",
        plan.steps.len(),
        plan.seconds,
        frames.len(),
        args.out_dir.display()
    )?;
    Ok(())
}
