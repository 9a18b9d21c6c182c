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
            "demands",
            "edges",
            "failures",
            "friction_survivors",
            "jammed",
            "max_error_mm",
            "other_pose",
            "reached",
            "sampled",
            "schema",
            "survivors"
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
    // One analysis per edge; with the cell's exact, frictionless default every edge
    // that reaches survives, and fewer work as the friction grows.
    let edges = doc["edges"].as_array().unwrap();
    assert_eq!(edges.len(), 30);
    for e in edges {
        let mut k: Vec<&str> = e.as_object().unwrap().keys().map(String::as_str).collect();
        k.sort_unstable();
        assert_eq!(
            k,
            [
                "error_mm",
                "friction_fails_above",
                "friction_tolerance",
                "from",
                "jaw_misplacement_mm",
                "outcome",
                "pin_misplacement_mm",
                "pin_misplacements_mm",
                "sensitivity",
                "to"
            ]
        );
    }
    assert_eq!(n("survivors"), n("reached"));
    assert_eq!(doc["demands"]["friction"], 0.0);
    let at: Vec<u64> = doc["friction_survivors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["edges"].as_u64().unwrap())
        .collect();
    assert_eq!(at.len(), 3);
    assert!(
        at.windows(2).all(|w| w[0] >= w[1]) && at[0] <= n("reached"),
        "{at:?}"
    );
}

/// A cell file of the default cell with `[actuation]` values of the test's own.
fn cell_with(name: &str, actuation: &str) -> String {
    let file = temp_dir(name).join("cell.toml");
    let base = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../deploy/cell.toml"
    ))
    .unwrap();
    let cut = base.find("[actuation]").unwrap();
    std::fs::write(&file, format!("{}[actuation]\n{actuation}\n", &base[..cut])).unwrap();
    file.to_str().unwrap().to_owned()
}

#[test]
fn a_robust_plan_keeps_to_edges_that_survive_and_runs_under_that_friction() {
    let p = plan();
    let (from, to) = (p["from"].to_string(), p["to"].to_string());
    let base = small();
    let robust = |extra: &[&str]| {
        let mut args = vec![
            "--artifact",
            artifact(),
            "--from",
            &from,
            "--to",
            &to,
            "--robust",
        ];
        args.extend_from_slice(extra);
        args.extend_from_slice(&["--json", "-"]);
        pingrip(&small_args("plan", &base, &args))
    };
    // Exact and frictionless: the nominal plan, every step checked once.
    let out = robust(&["--friction", "0"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["nodes"], p["nodes"]);
    let r = &doc["robust"];
    let steps = p["steps"].as_array().unwrap().len() as u64;
    assert_eq!(r["steps"].as_array().unwrap().len() as u64, steps);
    assert_eq!(
        (r["checked"].as_u64(), r["rejected"].as_u64()),
        (Some(steps), Some(0))
    );

    // Friction no edge tolerates: an error that says so, and what the search did.
    let out = robust(&["--friction", "5"]);
    assert!(!out.status.success());
    let err = stderr(&out);
    assert!(err.contains("no robust plan from node"), "{err}");
    assert!(err.contains("plate friction 5"), "{err}");
    assert!(err.contains("edges simulated"), "{err}");

    // Some friction and a jaw error: a plan whose every step tolerates them.
    let (mu, jaw, tol) = (0.02, 0.005, 0.5);
    let demands = [
        "--friction",
        "0.02",
        "--jaw-error",
        "0.005",
        "--tolerance-mm",
        "0.5",
    ];
    let out = robust(&demands);
    assert!(out.status.success(), "{}", stderr(&out));
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    for e in doc["robust"]["steps"].as_array().unwrap() {
        assert_eq!(e["outcome"], "reached", "{e}");
        assert!(
            e["friction_tolerance"].as_f64().is_none_or(|m| m > mu),
            "{e}"
        );
        let worst = e["jaw_misplacement_mm"].as_f64().unwrap();
        assert!(worst <= tol, "{e}");
    }
    // The simulator, with that friction and window in the cell, agrees.
    let cell = cell_with(
        "robust-cell",
        &format!("plate-friction = {mu}\njaw-error-mm = {jaw}"),
    );
    let file = temp_dir("robust-plan").join("plan.json");
    std::fs::write(&file, doc.to_string()).unwrap();
    let out = pingrip(&small_args(
        "simulate",
        &base,
        &[
            "--artifact",
            artifact(),
            "--cell",
            &cell,
            "--plan",
            file.to_str().unwrap(),
            "--tolerance-mm",
            "0.5",
        ],
    ));
    assert!(out.status.success(), "{}\n{}", stdout(&out), stderr(&out));
    assert!(
        stdout(&out).contains("plate friction 0.02"),
        "{}",
        stdout(&out)
    );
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
