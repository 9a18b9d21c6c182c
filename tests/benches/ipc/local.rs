//! The demo's job in-process: the baseline the cell is measured against.

#[allow(clippy::wildcard_imports)] // the bench's own imports
use super::*;

/// The in-process planner on the demo's part and gripper.
pub(crate) struct Local {
    pub(crate) graph: ManipulationGraph,
    /// Feasible grasps enumerated (the ones that travel in the cell).
    pub(crate) grasps: usize,
    pub(crate) total: Duration,
    pub(crate) enumerate: Duration,
    pub(crate) build: Duration,
    /// Saving the artifact as graph-build does (not part of `total`).
    pub(crate) save: Duration,
}

pub(crate) fn in_process(bytes: &[u8], gripper: &Gripper, scratch: &Path) -> Local {
    let t = Instant::now();
    let part =
        parse_part(PART, bytes, MeshFormat::Obj, &LoadOptions::default()).expect("parse the part");
    let prep = PreparedPart::new(&part, gripper);
    let opts = EnumerateOptions {
        pruning: Pruning::ProjectionShell,
        shard: None,
        ..EnumerateOptions::default()
    };
    let set = enumerate(&prep, gripper, &opts);
    let enumerate = t.elapsed();
    let grasps = set.grasps.iter().filter(|g| g.feasible()).count();
    let t_build = Instant::now();
    let graph =
        pingrip_planner::build_graph(&prep, set, gripper, pingrip_planner::Budget::UNLIMITED)
            .expect("build the graph");
    let (total, build) = (t.elapsed(), t_build.elapsed());
    let t_save = Instant::now();
    let key = persist::artifact_key(&part, gripper, false);
    persist::save(&graph, &scratch.join("graph.artifact"), &key).expect("save the artifact");
    Local {
        graph,
        grasps,
        total,
        enumerate,
        build,
        save: t_save.elapsed(),
    }
}
