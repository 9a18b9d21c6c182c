//! What can fail a graph-build job, each with what it was doing.
use pingrip_planner::GraphBuildError;
use pingrip_planner::artifact::ArtifactError;
use pingrip_runtime::WorkerPanic;
use pingrip_store::StoreError;

/// Why a job's graph was not built, published or saved.
#[derive(Debug, thiserror::Error)]
pub enum JobError {
    /// The job store (the stored job, a mark, the artifact through the store).
    #[error(transparent)]
    Store(#[from] StoreError),
    /// The build itself (a budget, too many nodes, a partial grasp set).
    #[error("building the graph: {0}")]
    Build(#[from] GraphBuildError),
    /// Writing the artifact.
    #[error("saving the graph artifact: {0}")]
    Artifact(#[from] ArtifactError),
    /// Loaning or sending a sample of the published graph.
    #[error("publishing the graph: {what}: {source}")]
    Publish {
        /// The step that failed.
        what: String,
        /// The iceoryx2 error.
        source: Box<dyn std::error::Error + Send + Sync + 'static>,
    },
    /// The build thread could not start.
    #[error("the build thread could not start: {0}")]
    Start(std::io::Error),
    /// The build or save thread panicked.
    #[error(transparent)]
    Panicked(#[from] WorkerPanic),
}

impl JobError {
    /// A [`JobError::Publish`] of `what`.
    pub fn publish<E: std::error::Error + Send + Sync + 'static>(
        what: impl Into<String>,
    ) -> impl FnOnce(E) -> Self {
        let what = what.into();
        move |e| JobError::Publish {
            what,
            source: Box::new(e),
        }
    }
}
