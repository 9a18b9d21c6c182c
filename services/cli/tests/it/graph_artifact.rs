//! `--artifact FILE`: written when missing, loaded when valid, and when stale, corrupt or
//! not an artifact at all, the reason is printed and the graph rebuilt and rewritten.

use std::path::Path;

use crate::common::{pingrip, small, small_args, stderr, stdout, temp_dir};
use serde_json::Value;

/// `graph` with the artifact and `extra`; (summary text, JSON).
fn graph_with(artifact: &Path, extra: &[&str]) -> (String, Value) {
    let base = small();
    let mut e = vec!["--artifact", artifact.to_str().unwrap(), "--json", "-"];
    e.extend_from_slice(extra);
    let out = pingrip(&small_args("graph", &base, &e));
    assert!(out.status.success(), "{}", stderr(&out));
    let doc = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    (stderr(&out), doc)
}

fn same_graph(a: &Value, b: &Value) {
    for k in ["nodes", "edges", "prototypes", "components", "grasps"] {
        assert_eq!(a[k], b[k], "`{k}` differs");
    }
}

#[test]
fn written_then_loaded() {
    let dir = temp_dir("artifact-load");
    let art = dir.join("tetra.graph");
    let (first, a) = graph_with(&art, &[]);
    assert!(first.contains("rebuilt and written"), "{first}");
    assert!(first.contains("no artifact yet"), "{first}");
    assert!(first.contains("save "), "save time: {first}");
    assert!(art.exists());
    let size = std::fs::metadata(&art).unwrap().len();
    assert!(first.contains(&format!("({size} bytes)")), "{first}");

    let (second, b) = graph_with(&art, &[]);
    assert!(second.contains("loaded"), "{second}");
    assert!(!second.contains("rebuilt"), "{second}");
    assert!(second.contains("load "), "load time: {second}");
    assert!(
        !second.contains("enumeration"),
        "no enumeration when loaded: {second}"
    );
    same_graph(&a, &b);
}

#[test]
fn corrupt_artifact_is_detected_and_rebuilt() {
    let dir = temp_dir("artifact-corrupt");
    let art = dir.join("tetra.graph");
    let (_, a) = graph_with(&art, &[]);
    let mut bytes = std::fs::read(&art).unwrap();
    let mid = bytes.len() / 2;
    for b in &mut bytes[mid..mid + 16] {
        *b ^= 0x5a;
    }
    std::fs::write(&art, &bytes).unwrap();

    let (text, b) = graph_with(&art, &[]);
    assert!(text.contains("corrupt"), "{text}");
    assert!(text.contains("rebuilt and written"), "{text}");
    same_graph(&a, &b);
    // Rewritten whole: the next run loads it.
    let (text, _) = graph_with(&art, &[]);
    assert!(text.contains("loaded"), "{text}");
}

#[test]
fn truncated_and_foreign_files_are_rebuilt() {
    let dir = temp_dir("artifact-foreign");
    let art = dir.join("tetra.graph");
    graph_with(&art, &[]);
    let bytes = std::fs::read(&art).unwrap();
    std::fs::write(&art, &bytes[..bytes.len() / 3]).unwrap();
    let (text, _) = graph_with(&art, &[]);
    assert!(text.contains("rebuilt and written"), "truncated: {text}");

    std::fs::write(&art, "not an artifact at all\n").unwrap();
    let (text, _) = graph_with(&art, &[]);
    assert!(text.contains("not a pingrip artifact"), "{text}");
    assert!(text.contains("rebuilt and written"), "{text}");
}

#[test]
fn stale_artifact_says_what_changed() {
    let dir = temp_dir("artifact-stale");
    let art = dir.join("tetra.graph");
    graph_with(&art, &[]);
    // --paper is another graph: stale, rebuilt for the new key.
    let (text, doc) = graph_with(&art, &["--paper"]);
    assert!(text.contains("stale"), "{text}");
    assert!(text.contains("the cell or --paper changed"), "{text}");
    assert_eq!(doc["paper"], true);
    let (text, _) = graph_with(&art, &["--paper"]);
    assert!(text.contains("loaded"), "{text}");
}

#[test]
fn plan_uses_the_artifact_too() {
    let dir = temp_dir("artifact-plan");
    let art = dir.join("tetra.graph");
    graph_with(&art, &[]);
    let base = small();
    let out = pingrip(&small_args(
        "plan",
        &base,
        &["--artifact", art.to_str().unwrap(), "--reach", "0"],
    ));
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stdout(&out).contains("loaded"), "{}", stdout(&out));
}

#[test]
fn unwritable_artifact_is_an_error_naming_the_flag() {
    let base = small();
    let out = pingrip(&small_args(
        "graph",
        &base,
        &["--artifact", "/nonexistent/dir/tetra.graph"],
    ));
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("--artifact /nonexistent/dir/tetra.graph"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}
