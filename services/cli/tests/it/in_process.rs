//! The library's `run` driven in-process (no binary): stdout and stderr are separate
//! writers, so `--json -` keeps stdout pure JSON and the summary goes to the other.

use std::path::Path;

use clap::Parser;
use pingrip_cli::cli::Cli;
use pingrip_test_fixtures::{cell_toml, tetrahedron};

fn utf8(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

fn run(args: &[&str]) -> (anyhow::Result<()>, String, String) {
    let part = tetrahedron();
    let cell = cell_toml();
    let (part, cell) = (utf8(&part), utf8(&cell));
    let mut argv = vec!["pingrip", "grasps", part, "--cell", cell];
    argv.extend_from_slice(args);
    let cli = Cli::try_parse_from(argv).expect("arguments parse");
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let r = pingrip_cli::run(&cli, &mut out, &mut err);
    (
        r,
        String::from_utf8(out).expect("utf-8"),
        String::from_utf8(err).expect("utf-8"),
    )
}

#[test]
fn summary_on_out_without_json() {
    let (r, out, err) = run(&[]);
    r.expect("runs");
    assert!(out.contains("P+S") && out.contains("total"), "{out}");
    assert!(err.is_empty(), "{err}");
}

#[test]
fn json_on_out_summary_on_err() {
    let (r, out, err) = run(&["--json", "-", "--grid", "3"]);
    r.expect("runs");
    let doc: serde_json::Value = serde_json::from_str(&out).expect("pure JSON");
    assert_eq!(doc["gripper"]["grid"], 3);
    assert!(err.contains("3×3 pins"), "{err}");
}

#[test]
fn invalid_flag_is_an_error_value_not_a_panic() {
    let (r, out, _) = run(&["--height-levels", "0"]);
    let e = r.expect_err("height-levels 0 is invalid");
    assert!(pingrip_cli::error_report(&e).contains("--height-levels 0"));
    assert!(out.is_empty());
}

#[test]
fn graph_and_plan_in_process() {
    let part = tetrahedron();
    let cell = cell_toml();
    let (part, cell) = (utf8(&part), utf8(&cell));
    let go = |args: &[&str]| {
        let mut argv = vec!["pingrip"];
        argv.extend_from_slice(args);
        argv.extend_from_slice(&[part, "--cell", cell, "--grid", "4"]);
        let cli = Cli::try_parse_from(argv).expect("arguments parse");
        let (mut out, mut err) = (Vec::new(), Vec::new());
        let r = pingrip_cli::run(&cli, &mut out, &mut err);
        (
            r,
            String::from_utf8(out).unwrap(),
            String::from_utf8(err).unwrap(),
        )
    };
    let (r, out, err) = go(&["graph", "--json", "-"]);
    r.expect("graph runs");
    let doc: serde_json::Value = serde_json::from_str(&out).expect("pure JSON");
    assert_eq!(doc["schema"], "pingrip/graph@1");
    assert!(err.contains("nodes"), "{err}");

    let (r, out, _) = go(&["plan", "--from", "0", "--to", "0"]);
    r.expect("a node reaches itself");
    assert!(out.contains("0 steps"), "{out}");

    let (r, _, _) = go(&["plan", "--reach", "99999999"]);
    let e = r.expect_err("no such node");
    assert!(pingrip_cli::error_report(&e).contains("--reach node 99999999"));
}
