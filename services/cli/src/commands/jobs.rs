//! `pingrip jobs`, `cancel`, `forget`: the jobs of a cell. `jobs` and `forget` read
//! the job store directly (so they work with the cell down); `cancel` asks the running
//! cell's grasp-enum shards, which stop the job and mark it cancelled.

use std::io::Write;
use std::path::PathBuf;
use std::time::{Duration, SystemTime};

use anyhow::{Context, bail};
use pingrip_store::{JobState, JobStore, JobSummary};

use crate::cli::{CancelArgs, ForgetArgs, StoreArgs};
use crate::commands::online::{connect, deploy_path, load_cell};

/// Where the services' default `--data-dir` is.
const DEFAULT_DATA_DIR: &str = "/var/tmp/pingrip";

/// The job store's directory: `--data-dir`, else the deployment's `data-dir`, else
/// `$PINGRIP_DATA_DIR`, else the services' default.
pub fn data_dir(args: &StoreArgs) -> anyhow::Result<PathBuf> {
    if let Some(d) = &args.data_dir {
        return Ok(d.clone());
    }
    // A deployment named explicitly must load; the default one only if it is there.
    let named = args.deploy.deploy.is_some() || std::env::var_os("PINGRIP_DEPLOY").is_some();
    if (named || deploy_path(&args.deploy).is_file())
        && let Some(d) = load_cell(&args.deploy)?.data_dir()
    {
        return Ok(d);
    }
    Ok(std::env::var_os(pingrip_deployment::DATA_DIR_ENV)
        .filter(|v| !v.is_empty())
        .map_or_else(|| PathBuf::from(DEFAULT_DATA_DIR), PathBuf::from))
}

fn open_store(args: &StoreArgs) -> anyhow::Result<JobStore> {
    let dir = data_dir(args)?;
    if !dir.join("jobs").is_dir() {
        bail!("no job store at {} (no jobs/ directory)", dir.display());
    }
    JobStore::open(&dir).with_context(|| format!("opening the job store at {}", dir.display()))
}

/// A duration in the largest whole unit (`42 s`, `5 min`, `3 h`, `2 d`).
fn age(since: Option<SystemTime>) -> String {
    let Some(t) = since.and_then(|t| SystemTime::now().duration_since(t).ok()) else {
        return "?".into();
    };
    let s = t.as_secs();
    match s {
        0..120 => format!("{s} s"),
        120..7200 => format!("{} min", s / 60),
        7200..172_800 => format!("{} h", s / 3600),
        _ => format!("{} d", s / 86_400),
    }
}

/// Bytes in KiB or MiB.
fn size(bytes: u64) -> String {
    if bytes < 10 << 20 {
        format!("{} KiB", bytes.div_ceil(1024))
    } else {
        format!("{} MiB", bytes >> 20)
    }
}

/// Writes the jobs as a table, oldest first.
pub fn write_jobs(out: &mut dyn Write, jobs: &[JobSummary]) -> std::io::Result<()> {
    writeln!(
        out,
        "{:<20} {:<10} {:>8} {:>5} {:>10} {:>10} {:>7}  {:<24} REASON",
        "JOB", "STATE", "ATTEMPTS", "DIED", "PART", "RESULTS", "AGE", "NAME"
    )?;
    for j in jobs {
        writeln!(
            out,
            "{:<20} {:<10} {:>8} {:>5} {:>10} {:>10} {:>7}  {:<24} {}",
            j.job,
            j.state,
            j.attempts,
            j.died,
            size(j.part_bytes),
            size(j.result_bytes),
            age(j.stored_at),
            j.name,
            j.reason
        )?;
    }
    Ok(())
}

/// `pingrip jobs`.
pub fn list(args: &StoreArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let store = open_store(args)?;
    write_jobs(out, &store.summaries())?;
    Ok(())
}

/// `pingrip cancel JOB`.
pub fn cancel(args: &CancelArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let mut client = connect(&args.deploy)?;
    let running = client
        .cancel(args.job, Duration::from_secs(args.timeout_s))
        .with_context(|| format!("cancelling job {}", args.job))?;
    let how = if running > 0 {
        format!("stopped on {running} shard(s)")
    } else {
        "it was not running".into()
    };
    writeln!(out, "job {} cancelled ({how})", args.job)?;
    Ok(())
}

/// `pingrip forget JOB`.
pub fn forget(args: &ForgetArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let store = open_store(&args.store)?;
    let Some(j) = store.summary(args.job) else {
        bail!("job {} is not in the store", args.job);
    };
    if !args.force && !j.state.is_final() && j.state != JobState::Enumerated {
        bail!(
            "job {} is {}: a running cell would still work on it; `pingrip cancel {}` it \
             first, or --force",
            args.job,
            j.state,
            args.job
        );
    }
    store.forget(args.job)?;
    writeln!(out, "job {} ({}, {}) forgotten", args.job, j.name, j.state)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::DeployArg;
    use pingrip_store::JobMeta;

    #[test]
    fn jobs_lists_a_failed_job_and_forget_removes_it_but_not_a_pending_one() {
        let dir = tempfile::tempdir().expect("tempdir");
        let store = JobStore::open(dir.path()).expect("store");
        let meta = JobMeta {
            name: "plate.stl".into(),
            format: "obj".into(),
            gripper: pingrip_planner::Gripper::default(),
            shard_count: 2,
        };
        for job in [11, 12] {
            store.write_job(job, &meta, b"v 0 0 0\n").expect("job");
            store.mark_pending(job, 0).expect("pending");
        }
        store.begin_attempt(11, 0).expect("attempt");
        store.reap_attempt(11, 0).expect("reap");
        store.mark_failed(11, "memory limit").expect("failed");
        let args = StoreArgs {
            data_dir: Some(dir.path().to_path_buf()),
            deploy: DeployArg { deploy: None },
        };
        let mut out = Vec::new();
        list(&args, &mut out).expect("jobs");
        let text = String::from_utf8(out).expect("utf-8");
        let row = text
            .lines()
            .find(|l| l.starts_with("11 "))
            .expect("job 11 listed");
        assert!(
            row.contains("failed") && row.contains("memory limit"),
            "{row}"
        );
        assert!(row.contains("plate.stl"), "{row}");
        let forget_args = |job| ForgetArgs {
            job,
            force: false,
            store: StoreArgs {
                data_dir: Some(dir.path().to_path_buf()),
                deploy: DeployArg { deploy: None },
            },
        };
        let e = forget(&forget_args(12), &mut Vec::new()).expect_err("pending");
        assert!(e.to_string().contains("is pending"), "{e}");
        forget(&forget_args(11), &mut Vec::new()).expect("forget");
        assert_eq!(store.jobs(), [12]);
        let e = forget(&forget_args(11), &mut Vec::new()).expect_err("gone");
        assert!(e.to_string().contains("not in the store"), "{e}");
    }
}
