//! `pingrip simulate PART --plan FILE`: a plan run in the simulated gripper, step by
//! step, with the planned pose, the simulated pose and the error.

use std::io::Write;

use anyhow::{Context, anyhow, bail};
use pingrip_gripper::sim::{ActuatorError, MotionSettings, Timing};
use pingrip_gripper::verify::{Outcome, device_at_node_with, run_step};
use pingrip_planner::PlanStep;
use serde::Deserialize;

use crate::graph_source;
use crate::sim_args::SimulateArgs;

/// The part of a `pingrip/plan@1` document the simulation needs.
#[derive(Debug, Deserialize)]
struct PlanFile {
    schema: String,
    steps: Vec<PlanStep>,
}

/// Runs the plan in the simulator and prints each step.
pub fn run(args: &SimulateArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let name = args.plan.display();
    let text = std::fs::read_to_string(&args.plan).with_context(|| format!("--plan {name}"))?;
    let plan: PlanFile =
        serde_json::from_str(&text).with_context(|| format!("--plan {name}: not a plan"))?;
    if plan.schema != crate::report::plan_json::SCHEMA {
        bail!(
            "--plan {name}: schema {:?}, expected {:?}",
            plan.schema,
            crate::report::plan_json::SCHEMA
        );
    }
    let Some(first) = plan.steps.first() else {
        bail!("--plan {name}: the plan has no steps");
    };
    for (i, w) in plan.steps.windows(2).enumerate() {
        if w[1].from != w[0].to {
            bail!(
                "--plan {name}: step {} leaves node {} but step {i} ends at node {}",
                i + 1,
                w[1].from,
                w[0].to
            );
        }
    }
    let run = graph_source::obtain(&args.source)?;
    let gripper = &run.cell.gripper;
    let timing = Timing::of(gripper, run.cell.actuation.settle_s);
    // The cell's plate friction; its jaw error as the jaw's in-position window (the
    // errors are bounds, not offsets: the actuators go where they are told).
    let a = &run.cell.actuation;
    let settings = MotionSettings {
        friction: a.plate_friction,
        ..MotionSettings::default()
    };
    let errors = ActuatorError::in_position(a.jaw_error_mm);
    let mut dev = device_at_node_with(
        &run.part, &run.graph, gripper, first.from, timing, settings, errors,
    )
    .map_err(|e| anyhow!("--plan {name}: the start node: {e}"))?;
    writeln!(
        out,
        "simulating {} steps of {name} on {} (bottom {}), tolerance {} mm, plate friction {}",
        plan.steps.len(),
        run.part.name,
        dev.scene().bottom,
        args.tolerance_mm,
        a.plate_friction
    )?;
    writeln!(
        out,
        "step  from→to      planned x, y mm, θ°           simulated x, y mm, θ°         error mm  outcome"
    )?;
    let pose = |p: [f64; 3]| format!("{:9.3} {:9.3} {:8.3}", p[0], p[1], p[2].to_degrees());
    let mut failed = None;
    for (i, step) in plan.steps.iter().enumerate() {
        let r = run_step(&mut dev, gripper, i, step, args.tolerance_mm)?;
        writeln!(
            out,
            "{i:>4}  {:>5}→{:<5}  {}  {}  {:>9.4}  {}",
            r.from,
            r.to,
            pose(r.planned),
            pose(r.simulated),
            r.error_mm,
            r.outcome.as_str()
        )?;
        if let Some(j) = &r.jam {
            writeln!(out, "      {j}")?;
        }
        if r.outcome != Outcome::Reached {
            failed = Some((i, r.outcome));
            if r.outcome == Outcome::Jammed {
                break;
            }
        }
    }
    writeln!(out, "simulated time: {:.2} s", dev.clock())?;
    match failed {
        None => Ok(()),
        Some((i, o)) => Err(anyhow!(
            "the plan fails in simulation: step {i} {}",
            if o == Outcome::Jammed {
                "jammed"
            } else {
                "ended off its planned pose"
            }
        )),
    }
}
