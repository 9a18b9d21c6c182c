//! Command-line options shared by the pipeline services, and the hand-over of a
//! service's own configuration to its [`Handler`].
use std::any::Any;
use std::cell::RefCell;
use std::path::PathBuf;

use pingrip_runtime::{Handler, RuntimeError, ServiceConfig, Shutdown, StopReason};

/// Options every pipeline service takes besides [`pingrip_runtime::ServiceArgs`].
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

thread_local! {
    static SLOT: RefCell<Option<Box<dyn Any>>> = const { RefCell::new(None) };
}

/// Runs service `H` with its own configuration `own`, which `H::setup` gets back with
/// [`take`]. The runtime's `Handler::setup` only sees the [`ServiceConfig`]; the value
/// travels in a thread-local, so services run side by side in test threads.
pub fn run_with<H: Handler, C: 'static>(
    own: C,
    service: &ServiceConfig,
    shutdown: &Shutdown,
) -> Result<StopReason, RuntimeError> {
    SLOT.with(|s| *s.borrow_mut() = Some(Box::new(own)));
    let r = pingrip_runtime::run::<H>(service, shutdown);
    SLOT.with(|s| s.borrow_mut().take());
    r
}

/// The configuration handed over by [`run_with`] (call once, in `Handler::setup`).
pub fn take<C: 'static>() -> Result<C, String> {
    SLOT.with(|s| s.borrow_mut().take())
        .and_then(|b| b.downcast::<C>().ok())
        .map(|b| *b)
        .ok_or_else(|| "service configuration missing: start the service through its run()".into())
}
