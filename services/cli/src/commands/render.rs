//! `pingrip render grasp PART --grasp ID`: the picture of one grasp, SVG (and PNG);
//! `pingrip render ics PART --grasp ID`: its inescapable region;
//! `pingrip render plan PART --from NODE --to NODE`: one frame per step of a plan.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use pingrip_geometry::Part;
use pingrip_planner::Reason;
use pingrip_planner::ics_input;
use pingrip_planner::{Grasp, Objective, PreparedPart};
use pingrip_render::{GraspScene, grasp_svg, ics_svg, plan_frames, svg_to_png};

use crate::enumeration::enumerate_within;
use crate::graph_source;
use crate::gripper_args::Cell;
use crate::render_args::{RenderGraspArgs, RenderPlanArgs, RenderWhat};

/// Runs `pingrip render …`.
pub fn run(what: &RenderWhat, out: &mut dyn Write) -> anyhow::Result<()> {
    match what {
        RenderWhat::Grasp(args) => grasp(args, out),
        RenderWhat::Ics(args) => ics(args, out),
        RenderWhat::Plan(args) => plan(args, out),
    }
}

/// The cell, the part, the prepared part and grasp `--grasp` of a render command.
struct Chosen {
    cell: Cell,
    part: Part,
    prep: PreparedPart,
    grasp: Grasp,
}

fn choose(args: &RenderGraspArgs) -> anyhow::Result<Chosen> {
    let cell = args.input.gripper.resolve()?;
    let part = args.input.part.load(cell.coplanar_tolerance)?;
    let prep = PreparedPart::new(&part, &cell.gripper);
    let mut set = enumerate_within(&prep, &cell.gripper, &args.input.limits, args.input.paper).set;
    if args.grasp >= set.grasps.len() {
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
    }
    let grasp = set.grasps.swap_remove(args.grasp);
    Ok(Chosen {
        cell,
        part,
        prep,
        grasp,
    })
}

/// `--out`, else `<part>-<what>-<ID>.svg`.
fn out_path(args: &RenderGraspArgs, what: &str) -> PathBuf {
    let stem = args
        .input
        .part
        .part
        .file_stem()
        .map_or_else(|| "part".into(), |s| s.to_string_lossy().into_owned());
    args.out
        .clone()
        .unwrap_or_else(|| format!("{stem}-{what}-{}.svg", args.grasp).into())
}

/// Writes `svg` to `path` and, with `--png`, its PNG.
fn write_picture(
    args: &RenderGraspArgs,
    svg: &str,
    path: &Path,
    out: &mut dyn Write,
) -> anyhow::Result<()> {
    std::fs::write(path, svg).with_context(|| format!("--out {}", path.display()))?;
    writeln!(out, "wrote {}", path.display())?;
    if let Some(png) = &args.png {
        let bytes = svg_to_png(svg, args.px_per_mm).context("rasterising the picture")?;
        std::fs::write(png, bytes).with_context(|| format!("--png {}", png.display()))?;
        writeln!(out, "wrote {}", png.display())?;
    }
    Ok(())
}

fn grasp(args: &RenderGraspArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let c = choose(args)?;
    let scene = GraspScene::new(&c.part, &c.prep, &c.cell.gripper, &c.grasp);
    let title = format!("{} grasp {}", c.part.name, args.grasp);
    write_picture(
        args,
        &grasp_svg(&scene, &title),
        &out_path(args, "grasp"),
        out,
    )?;
    let p = scene
        .pins
        .map(|p| format!("(q {}, r {}, h {})", p.q, p.r, p.h));
    let verdict = match c.grasp.feasibility.reason {
        Reason::Feasible => "feasible".to_owned(),
        r => format!("not feasible: {r}"),
    };
    writeln!(
        out,
        "grasp {}: bottom {}, pins {} {} {}, jaw {:.3} mm, {verdict}",
        args.grasp, c.grasp.bottom, p[0], p[1], p[2], scene.jaw
    )?;
    Ok(())
}

fn ics(args: &RenderGraspArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let c = choose(args)?;
    let g = &c.cell.gripper;
    let region = pingrip_planner::ics::compute(&ics_input(&c.prep, &c.grasp, g.step()));
    let title = format!("{} grasp {}", c.part.name, args.grasp);
    let svg = ics_svg(&region, c.grasp.x, c.grasp.y, g.pitch, &title);
    write_picture(args, &svg, &out_path(args, "ics"), out)?;
    if let Some(path) = &args.glb {
        let glb = pingrip_render::ics_glb(&region, c.grasp.x, c.grasp.y, g.pitch)
            .context("the region's surface")?;
        std::fs::write(path, glb).with_context(|| format!("--glb {}", path.display()))?;
        writeln!(out, "wrote {}", path.display())?;
    }
    writeln!(
        out,
        "grasp {}: δ0 {:.3} mm, δ* {:.3} mm (set by {:?})",
        args.grasp,
        region.delta0 * g.pitch,
        region.delta_star * g.pitch,
        region.critical.kind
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
    let scene = args.out_dir.join("plan.glb");
    let glb = pingrip_render::plan_glb(&run.part, &run.prep, gripper, graph, &plan)
        .context("the plan's 3-D scene")?;
    std::fs::write(&scene, glb).with_context(|| format!("writing {}", scene.display()))?;
    let animation = args.out_dir.join("plan.svg");
    std::fs::write(&animation, pingrip_render::animated_svg(&frames, 1.5))
        .with_context(|| format!("writing {}", animation.display()))?;
    writeln!(
        out,
        "plan:    node {from} → node {to}: {} steps, {:.3} s; {} frames, plan.svg (animated) and plan.glb (3-D) in {}",
        plan.steps.len(),
        plan.seconds,
        frames.len(),
        args.out_dir.display()
    )?;
    Ok(())
}
