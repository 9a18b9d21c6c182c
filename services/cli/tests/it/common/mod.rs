//! Running the built `pingrip` binary in tests.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use pingrip_test_fixtures::tetrahedron;

/// `pingrip` with `args`, $PINGRIP_CELL unset so the built-in cell is used.
pub fn pingrip(args: &[&str]) -> Output {
    pingrip_env(args, None)
}

/// `pingrip` with `args` and $PINGRIP_CELL set to `cell` (or unset).
pub fn pingrip_env(args: &[&str], cell: Option<&Path>) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_pingrip"));
    cmd.args(args)
        .env_remove("PINGRIP_CELL")
        .env_remove("RUST_LOG");
    if let Some(c) = cell {
        cmd.env("PINGRIP_CELL", c);
    }
    cmd.output().expect("the pingrip binary runs")
}

/// stdout as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A fresh directory for one test under cargo's temporary target directory.
pub fn temp_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("pingrip-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create the test directory");
    dir
}

/// Runs `grasps` on the tetrahedron with `extra` flags and `--json -`; the parsed JSON.
pub fn grasps_json(extra: &[&str]) -> serde_json::Value {
    let part = tetrahedron();
    let mut args = vec!["grasps", part.to_str().expect("utf-8 path"), "--json", "-"];
    args.extend_from_slice(extra);
    let out = pingrip(&args);
    assert!(out.status.success(), "pingrip failed: {}", stderr(&out));
    serde_json::from_slice(&out.stdout).expect("stdout is valid JSON")
}

/// Runs `args`, asserts success, returns stdout parsed as JSON (for `--json -`).
pub fn json_of(args: &[&str]) -> serde_json::Value {
    let out = pingrip(args);
    assert!(out.status.success(), "{args:?} failed: {}", stderr(&out));
    serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{args:?}: stdout is not JSON ({e}): {}", stdout(&out)))
}

/// Runs `args`, asserts exit status 1 with a `pingrip: ` message and no panic; the
/// message.
pub fn fails(args: &[&str]) -> String {
    let out = pingrip(args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "exit status of {args:?}: {err}");
    assert!(!err.contains("panicked"), "no panic: {err}");
    assert!(err.contains("pingrip: "), "{err}");
    err
}

/// `[PART, "--grid", "4"]`: the tetrahedron on a 4×4 plate, fast enough for tests.
pub fn small() -> Vec<String> {
    vec![
        tetrahedron().to_str().expect("utf-8 path").to_owned(),
        "--grid".to_owned(),
        "4".to_owned(),
    ]
}

/// `cmd` on [`small`] with `extra` flags.
pub fn small_args<'a>(cmd: &'a str, base: &'a [String], extra: &[&'a str]) -> Vec<&'a str> {
    let mut v = vec![cmd];
    v.extend(base.iter().map(String::as_str));
    v.extend_from_slice(extra);
    v
}
