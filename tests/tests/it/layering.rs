//! The workspace's layering (see `pingrip_tests::layering`): no service depends on
//! another service, and shared/ depends on neither services/ nor deploy/. Read from
//! `cargo metadata`, so a new edge in any Cargo.toml fails here, naming the edge.
use std::path::Path;
use std::process::Command;

use pingrip_tests::layering::{edges, violations};

#[test]
fn services_and_shared_crates_keep_their_layers() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ is inside the workspace");
    let cargo = option_env!("CARGO").unwrap_or("cargo");
    let out = Command::new(cargo)
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--manifest-path",
        ])
        .arg(root.join("Cargo.toml"))
        .current_dir(root)
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "cargo metadata failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let edges = edges(&String::from_utf8_lossy(&out.stdout)).expect("cargo metadata parses");
    assert!(
        edges.iter().any(|e| e.from_dir.starts_with("services/")),
        "no service crate found: {edges:#?}"
    );
    let bad = violations(&edges);
    assert!(bad.is_empty(), "layering broken:\n{}", bad.join("\n"));
}
