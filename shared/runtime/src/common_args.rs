//! Command-line options shared by the pipeline services.
use std::path::PathBuf;

/// Options every pipeline service takes besides [`ServiceArgs`](crate::ServiceArgs).
#[derive(Debug, Clone, PartialEq, Eq, clap::Args)]
pub struct CommonArgs {
    /// Directory of the job store (jobs, shards, graph artifacts, actuator journal).
    #[arg(long, env = "PINGRIP_DATA_DIR", default_value = "/var/tmp/pingrip")]
    pub data_dir: PathBuf,
    /// Test hook directory (fault-injection tests only; see `hook`).
    #[arg(long, env = "PINGRIP_TEST_HOOK_DIR")]
    pub test_hook_dir: Option<PathBuf>,
}

impl CommonArgs {
    /// Store under `data_dir`, no test hook.
    pub fn new(data_dir: impl Into<PathBuf>) -> Self {
        Self {
            data_dir: data_dir.into(),
            test_hook_dir: None,
        }
    }
}
