//! `pingrip graph --json`: the schema `pingrip/graph@1`, its counts against each other,
//! against the grasps of `pingrip grasps` and against the node layout of
//! docs/CONVENTIONS.md, "Manipulation graph" ((K − W)(K − Hgt) shifts per grasp).

use std::collections::BTreeSet;

use crate::common::{json_of, pingrip, small, small_args, stderr, stdout};
use serde_json::Value;

fn u(v: &Value) -> u64 {
    v.as_u64().unwrap_or_else(|| panic!("not a count: {v}"))
}

fn graph(extra: &[&str]) -> Value {
    let base = small();
    let mut e = vec!["--json", "-"];
    e.extend_from_slice(extra);
    json_of(&small_args("graph", &base, &e))
}

#[test]
fn schema_and_counts() {
    let doc = graph(&[]);
    assert_eq!(doc["schema"], "pingrip/graph@1");
    assert_eq!(doc["units"], "mm");
    assert_eq!(doc["paper"], false);
    assert_eq!(doc["gripper"]["grid"], 4);
    for k in ["nodes", "edges", "prototypes", "components"] {
        assert!(doc[k].is_u64(), "`{k}` is a count: {}", doc[k]);
    }
    let k = 4i64;
    let grasps = doc["grasps"].as_array().expect("grasps is a list");
    assert!(!grasps.is_empty());
    let mut nodes = 0;
    let mut layers = BTreeSet::new();
    for (i, g) in grasps.iter().enumerate() {
        // The grasps@1 record, plus the region.
        for key in [
            "id",
            "bottom",
            "pins",
            "jaw",
            "pose",
            "feasible",
            "infeasible_reason",
            "execution",
            "delta0",
            "delta_star",
        ] {
            assert!(g.get(key).is_some(), "`{key}` in {g}");
        }
        assert_eq!(u(&g["id"]), i as u64, "id = index in the graph");
        assert_eq!(g["feasible"], true, "without --paper only feasible grasps");
        let d0 = g["delta0"].as_f64().expect("delta0 in mm");
        assert!(
            (d0 - g["jaw"].as_f64().unwrap()).abs() < 1e-6,
            "δ0 is the grasp's jaw: {g}"
        );
        if let Some(ds) = g["delta_star"].as_f64() {
            assert!(ds >= d0 - 1e-9, "δ* ≥ δ0: {g}");
        } else {
            assert!(g["delta_star"].is_null());
        }
        let pins = g["pins"].as_array().unwrap();
        let max = |key: &str| pins.iter().map(|p| p[key].as_i64().unwrap()).max().unwrap();
        let (w, h) = (max("q"), max("r"));
        nodes += ((k - w).max(0) * (k - h).max(0)) as u64;
        let proto: Vec<(i64, i64, i64)> = pins
            .iter()
            .map(|p| {
                (
                    p["q"].as_i64().unwrap(),
                    p["r"].as_i64().unwrap(),
                    p["face"].as_i64().unwrap(),
                )
            })
            .collect();
        layers.insert((u(&g["bottom"]), proto));
    }
    assert_eq!(u(&doc["nodes"]), nodes, "nodes = Σ (K − W)(K − Hgt)");
    assert_eq!(u(&doc["prototypes"]), layers.len() as u64);
    let comps = u(&doc["components"]);
    assert!(comps >= 1 && comps <= u(&doc["nodes"]));
}

#[test]
fn graph_grasps_are_the_feasible_ones_or_all_with_paper() {
    let base = small();
    let all = json_of(&small_args("grasps", &base, &["--json", "-"]));
    let feasible = u(&all["summary"]["feasible_grasps"]);
    let g = graph(&[]);
    assert_eq!(g["grasps"].as_array().unwrap().len() as u64, feasible);
    let paper = graph(&["--paper"]);
    assert_eq!(paper["paper"], true);
    assert_eq!(
        paper["grasps"].as_array().unwrap().len() as u64,
        u(&all["summary"]["grasps"])
    );
    assert!(u(&paper["nodes"]) >= u(&g["nodes"]));
    // Same pins and poses, in the same order, for the feasible ones.
    let listed: Vec<&Value> = all["grasps"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|x| x["feasible"] == true)
        .collect();
    for (a, b) in listed.iter().zip(g["grasps"].as_array().unwrap()) {
        assert_eq!(a["pins"], b["pins"]);
        assert_eq!(a["pose"], b["pose"]);
    }
}

#[test]
fn summary_agrees_with_the_json() {
    let base = small();
    let out = pingrip(&small_args("graph", &base, &["--json", "-"]));
    assert!(out.status.success(), "{}", stderr(&out));
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    let text = stderr(&out);
    let line = format!(
        "graph:   {} prototypes (layers), {} nodes, {} edges, {} components",
        doc["prototypes"], doc["nodes"], doc["edges"], doc["components"]
    );
    assert!(text.contains(&line), "`{line}` in {text}");
    for phase in ["enumeration", "ICS", "nodes", "edges"] {
        assert!(
            text.contains(&format!("{phase} ")),
            "time of {phase}: {text}"
        );
    }
    assert!(text.contains("artifact: none"), "{text}");

    // Without --json the summary is on stdout.
    let out = pingrip(&small_args("graph", &base, &[]));
    assert!(out.status.success());
    assert!(stdout(&out).contains(&line));
}
