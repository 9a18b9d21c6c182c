//! The commands that talk to a running cell (`up`, `status`, `submit`, `execute`,
//! `estop`, `resume`) and
//! `demo`, which starts one, runs the bundled tetrahedron end to end and stops it.

use std::io::Write;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{Context, bail};
use pingrip_client::{Client, ConnectOptions, DemoOptions, JobSpec, exe_dir};
use pingrip_deployment::DeployConfig;
use pingrip_runtime::{StatusError, query_status, write_status_table};
use pingrip_wire::PartFormat;
use pingrip_wire::pipeline::{INFEASIBLE_REASONS, JobPhase};

use crate::cli::{ActuatorArgs, DemoArgs, DeployArg, ExecuteArgs, SubmitArgs};
use crate::commands::execution::{StepProgress, pose_error};

/// The deployment file in force: `--deploy`, else `$PINGRIP_DEPLOY`, else
/// `deploy/pingrip.toml` (relative to the working directory).
pub fn deploy_path(arg: &DeployArg) -> PathBuf {
    arg.deploy
        .clone()
        .or_else(|| {
            std::env::var_os("PINGRIP_DEPLOY")
                .filter(|v| !v.is_empty())
                .map(PathBuf::from)
        })
        .unwrap_or_else(|| PathBuf::from("deploy/pingrip.toml"))
}

pub(crate) fn load_cell(arg: &DeployArg) -> anyhow::Result<DeployConfig> {
    let path = deploy_path(arg);
    Ok(DeployConfig::load(&path)?)
}

pub(crate) fn connect(arg: &DeployArg) -> anyhow::Result<Client> {
    let cell = load_cell(arg)?;
    let iox = cell
        .iceoryx_settings()
        .to_config()
        .context("the deployment's iceoryx2 settings")?;
    // No command here shows single grasps: the batches stay with graph-build.
    Client::connect_with(&iox, ConnectOptions { grasps: false })
        .map_err(|e| anyhow::anyhow!("connecting to the cell of {}: {e}", cell.path.display()))
}

/// `pingrip up`: the supervisor in the foreground (this process becomes it).
pub fn up(arg: &DeployArg) -> anyhow::Result<()> {
    use std::os::unix::process::CommandExt;
    let cell = load_cell(arg)?;
    let supervisor = exe_dir().join("pingrip-supervisor");
    if !supervisor.exists() {
        bail!(
            "{} not found: build the services first (cargo build --release --workspace --bins)",
            supervisor.display()
        );
    }
    let e = std::process::Command::new(&supervisor)
        .arg("--deploy")
        .arg(&cell.path)
        .arg("run")
        .exec();
    Err(e).with_context(|| format!("starting {}", supervisor.display()))
}

/// `pingrip status`: every child of the running supervisor.
pub fn status(arg: &DeployArg, out: &mut dyn Write) -> anyhow::Result<()> {
    let cell = load_cell(arg)?;
    let rows = cell
        .iceoryx_settings()
        .to_config()
        .map_err(StatusError::from)
        .and_then(|cfg| query_status(&cfg, Duration::from_secs(2)))
        .map_err(|e| anyhow::anyhow!("no supervisor answers for {}: {e}", cell.path.display()))?;
    write_status_table(out, &rows)?;
    Ok(())
}

/// The validated part as OBJ text in mm (its triangles, outward): what the cell's
/// services read, whatever format and unit the file had.
fn obj_text(part: &pingrip_geometry::Part) -> Vec<u8> {
    use std::fmt::Write as _;
    let mut s = String::with_capacity(40 * (part.vertices.len() + part.triangles.len()));
    for v in &part.vertices {
        let _ = writeln!(s, "v {:?} {:?} {:?}", v.x, v.y, v.z);
    }
    for t in &part.triangles {
        let _ = writeln!(s, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    s.into_bytes()
}

/// `pingrip submit PART`: a job to the running cell; waits for its graph.
pub fn submit(args: &SubmitArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let cell = args.gripper.resolve()?;
    let part = args.part.load(cell.coplanar_tolerance)?;
    crate::report::table::write_part(out, &part)?;
    let bytes = obj_text(&part);
    let format = PartFormat::Obj;
    let name = args
        .part
        .part
        .file_name()
        .map_or_else(|| "part".into(), |n| n.to_string_lossy().into_owned());
    let mut client = connect(&args.deploy)?;
    let t = Instant::now();
    let spec = JobSpec {
        name: &name,
        bytes: &bytes,
        format,
        gripper: &cell.gripper,
    };
    let job = client
        .submit(&spec, Duration::from_secs(args.timeout_s))
        .context("submitting the job")?;
    writeln!(
        out,
        "job {job} accepted ({:.1} ms)",
        t.elapsed().as_secs_f64() * 1e3
    )?;
    // The shards report their progress on a long job; a bar shows it on a terminal.
    let mut bar = crate::progress::CellProgress::new();
    let result = client
        .wait_graph(job, Duration::from_secs(args.timeout_s), |p| {
            tracing::info!(job = p.job, phase = ?p.phase, count = p.count, total = p.total, "progress");
            match p.phase {
                JobPhase::Progress => {
                    bar.update(p.shard, p.count);
                }
                JobPhase::Building | JobPhase::Ready | JobPhase::Failed | JobPhase::Cancelled => {
                    bar.finish()
                }
                _ => {}
            }
        })
        .context("waiting for the job's graph")?;
    drop(bar);
    writeln!(
        out,
        "job {job}: {} grasps, {} feasible; graph of {} nodes and {} edges ({:.1} ms)",
        result.grasps_found,
        result.grasp_count,
        result.nodes.len(),
        result.targets.len(),
        t.elapsed().as_secs_f64() * 1e3
    )?;
    let why: Vec<String> = INFEASIBLE_REASONS
        .iter()
        .zip(result.infeasible)
        .filter(|(_, n)| *n > 0)
        .map(|(r, n)| format!("{r} {n}"))
        .collect();
    if !why.is_empty() {
        writeln!(out, "  not feasible: {}", why.join(", "))?;
    }
    writeln!(
        out,
        "next: pingrip execute --job {job} --from NODE --to NODE"
    )?;
    Ok(())
}

/// `pingrip execute`: plan through path-search and execute on the actuator.
pub fn execute(args: &ExecuteArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let mut client = connect(&args.deploy)?;
    let timeout = Duration::from_secs(args.timeout_s);
    let t = Instant::now();
    let steps = client
        .plan(args.job, args.from, args.to, args.fastest, timeout)
        .context("planning through path-search")?;
    writeln!(
        out,
        "plan {} -> {}: {} steps ({:.2} ms)",
        args.from,
        args.to,
        steps.len(),
        t.elapsed().as_secs_f64() * 1e3
    )?;
    if args.plan_only {
        for (i, s) in steps.iter().enumerate() {
            writeln!(
                out,
                "  step {:>3}: open to {:.3} mm, close to {:.3} mm, pose ({:.3}, {:.3}) mm {:.2}°",
                i + 1,
                s.open_to,
                s.close_to,
                s.pose_after.x,
                s.pose_after.y,
                s.pose_after.theta.to_degrees()
            )?;
        }
        return Ok(());
    }
    let t = Instant::now();
    let progress = StepProgress::new(steps.len());
    let state = client.execute(args.job, &steps, timeout, |s| {
        tracing::info!(step = s.step, jaw = s.jaw_opening, "gripper");
        progress.step(s);
    });
    progress.finish();
    let state = state.context("executing the plan")?;
    writeln!(
        out,
        "executed {} steps ({:.1} ms): jaw {:.3} mm, part at ({:.3}, {:.3}) mm {:.2}°",
        steps.len(),
        t.elapsed().as_secs_f64() * 1e3,
        state.jaw_opening,
        state.pose.x,
        state.pose.y,
        state.pose.theta.to_degrees()
    )?;
    if let Some(end) = steps.last() {
        let e = pose_error(end.pose_after, state.pose);
        writeln!(
            out,
            "final pose error: {:.4} mm, {:.4}° from the plan's last pose",
            e.position_mm, e.angle_deg
        )?;
    }
    Ok(())
}

/// `pingrip estop`: the actuator's emergency stop.
pub fn estop(args: &ActuatorArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let mut client = connect(&args.deploy)?;
    let s = client
        .emergency_stop(Duration::from_secs(args.timeout_s))
        .context("the emergency stop")?;
    writeln!(
        out,
        "emergency stop in force (jaw {:.3} mm); `pingrip resume` lets plans run again",
        s.jaw_opening
    )?;
    Ok(())
}

/// `pingrip resume`: lifts the actuator's emergency stop.
pub fn resume(args: &ActuatorArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let mut client = connect(&args.deploy)?;
    client
        .resume(Duration::from_secs(args.timeout_s))
        .context("the resume")?;
    writeln!(out, "resumed: plans run again")?;
    Ok(())
}

/// `pingrip demo`.
pub fn demo(args: &DemoArgs) -> anyhow::Result<()> {
    let cell = args.gripper.resolve()?;
    let mut opts = DemoOptions {
        print: true,
        ..DemoOptions::default()
    };
    opts.gripper = pingrip_planner::Gripper {
        grid: args.gripper.grid.unwrap_or(4),
        ..cell.gripper
    };
    let report = pingrip_client::demo(&opts).map_err(|e| anyhow::anyhow!("demo failed: {e}"))?;
    if !report.clean_stop {
        bail!("the cell did not stop cleanly");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::obj_text;
    use pingrip_geometry::mesh::{LoadOptions, MeshFormat, load_part, parse_part};

    /// What `submit` sends for a CAD STL reads back in the cell as the same part.
    #[test]
    fn a_submitted_part_reads_back_as_the_same_part() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../deploy/parts/cad/minkowski_box.stl");
        let part = load_part(&path, &LoadOptions::default()).expect("the fixture loads");
        let sent = obj_text(&part);
        let back = parse_part(
            "minkowski_box.stl",
            &sent,
            MeshFormat::Obj,
            &LoadOptions::default(),
        )
        .expect("the cell reads it");
        assert_eq!(back.vertices, part.vertices);
        assert_eq!(back.triangles, part.triangles);
        assert_eq!(back.faces.len(), part.faces.len());
        assert_eq!(back.hull.len(), part.hull.len());
    }
}
