//! `pingrip grasps --json`: the schema `pingrip/grasps@1` other tools read, pinned field
//! by field, and counts that agree with each other.

use std::collections::BTreeSet;

use crate::common::{grasps_json, pingrip, stderr, stdout, temp_dir};
use pingrip_test_fixtures::tetrahedron;
use serde_json::Value;

/// The keys of a JSON object.
fn keys(v: &Value) -> BTreeSet<&str> {
    v.as_object()
        .unwrap_or_else(|| panic!("not an object: {v}"))
        .keys()
        .map(String::as_str)
        .collect()
}

/// `required` are all present; nothing else is present but `extra` (a renamed or dropped
/// field fails here, and so does an undocumented new one).
fn assert_keys(v: &Value, required: &[&str], extra: &[&str]) {
    let have = keys(v);
    for k in required {
        assert!(have.contains(k), "missing `{k}` in {have:?}");
    }
    let allowed: BTreeSet<&str> = required.iter().chain(extra).copied().collect();
    assert_eq!(have, allowed, "unexpected keys");
}

fn u(v: &Value) -> u64 {
    v.as_u64().unwrap_or_else(|| panic!("not a count: {v}"))
}

#[test]
fn schema_and_field_names() {
    let doc = grasps_json(&[]);
    assert_keys(
        &doc,
        &["schema", "units", "gripper", "summary", "grasps"],
        &["part", "paper"],
    );
    assert_eq!(doc["schema"], "pingrip/grasps@1");
    assert_eq!(doc["units"], "mm");
    assert_eq!(doc["part"], "tetrahedron.obj");
    assert_eq!(doc["paper"], false);

    let g = &doc["gripper"];
    assert_keys(
        g,
        &[
            "grid",
            "pitch",
            "pin_radius",
            "height_levels",
            "height_step",
        ],
        &["jaw_min", "jaw_max"],
    );
    assert_eq!(g["grid"], 8);
    assert_eq!(g["pitch"], 10.0);
    assert_eq!(g["pin_radius"], 1.0);
    assert_eq!(g["height_levels"], 10);
    assert_eq!(g["height_step"], 2.5);

    let s = &doc["summary"];
    assert_keys(
        s,
        &["grasps", "prototypes", "feasible_grasps", "per_bottom"],
        &["partial"],
    );
    let per_bottom = s["per_bottom"].as_array().expect("per_bottom is a list");
    assert_eq!(per_bottom.len(), 4, "a tetrahedron has 4 bottom supports");
    for (i, b) in per_bottom.iter().enumerate() {
        assert_keys(
            b,
            &[
                "bottom",
                "kind",
                "normal",
                "grasps",
                "prototypes",
                "candidates",
            ],
            &["feasible_grasps", "rejections"],
        );
        assert_eq!(u(&b["bottom"]), i as u64);
        assert_keys(
            &b["rejections"],
            &[
                "triples",
                "not_spanning",
                "no_equilibrium",
                "grid_too_small",
                "degenerate",
                "face_test",
                "cop_test",
                "heights_out_of_range",
            ],
            &[],
        );
        assert_eq!(b["kind"], "face");
        let n: Vec<f64> = b["normal"]
            .as_array()
            .expect("normal is a list")
            .iter()
            .map(|x| x.as_f64().expect("a number"))
            .collect();
        assert_eq!(n.len(), 3);
        let norm = n.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!((norm - 1.0).abs() < 1e-9, "normal is a unit vector: {n:?}");
        assert_keys(
            &b["candidates"],
            &["none", "shell", "projection_shell"],
            &[],
        );
    }

    let grasps = doc["grasps"].as_array().expect("grasps is a list");
    assert!(
        !grasps.is_empty(),
        "the tetrahedron has grasps on an 8×8 grid"
    );
    for (i, g) in grasps.iter().enumerate() {
        assert_keys(
            g,
            &[
                "id",
                "bottom",
                "pins",
                "jaw",
                "pose",
                "feasible",
                "infeasible_reason",
            ],
            &["execution"],
        );
        assert_eq!(u(&g["id"]), i as u64);
        assert!(u(&g["bottom"]) < 4);
        let pins = g["pins"].as_array().expect("pins is a list");
        assert_eq!(pins.len(), 3);
        for p in pins {
            assert_keys(p, &["q", "r", "h", "face", "contact"], &[]);
            for k in ["q", "r", "h", "face"] {
                assert!(p[k].is_i64(), "{k} is an integer: {p}");
            }
            assert_eq!(p["contact"].as_array().map(Vec::len), Some(3));
        }
        // Normalised prototype and heights.
        for k in ["q", "r", "h"] {
            let min = pins.iter().map(|p| p[k].as_i64().unwrap()).min();
            assert_eq!(min, Some(0), "min {k} = 0 in {g}");
        }
        assert!(g["jaw"].is_f64());
        assert_keys(&g["pose"], &["x", "y", "theta"], &[]);
        assert_keys(&g["execution"], &["height_offset", "jaw"], &[]);
        let feasible = g["feasible"].as_bool().expect("feasible is a bool");
        if feasible {
            assert!(g["infeasible_reason"].is_null());
        } else {
            assert!(g["infeasible_reason"].is_string(), "a reason: {g}");
        }
    }
}

#[test]
fn counts_are_consistent() {
    let doc = grasps_json(&[]);
    let s = &doc["summary"];
    let grasps = doc["grasps"].as_array().unwrap();
    let per_bottom = s["per_bottom"].as_array().unwrap();
    assert_eq!(u(&s["grasps"]), grasps.len() as u64);
    let feasible = grasps.iter().filter(|g| g["feasible"] == true).count() as u64;
    assert_eq!(u(&s["feasible_grasps"]), feasible);
    let sum = |k: &str| per_bottom.iter().map(|b| u(&b[k])).sum::<u64>();
    assert_eq!(sum("grasps"), u(&s["grasps"]));
    assert_eq!(sum("feasible_grasps"), u(&s["feasible_grasps"]));
    // Distinct prototypes over all bottoms: at most the per-bottom sum.
    assert!(u(&s["prototypes"]) <= sum("prototypes"));
    assert!(u(&s["prototypes"]) > 0);
    for b in per_bottom {
        let i = u(&b["bottom"]);
        let on_b: Vec<&Value> = grasps.iter().filter(|g| u(&g["bottom"]) == i).collect();
        assert_eq!(u(&b["grasps"]), on_b.len() as u64);
        assert!(u(&b["prototypes"]) <= u(&b["grasps"]));
        assert!(u(&b["feasible_grasps"]) <= u(&b["grasps"]));
        let c = &b["candidates"];
        // Pruning only removes candidates.
        assert!(u(&c["projection_shell"]) <= u(&c["shell"]));
        assert!(u(&c["shell"]) <= u(&c["none"]));
    }
}

#[test]
fn lengths_are_millimetres() {
    // The part in cm with every gripper length ×10 is the same problem in grid units:
    // the same grasps in the same order, every length in mm ×10, angles unchanged.
    let a = grasps_json(&["--paper"]);
    let b = grasps_json(&[
        "--paper",
        "--unit",
        "cm",
        "--pitch",
        "100",
        "--pin-radius",
        "10",
        "--height-step",
        "25",
    ]);
    let (ga, gb) = (
        a["grasps"].as_array().unwrap(),
        b["grasps"].as_array().unwrap(),
    );
    assert!(!ga.is_empty());
    assert_eq!(ga.len(), gb.len());
    let close = |x: &Value, y: &Value, scale: f64| {
        let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
        assert!(
            (x * scale - y).abs() <= 1e-6 * (1.0 + y.abs()),
            "{x} × {scale} != {y}"
        );
    };
    for (x, y) in ga.iter().zip(gb) {
        close(&x["jaw"], &y["jaw"], 10.0);
        close(&x["pose"]["x"], &y["pose"]["x"], 10.0);
        close(&x["pose"]["y"], &y["pose"]["y"], 10.0);
        close(&x["pose"]["theta"], &y["pose"]["theta"], 1.0);
        close(&x["execution"]["jaw"], &y["execution"]["jaw"], 10.0);
        for (p, q) in x["pins"]
            .as_array()
            .unwrap()
            .iter()
            .zip(y["pins"].as_array().unwrap())
        {
            assert_eq!((&p["q"], &p["r"], &p["h"]), (&q["q"], &q["r"], &q["h"]));
            for k in 0..3 {
                close(&p["contact"][k], &q["contact"][k], 10.0);
            }
        }
    }
}

#[test]
fn flags_override_the_cell() {
    let doc = grasps_json(&["--grid", "4", "--height-levels", "6"]);
    assert_eq!(doc["gripper"]["grid"], 4);
    assert_eq!(doc["gripper"]["height_levels"], 6);
    for g in doc["grasps"].as_array().unwrap() {
        for p in g["pins"].as_array().unwrap() {
            assert!(p["q"].as_i64().unwrap() < 4 && p["r"].as_i64().unwrap() < 4);
            assert!(p["h"].as_i64().unwrap() < 6);
        }
    }
    let part = tetrahedron();
    let out = pingrip(&["grasps", part.to_str().unwrap(), "--grid", "4"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains("4×4 pins"), "{text}");
    assert!(text.contains("overridden by --grid 4"), "{text}");
}

#[test]
fn paper_lists_at_least_as_many_as_feasible() {
    let checked = grasps_json(&[]);
    let paper = grasps_json(&["--paper"]);
    assert_eq!(paper["paper"], true);
    let n = |d: &Value, k: &str| u(&d["summary"][k]);
    // Lemma 1 does not depend on the physical checks: the same grasps are listed.
    assert_eq!(n(&paper, "grasps"), n(&checked, "grasps"));
    assert!(n(&paper, "grasps") >= n(&checked, "feasible_grasps"));
    assert_eq!(n(&paper, "feasible_grasps"), n(&paper, "grasps"));
    assert!(
        paper["grasps"]
            .as_array()
            .unwrap()
            .iter()
            .all(|g| g["feasible"] == true && g["infeasible_reason"].is_null())
    );
}

#[test]
fn json_file_and_summary_on_stdout() {
    let dir = temp_dir("json-file");
    let file = dir.join("grasps.json");
    let part = tetrahedron();
    let out = pingrip(&[
        "grasps",
        part.to_str().unwrap(),
        "--json",
        file.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let doc: Value = serde_json::from_slice(&std::fs::read(&file).unwrap()).unwrap();
    assert_eq!(doc["schema"], "pingrip/grasps@1");
    let text = stdout(&out);
    assert!(text.contains("tetrahedron.obj"), "{text}");
    assert!(text.contains("total"), "{text}");
}

#[test]
fn json_to_stdout_puts_the_summary_on_stderr() {
    let part = tetrahedron();
    let out = pingrip(&["grasps", part.to_str().unwrap(), "--json", "-"]);
    assert!(out.status.success());
    serde_json::from_slice::<Value>(&out.stdout).expect("stdout is only JSON");
    let err = stderr(&out);
    assert!(err.contains("bottom") && err.contains("P+S"), "{err}");
}

/// A limit ends the run with its results marked partial, in the JSON and the summary,
/// and a run within its limits says `partial: null`.
#[test]
fn a_limit_marks_the_results_partial() {
    let whole = grasps_json(&[]);
    assert!(whole["summary"]["partial"].is_null());
    let total = u(&whole["summary"]["grasps"]);
    let part = tetrahedron();
    let out = pingrip(&[
        "grasps",
        part.to_str().expect("utf-8 path"),
        "--max-grasps",
        "10",
        "--json",
        "-",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let doc: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let p = &doc["summary"]["partial"];
    assert_eq!(p["limit"], "grasps", "{p}");
    assert!(u(&p["units_done"]) < u(&p["units_total"]), "{p}");
    let kept = u(&doc["summary"]["grasps"]);
    assert!(kept < total, "{kept} of {total} grasps kept");
    assert!(
        stderr(&out).contains("PARTIAL: stopped by the grasp limit"),
        "{}",
        stderr(&out)
    );
}
