//! The manipulation graph a subcommand works on: read from `--artifact` when it is valid,
//! else enumerated and built (and written to `--artifact`), with the time of each phase.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::Context;
use pingrip_geometry::Part;
use pingrip_planner::artifact::ArtifactError;
use pingrip_planner::persist::{self, Provenance};
use pingrip_planner::{BuildTimes, ManipulationGraph};
use pingrip_planner::{PreparedPart, build_graph};

use crate::enumeration::enumerate_within;
use crate::graph_args::GraphSourceArgs;
use crate::gripper_args::Cell;
use crate::progress::with_spinner;

/// How long each phase took (a phase that did not run is `None`).
#[derive(Debug, Clone, Copy, Default)]
pub struct PhaseTimes {
    /// Reading and validating the part.
    pub part: Duration,
    /// Grasp enumeration (built graphs).
    pub enumeration: Option<Duration>,
    /// ICS, nodes and edges (built graphs).
    pub build: Option<BuildTimes>,
    /// Reading the artifact, ICS recomputation included (loaded graphs).
    pub load: Option<Duration>,
    /// Writing the artifact.
    pub save: Option<Duration>,
}

/// The artifact after the run.
#[derive(Debug, Clone)]
pub struct ArtifactInfo {
    /// `--artifact`.
    pub path: PathBuf,
    /// Its size in bytes.
    pub bytes: u64,
    /// True when this run wrote it.
    pub written: bool,
}

/// A graph ready to use, with what it took.
#[derive(Debug)]
pub struct GraphRun {
    /// The part.
    pub part: Part,
    /// The cell in force.
    pub cell: Cell,
    /// The part prepared for the gripper.
    pub prep: PreparedPart,
    /// The graph.
    pub graph: ManipulationGraph,
    /// `--paper`.
    pub paper: bool,
    /// Loaded, or built and why.
    pub provenance: Provenance,
    /// Lemma-1 grasps enumerated (built graphs only; the graph keeps the feasible ones
    /// unless `--paper`).
    pub enumerated: Option<usize>,
    /// Phase times.
    pub times: PhaseTimes,
    /// The artifact, when `--artifact` was given.
    pub artifact: Option<ArtifactInfo>,
}

/// Loads the part and cell, then loads or builds the graph.
pub fn obtain(args: &GraphSourceArgs) -> anyhow::Result<GraphRun> {
    let cell = args.input.gripper.resolve()?;
    let t = Instant::now();
    let part = args.input.part.load(cell.coplanar_tolerance)?;
    let mut times = PhaseTimes {
        part: t.elapsed(),
        ..PhaseTimes::default()
    };
    let prep = PreparedPart::new(&part, &cell.gripper);
    let key = persist::artifact_key(&part, &cell.gripper, args.input.paper);

    let mut why_build = "no --artifact given".to_owned();
    if let Some(path) = args.artifact.as_deref() {
        if path.exists() {
            let t = Instant::now();
            let loaded = with_spinner("loading the graph artifact", || {
                persist::load(path, &key, &prep, &cell.gripper)
            });
            match loaded {
                Ok(graph) => {
                    times.load = Some(t.elapsed());
                    tracing::info!(path = %path.display(), nodes = graph.num_nodes(), "graph loaded");
                    let artifact = Some(info(path, false)?);
                    return Ok(GraphRun {
                        part,
                        cell,
                        prep,
                        graph,
                        paper: args.input.paper,
                        provenance: Provenance::Loaded,
                        enumerated: None,
                        times,
                        artifact,
                    });
                }
                Err(e) => {
                    why_build = why_rebuild(&e);
                    tracing::info!("{why_build}: rebuilding the graph");
                }
            }
        } else {
            why_build = format!("{}: no artifact yet", path.display());
        }
    }

    let t = Instant::now();
    let set = enumerate_within(&prep, &cell.gripper, &args.input.limits, args.input.paper).set;
    times.enumeration = Some(t.elapsed());
    let enumerated = set.grasps.len();
    tracing::info!(enumerated, "building the graph");
    // The graph gets what the enumeration left of the time limit, and the same memory
    // limit.
    let mut budget = args.input.limits.budget();
    budget.max_seconds = budget
        .max_seconds
        .map(|s| (s - t.elapsed().as_secs_f64()).max(0.0));
    let graph = with_spinner("building the graph (ICS, nodes, edges)", || {
        build_graph(&prep, set, &cell.gripper, budget)
    })
    .context("building the manipulation graph")?;
    times.build = Some(graph.times);
    tracing::info!(
        nodes = graph.num_nodes(),
        edges = graph.edges.num_edges(),
        "graph built"
    );

    let artifact = match args.artifact.as_deref() {
        None => None,
        Some(path) => {
            let t = Instant::now();
            with_spinner("writing the graph artifact", || {
                persist::save(&graph, path, &key)
            })
            .with_context(|| format!("--artifact {}: writing the graph", path.display()))?;
            times.save = Some(t.elapsed());
            Some(info(path, true)?)
        }
    };
    Ok(GraphRun {
        part,
        cell,
        prep,
        graph,
        paper: args.input.paper,
        provenance: Provenance::Built(why_build),
        enumerated: Some(enumerated),
        times,
        artifact,
    })
}

/// The artifact error, and for a stale one which input changed.
fn why_rebuild(e: &ArtifactError) -> String {
    let ArtifactError::StaleKey {
        expected, found, ..
    } = e
    else {
        return e.to_string();
    };
    let mut changed = Vec::new();
    if expected.part_hash != found.part_hash {
        changed.push("the part");
    }
    if expected.gripper_hash != found.gripper_hash {
        changed.push("the cell or --paper");
    }
    if expected.algorithm_version != found.algorithm_version {
        changed.push("the planner version");
    }
    format!("{e} ({} changed)", changed.join(" and "))
}

fn info(path: &Path, written: bool) -> anyhow::Result<ArtifactInfo> {
    let bytes = std::fs::metadata(path)
        .with_context(|| format!("--artifact {}", path.display()))?
        .len();
    Ok(ArtifactInfo {
        path: path.to_path_buf(),
        bytes,
        written,
    })
}
