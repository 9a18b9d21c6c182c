//! `pingrip simulate` and `pingrip verify-graph`: a plan from `plan --json` runs in the
//! simulated gripper and reaches every planned pose; the same plan edited to close too
//! far jams and fails; `verify-graph` reports in exactly the `pingrip/verify@1` schema,
//! with counts that add up, and `--all` simulates every edge.

use std::sync::OnceLock;

use serde_json::Value;

use crate::common::{fails, json_of, pingrip, small, small_args, stderr, stdout, temp_dir};

/// The small tetrahedron's graph artifact, built once for this file.
fn artifact() -> &'static str {
    static ART: OnceLock<String> = OnceLock::new();
    ART.get_or_init(|| {
        let art = temp_dir("simulate").join("tetra.graph");
        let art = art.to_str().unwrap().to_owned();
        let base = small();
        let out = pingrip(&small_args("graph", &base, &["--artifact", &art]));
        assert!(out.status.success(), "{}", stderr(&out));
        art
    })
}

/// A plan of at least two steps on the small tetrahedron, as `plan --json` writes it.
fn plan() -> &'static Value {
    static PLAN: OnceLock<Value> = OnceLock::new();
    PLAN.get_or_init(|| {
        let base = small();
        let nodes = json_of(&small_args(
            "graph",
            &base,
            &["--artifact", artifact(), "--json", "-"],
        ))["nodes"]
            .as_u64()
            .unwrap();
        (0..nodes)
            .step_by((nodes / 40).max(1) as usize)
            .find_map(|s| {
                let s = s.to_string();
                let reach = json_of(&small_args(
                    "plan",
                    &base,
                    &["--artifact", artifact(), "--reach", &s, "--json", "-"],
                ));
                reach["nodes"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .rev()
                    .find_map(|t| {
                        let t = t.to_string();
                        let p = json_of(&small_args(
                            "plan",
                            &base,
                            &[
                                "--artifact",
                                artifact(),
                                "--from",
                                &s,
                                "--to",
                                &t,
                                "--json",
                                "-",
                            ],
                        ));
                        (p["steps"].as_array().unwrap().len() >= 2).then_some(p)
                    })
            })
            .expect("a node of the 4×4 tetrahedron graph has a plan of two steps or more")
    })
}

fn simulate(plan: &Value, name: &str) -> std::process::Output {
    let file = temp_dir(name).join("plan.json");
    std::fs::write(&file, plan.to_string()).unwrap();
    let base = small();
    pingrip(&small_args(
        "simulate",
        &base,
        &["--artifact", artifact(), "--plan", file.to_str().unwrap()],
    ))
}

#[test]
fn a_planned_path_reaches_every_pose_in_the_simulator() {
    let p = plan();
    let out = simulate(p, "simulate-ok");
    let text = stdout(&out);
    assert!(out.status.success(), "{}\n{text}", stderr(&out));
    let steps = p["steps"].as_array().unwrap();
    let rows: Vec<&str> = text.lines().filter(|l| l.ends_with("reached")).collect();
    assert_eq!(rows.len(), steps.len(), "{text}");
    for (row, step) in rows.iter().zip(steps) {
        // planned x, y from the plan file, then the simulated pose, then the error.
        let cols: Vec<&str> = row.split_whitespace().collect();
        let x: f64 = cols[2].parse().unwrap();
        let planned = step["pose_after"][0].as_f64().unwrap();
        assert!((x - planned).abs() < 1e-3, "{row} vs {step}");
        let err: f64 = cols[8].parse().unwrap();
        assert!(err <= 0.1, "{row}");
    }
    assert!(text.contains("simulated time:"), "{text}");
}

#[test]
fn a_plan_edited_to_close_too_far_jams() {
    let mut p = plan().clone();
    let close = p["steps"][0]["close_to"].as_f64().unwrap();
    p["steps"][0]["close_to"] = (close - 2.0).into();
    let out = simulate(&p, "simulate-jam");
    assert_eq!(out.status.code(), Some(1), "{}", stdout(&out));
    let text = stdout(&out);
    assert!(text.lines().any(|l| l.ends_with("jammed")), "{text}");
    assert!(
        stderr(&out).contains("fails in simulation: step 0 jammed"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn a_plan_that_does_not_chain_is_refused() {
    let mut p = plan().clone();
    p["steps"][1]["from"] = (p["steps"][0]["to"].as_u64().unwrap() + 1).into();
    let file = temp_dir("simulate-chain").join("plan.json");
    std::fs::write(&file, p.to_string()).unwrap();
    let base = small();
    let err = fails(&small_args(
        "simulate",
        &base,
        &["--artifact", artifact(), "--plan", file.to_str().unwrap()],
    ));
    assert!(err.contains("step 1 leaves node"), "{err}");
}

#[test]
fn verify_graph_reports_in_the_verify_schema() {
    let base = small();
    let doc = json_of(&small_args(
        "verify-graph",
        &base,
        &["--artifact", artifact(), "--sample", "30", "--json", "-"],
    ));
    let mut keys: Vec<&str> = doc
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        [
            "failures",
            "jammed",
            "max_error_mm",
            "other_pose",
            "reached",
            "sampled",
            "schema"
        ]
    );
    assert_eq!(doc["schema"], "pingrip/verify@1");
    let n = |k: &str| doc[k].as_u64().unwrap();
    assert_eq!(n("sampled"), 30);
    assert_eq!(n("reached") + n("other_pose") + n("jammed"), 30);
    let failures = doc["failures"].as_array().unwrap();
    assert_eq!(failures.len() as u64, 30 - n("reached"));
    for f in failures {
        let mut k: Vec<&str> = f.as_object().unwrap().keys().map(String::as_str).collect();
        k.sort_unstable();
        assert_eq!(k, ["error_mm", "from", "outcome", "to"]);
    }
    // The paper's argument holds on the tetrahedron: most edges reach their pose.
    assert!(n("reached") >= 27, "{doc}");
    assert!(doc["max_error_mm"].as_f64().unwrap() >= 0.0);
}

#[test]
fn verify_graph_all_simulates_every_edge() {
    // poly10 on a 2×2 plate: a few hundred edges.
    let part = concat!(env!("CARGO_MANIFEST_DIR"), "/../../deploy/parts/poly10.obj");
    let graph = json_of(&["graph", part, "--grid", "2", "--json", "-"]);
    let out = pingrip(&["verify-graph", part, "--grid", "2", "--all"]);
    let text = stdout(&out);
    assert!(out.status.success(), "{}", stderr(&out));
    let edges = graph["edges"].as_u64().unwrap();
    assert!(edges > 0);
    assert!(
        text.contains(&format!("simulated:  {edges} edges, all")),
        "{text}"
    );
}
