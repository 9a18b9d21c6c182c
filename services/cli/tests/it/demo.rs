//! `pingrip demo` runs the whole cell end to end: it needs the service binaries next to
//! `pingrip` (the README's test command builds them first with `--bins`).

use std::process::Command;

#[test]
fn demo_runs_the_tetrahedron_from_job_to_executed_plan() {
    let exe = env!("CARGO_BIN_EXE_pingrip");
    let dir = std::path::Path::new(exe).parent().expect("binary dir");
    assert!(
        dir.join("pingrip-supervisor").exists() && dir.join("pingrip-grasp-enum").exists(),
        "service binaries missing next to {exe}: run `cargo build --workspace --bins` first"
    );
    let out = Command::new(exe)
        .arg("demo")
        .output()
        .expect("pingrip demo runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "demo failed: {text}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for phase in [
        "cell started",
        "grasps + graph",
        "plan",
        "execute",
        "cell stopped",
    ] {
        assert!(
            text.contains(phase),
            "demo output lacks phase {phase:?}:\n{text}"
        );
    }
    assert!(text.contains("steps"), "{text}");
}

#[test]
fn status_without_a_cell_is_a_clear_error() {
    let dir = std::env::temp_dir().join(format!("pingrip-status-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let cfg = dir.join("cell.toml");
    let root = format!("/tmp/pgs{}/", std::process::id());
    std::fs::write(
        &cfg,
        format!("[iceoryx2]\nprefix = \"pgs{}_\"\nroot-path = \"{root}\"\n\n[[service]]\nname = \"x\"\nbinary = \"/bin/true\"\n", std::process::id()),
    )
    .expect("writes config");
    let out = Command::new(env!("CARGO_BIN_EXE_pingrip"))
        .args(["status", "--deploy"])
        .arg(&cfg)
        .output()
        .expect("runs");
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("no supervisor") || err.contains("pingrip:"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&root);
    // The status query's node leaves the prefix's global segment: remove it.
    let prefix = format!("pgs{}_", std::process::id());
    for e in std::fs::read_dir("/dev/shm")
        .into_iter()
        .flatten()
        .flatten()
    {
        if e.file_name().to_string_lossy().starts_with(&prefix) {
            let _ = std::fs::remove_file(e.path());
        }
    }
}
