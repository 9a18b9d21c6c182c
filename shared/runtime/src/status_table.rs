//! The children's status as a text table (`pingrip status`, `pingrip-supervisor status`).

/// Writes the children's status as a table (one row per child instance).
pub fn write_status_table(
    out: &mut dyn std::io::Write,
    rows: &[pingrip_wire::ChildStatus],
) -> std::io::Result<()> {
    writeln!(
        out,
        "{:<20} {:>4} {:<9} {:>8} {:>8} LAST EXIT",
        "CHILD", "INST", "STATE", "PID", "RESTARTS"
    )?;
    for r in rows {
        writeln!(
            out,
            "{:<20} {:>4} {:<9} {:>8} {:>8} {:?} {}",
            r.name.to_string(),
            r.instance,
            format!("{:?}", r.state),
            r.pid,
            r.restarts,
            r.last_exit,
            r.last_exit_value
        )?;
    }
    Ok(())
}
