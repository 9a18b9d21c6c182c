//! `pingrip_client::demo`: the whole system (real `pingrip-supervisor` and services)
//! takes the bundled tetrahedron from job to executed plan and shuts down cleanly,
//! leaving nothing in /dev/shm.
use pingrip_client::{DemoOptions, demo};

#[test]
fn demo_runs_the_tetrahedron_end_to_end_and_stops_cleanly() {
    let bin_dir = pingrip_tests::pipeline::service_bin_dir();
    let work_dir = std::path::PathBuf::from(format!("/tmp/pgt/demo-{}", std::process::id()));
    let opts = DemoOptions {
        bin_dir,
        work_dir: work_dir.clone(),
        ..DemoOptions::default()
    };
    let report = demo(&opts).expect("the demo runs");
    eprintln!("{report:?}");
    let phases: Vec<&str> = report.phases.iter().map(|(p, _)| p.as_str()).collect();
    assert_eq!(
        phases,
        [
            "cell started",
            "job accepted",
            "grasps + graph",
            "plan",
            "execute",
            "cell stopped"
        ]
    );
    assert!(
        report.grasps > 0 && report.graph.0 > 0 && report.steps > 0,
        "{report:?}"
    );
    assert!(report.clean_stop, "the supervisor exited cleanly");
    assert!(!work_dir.exists(), "the demo removed its scratch directory");
    let prefix = format!("pgdemo{}_", std::process::id() % 100_000);
    let left: Vec<String> = std::fs::read_dir("/dev/shm")
        .map(|rd| {
            rd.flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.starts_with(&prefix))
                .collect()
        })
        .unwrap_or_default();
    assert!(left.is_empty(), "shm leftovers: {left:?}");
}
