//! The workspace's layering rule, checked on `cargo metadata`:
//!
//! * a crate under `services/` depends on no other crate under `services/` (a service
//!   is a binary; what two services share belongs in `shared/`);
//! * a crate under `shared/` depends on nothing under `services/` or `deploy/`.
//!
//! Every dependency kind counts (normal, dev, build). `tests/` may link anything.
//! [`edges`] reads the path dependencies of `cargo metadata --format-version 1
//! --no-deps`; [`violations`] names each edge that breaks the rule.
use std::path::{Component, Path};

/// A path dependency between two workspace crates.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Edge {
    /// The depending crate.
    pub from: String,
    /// Its directory, relative to the workspace root (`services/actuator`).
    pub from_dir: String,
    /// The crate depended on.
    pub to: String,
    /// Its directory, relative to the workspace root.
    pub to_dir: String,
    /// `normal`, `dev` or `build`.
    pub kind: String,
}

/// The top-level directory of a workspace-relative path (`services`, `shared`, ...).
fn layer(dir: &str) -> &str {
    match Path::new(dir).components().next() {
        Some(Component::Normal(c)) => c.to_str().unwrap_or(""),
        _ => "",
    }
}

/// Why `e` breaks the layering rule, if it does.
fn violation(e: &Edge) -> Option<&'static str> {
    match (layer(&e.from_dir), layer(&e.to_dir)) {
        ("services", "services") => Some("a service depends on another service"),
        ("shared", "services") => Some("shared/ depends on a service"),
        ("shared", "deploy") => Some("shared/ depends on deploy/"),
        _ => None,
    }
}

/// The edges that break the layering rule, each named with its crates, directories,
/// kind and the rule it breaks. Empty: the layering holds.
pub fn violations(edges: &[Edge]) -> Vec<String> {
    edges
        .iter()
        .filter_map(|e| {
            let why = violation(e)?;
            Some(format!(
                "{} ({}) -> {} ({}) [{}]: {why}",
                e.from, e.from_dir, e.to, e.to_dir, e.kind
            ))
        })
        .collect()
}

/// Why `cargo metadata`'s output could not be read.
#[derive(Debug, thiserror::Error)]
pub enum MetadataError {
    /// Not JSON.
    #[error("cargo metadata: {0}")]
    Json(#[from] serde_json::Error),
    /// A field the check needs is missing (`workspace_root`, `packages`, a package's
    /// `name` or `manifest_path`).
    #[error("cargo metadata: no {0}")]
    Missing(String),
}

/// The path dependencies between workspace crates in the JSON of `cargo metadata
/// --format-version 1 --no-deps`, with directories relative to its `workspace_root`.
pub fn edges(metadata: &str) -> Result<Vec<Edge>, MetadataError> {
    let missing = |what: &str| MetadataError::Missing(what.to_owned());
    let m: serde_json::Value = serde_json::from_str(metadata)?;
    let root = m["workspace_root"]
        .as_str()
        .ok_or_else(|| missing("workspace_root"))?;
    let relative = |p: &Path| -> String {
        p.strip_prefix(root)
            .unwrap_or(p)
            .to_string_lossy()
            .into_owned()
    };
    let packages = m["packages"]
        .as_array()
        .ok_or_else(|| missing("packages"))?;
    let mut out = Vec::new();
    for p in packages {
        let name = p["name"].as_str().ok_or_else(|| missing("package name"))?;
        let manifest = p["manifest_path"]
            .as_str()
            .ok_or_else(|| missing(&format!("manifest_path of {name}")))?;
        let from_dir = relative(Path::new(manifest).parent().unwrap_or(Path::new("")));
        for d in p["dependencies"].as_array().into_iter().flatten() {
            let Some(path) = d["path"].as_str() else {
                continue; // a registry crate
            };
            out.push(Edge {
                from: name.to_string(),
                from_dir: from_dir.clone(),
                to: d["name"].as_str().unwrap_or("?").to_string(),
                to_dir: relative(Path::new(path)),
                kind: d["kind"].as_str().unwrap_or("normal").to_string(),
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn edge(from_dir: &str, to_dir: &str, kind: &str) -> Edge {
        let name = |d: &str| format!("pingrip-{}", d.rsplit('/').next().unwrap_or(d));
        Edge {
            from: name(from_dir),
            from_dir: from_dir.into(),
            to: name(to_dir),
            to_dir: to_dir.into(),
            kind: kind.into(),
        }
    }

    #[test]
    fn each_forbidden_edge_is_named_and_allowed_ones_pass() {
        let edges = [
            edge("services/actuator", "services/path-search", "normal"),
            edge("shared/client", "services/grasp-enum", "normal"),
            edge("shared/client", "deploy/supervisor", "dev"),
            // Allowed: services and deploy/ on shared/, tests/ on anything.
            edge("services/actuator", "shared/runtime", "normal"),
            edge("deploy/supervisor", "shared/deployment", "normal"),
            edge("tests", "services/grasp-enum", "dev"),
            edge("shared/client", "shared/wire", "normal"),
        ];
        let v = violations(&edges);
        assert_eq!(v.len(), 3, "{v:#?}");
        assert_eq!(
            v[0],
            "pingrip-actuator (services/actuator) -> pingrip-path-search \
             (services/path-search) [normal]: a service depends on another service"
        );
        assert!(
            v[1].contains("pingrip-client (shared/client) -> pingrip-grasp-enum"),
            "{}",
            v[1]
        );
        assert!(
            v[2].contains("[dev]: shared/ depends on deploy/"),
            "{}",
            v[2]
        );
        assert!(violations(&edges[3..]).is_empty());
    }

    #[test]
    fn edges_are_read_from_cargo_metadata_relative_to_the_root() {
        let json = r#"{
            "workspace_root": "/ws",
            "packages": [{
                "name": "pingrip-actuator",
                "manifest_path": "/ws/services/actuator/Cargo.toml",
                "dependencies": [
                    {"name": "pingrip-path-search", "path": "/ws/services/path-search", "kind": null},
                    {"name": "serde", "kind": null},
                    {"name": "tempfile", "path": "/ws/shared/x", "kind": "dev"}
                ]
            }]
        }"#;
        let e = edges(json).expect("parses");
        assert_eq!(
            e,
            [
                edge("services/actuator", "services/path-search", "normal"),
                Edge {
                    to: "tempfile".into(),
                    ..edge("services/actuator", "shared/x", "dev")
                },
            ]
        );
        assert_eq!(violations(&e).len(), 1);
        assert!(matches!(edges("not json"), Err(MetadataError::Json(_))));
        let e = edges(r#"{"workspace_root": "/ws", "packages": [{"name": "x"}]}"#).unwrap_err();
        assert_eq!(e.to_string(), "cargo metadata: no manifest_path of x");
    }
}
