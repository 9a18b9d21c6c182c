//! Runtime errors.
use core::fmt::Debug;

/// Errors of the runtime skeleton (setup and infrastructure, not handler work).
#[derive(Debug, thiserror::Error)]
pub enum RuntimeError {
    /// An iceoryx2 call failed.
    #[error("{context}: {detail}")]
    Iceoryx {
        /// What the runtime was doing.
        context: String,
        /// The iceoryx2 error (Debug form).
        detail: String,
    },
    /// The service configuration is invalid.
    #[error("invalid service configuration: {0}")]
    Config(String),
    /// The handler failed to set up.
    #[error("service setup failed: {0}")]
    Setup(HandlerError),
    /// A request timed out.
    #[error("{0}: timed out")]
    Timeout(String),
}

/// Error type handlers return; anything that implements `Error` converts with `?`.
pub type HandlerError = Box<dyn std::error::Error + Send + Sync + 'static>;
/// Result type of handler callbacks.
pub type HandlerResult<T> = Result<T, HandlerError>;

/// Maps an iceoryx2 error (or anything `Debug`) to [`RuntimeError::Iceoryx`] with context.
///
/// ```
/// # use pingrip_runtime::{iox_err, RuntimeError};
/// let r: Result<(), RuntimeError> = Err("boom").map_err(iox_err("open pingrip/plan"));
/// assert_eq!(r.unwrap_err().to_string(), "open pingrip/plan: \"boom\"");
/// ```
pub fn iox_err<E: Debug>(context: impl Into<String>) -> impl FnOnce(E) -> RuntimeError {
    let context = context.into();
    move |e| RuntimeError::Iceoryx {
        context,
        detail: format!("{e:?}"),
    }
}
