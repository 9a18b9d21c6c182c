//! `pingrip grasps --best N --by METRIC`: the N best grasps, sorted by the metric, with
//! their scores and region in the table and the JSON.

use crate::common::{json_of, pingrip, small, small_args, stderr, stdout};
use serde_json::Value;

fn best(n: &str, by: &[&str]) -> Value {
    let base = small();
    let mut e = vec!["--best", n, "--json", "-"];
    e.extend_from_slice(by);
    json_of(&small_args("grasps", &base, &e))
}

fn score(g: &Value, m: &str) -> f64 {
    g["scores"][m].as_f64().unwrap_or(f64::INFINITY)
}

#[test]
fn best_five_sorted_by_each_metric() {
    for m in ["combined", "capture", "contact", "cop", "clearance"] {
        let doc = best("5", &["--by", m]);
        let g = doc["grasps"].as_array().unwrap();
        assert_eq!(g.len(), 5, "{m}");
        for w in g.windows(2) {
            assert!(score(&w[0], m) >= score(&w[1], m), "{m}: not sorted");
        }
        for x in g {
            for k in ["capture", "contact", "cop", "clearance", "combined"] {
                assert!(x["scores"].get(k).is_some(), "`{k}` in {x}");
            }
            assert_eq!(x["feasible"], true, "only feasible grasps are ranked");
            let d0 = x["delta0"].as_f64().unwrap();
            if let Some(ds) = x["delta_star"].as_f64() {
                assert!(ds >= d0 - 1e-9);
                let cap = x["scores"]["capture"].as_f64().unwrap();
                assert!((cap - (ds - d0)).abs() < 1e-6, "capture = δ* − δ0: {x}");
            }
        }
    }
}

#[test]
fn best_five_are_the_head_of_the_full_ranking() {
    let five = best("5", &[]);
    let all = best("1000000", &[]);
    let ranked = all["grasps"].as_array().unwrap();
    assert_eq!(
        ranked.len() as u64,
        all["summary"]["feasible_grasps"].as_u64().unwrap()
    );
    let ids = |d: &Value| -> Vec<Value> {
        d["grasps"]
            .as_array()
            .unwrap()
            .iter()
            .map(|g| g["id"].clone())
            .collect()
    };
    assert_eq!(ids(&five), ids(&all)[..5]);
    // Without ranking the grasps carry no scores.
    let base = small();
    let plain = json_of(&small_args("grasps", &base, &["--json", "-"]));
    assert!(plain["grasps"][0].get("scores").is_none());
    assert!(plain["grasps"][0].get("delta0").is_none());
}

#[test]
fn table_lists_the_best() {
    let base = small();
    let out = pingrip(&small_args(
        "grasps",
        &base,
        &["--best", "5", "--by", "cop"],
    ));
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains("best 5 of"), "{text}");
    assert!(text.contains("by cop"), "{text}");
    let tail = &text[text.find("best 5 of").unwrap()..];
    let rows = tail
        .lines()
        .filter(|l| {
            l.split_whitespace()
                .next()
                .is_some_and(|w| w.parse::<u32>().is_ok())
        })
        .count();
    assert_eq!(rows, 5, "{tail}");
}

#[test]
fn help_explains_each_metric_and_bad_use_is_a_usage_error() {
    let out = pingrip(&["grasps", "--help"]);
    let text = stdout(&out);
    for m in [
        "capture",
        "contact",
        "cop",
        "clearance",
        "combined",
        "--best",
    ] {
        assert!(text.contains(m), "`{m}` in grasps --help");
    }
    let base = small();
    for e in [
        &["--by", "cop"][..],
        &["--best", "0"],
        &["--best", "3", "--by", "speed"],
    ] {
        let out = pingrip(&small_args("grasps", &base, e));
        assert_eq!(out.status.code(), Some(2), "{e:?}: {}", stderr(&out));
    }
}
