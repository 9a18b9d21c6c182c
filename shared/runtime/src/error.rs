//! Runtime errors.

/// Errors of the runtime skeleton (setup and infrastructure, not handler work).
#[derive(Debug, thiserror::Error)]
pub enum RuntimeError {
    /// An iceoryx2 call failed.
    #[error("{context}: {source}")]
    Iceoryx {
        /// What the runtime was doing.
        context: String,
        /// The iceoryx2 error, kept as it is (its `source` chain included).
        source: Box<dyn std::error::Error + Send + Sync + 'static>,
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

/// Maps an iceoryx2 error (any `Error`) to [`RuntimeError::Iceoryx`] with context; the
/// error stays the `source`, so a report walks its chain.
///
/// ```
/// # use pingrip_runtime::{iox_err, RuntimeError};
/// use std::error::Error;
/// let io = std::io::Error::other("boom");
/// let r: Result<(), RuntimeError> = Err(io).map_err(iox_err("open pingrip/plan"));
/// let e = r.unwrap_err();
/// assert_eq!(e.to_string(), "open pingrip/plan: boom");
/// assert_eq!(e.source().unwrap().to_string(), "boom");
/// ```
pub fn iox_err<E: std::error::Error + Send + Sync + 'static>(
    context: impl Into<String>,
) -> impl FnOnce(E) -> RuntimeError {
    let context = context.into();
    move |e| RuntimeError::Iceoryx {
        context,
        source: Box::new(e),
    }
}
