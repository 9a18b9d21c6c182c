//! The children's status as a text table (`pingrip status`, `pingrip-supervisor status`).

/// Writes the children's status as a table (one row per child instance): state, pid,
/// restarts, resident memory against its limit, the job it works on, and how its last
/// run ended, with the job it was on then.
pub fn write_status_table(
    out: &mut dyn std::io::Write,
    rows: &[pingrip_wire::ChildStatus],
) -> std::io::Result<()> {
    writeln!(
        out,
        "{:<20} {:>4} {:<9} {:>8} {:>8} {:>15} {:>20} LAST EXIT",
        "CHILD", "INST", "STATE", "PID", "RESTARTS", "MEMORY MiB", "JOB"
    )?;
    for r in rows {
        let memory = match (r.rss_kib, r.memory_limit_kib) {
            (0, _) => "-".to_string(),
            (rss, 0) => format!("{}", rss >> 10),
            (rss, limit) => format!("{}/{}", rss >> 10, limit >> 10),
        };
        let job = if r.job == 0 {
            "-".to_string()
        } else {
            r.job.to_string()
        };
        let on = if r.last_exit_job == 0 {
            String::new()
        } else {
            format!(" (on job {})", r.last_exit_job)
        };
        writeln!(
            out,
            "{:<20} {:>4} {:<9} {:>8} {:>8} {:>15} {:>20} {:?} {}{on}",
            r.name.to_string(),
            r.instance,
            format!("{:?}", r.state),
            r.pid,
            r.restarts,
            memory,
            job,
            r.last_exit,
            r.last_exit_value
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use pingrip_wire::{ChildStatus, ExitKind};

    #[test]
    fn a_row_shows_memory_job_and_the_job_of_the_last_exit() {
        let mut r = ChildStatus::new("grasp-enum", 1, 2);
        r.rss_kib = 300 << 10;
        r.memory_limit_kib = 1024 << 10;
        r.job = 42;
        r.last_exit = ExitKind::Hung;
        r.last_exit_value = 9;
        r.last_exit_job = 41;
        let mut out = Vec::new();
        write_status_table(&mut out, &[r]).unwrap();
        let text = String::from_utf8(out).unwrap();
        let row = text.lines().nth(1).unwrap();
        assert!(row.contains("300/1024"), "{row}");
        assert!(row.contains(" 42 "), "{row}");
        assert!(row.ends_with("Hung 9 (on job 41)"), "{row}");
    }
}
