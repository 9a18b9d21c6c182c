//! The hand-over of a service's own configuration to its [`Handler`]: [`run_with`]
//! puts it where [`take_config`] in `Handler::setup` finds it.
use std::any::Any;
use std::cell::RefCell;

use crate::{Handler, RuntimeError, ServiceConfig, Shutdown, StopReason};

thread_local! {
    static SLOT: RefCell<Option<Box<dyn Any>>> = const { RefCell::new(None) };
}

/// Runs service `H` with its own configuration `own`, which `H::setup` gets back with
/// [`take_config`]. The runtime's `Handler::setup` only sees the [`ServiceConfig`]; the value
/// travels in a thread-local, so services run side by side in test threads.
pub fn run_with<H: Handler, C: 'static>(
    own: C,
    service: &ServiceConfig,
    shutdown: &Shutdown,
) -> Result<StopReason, RuntimeError> {
    SLOT.with(|s| *s.borrow_mut() = Some(Box::new(own)));
    let r = crate::run::<H>(service, shutdown);
    SLOT.with(|s| s.borrow_mut().take());
    r
}

/// The configuration handed over by [`run_with`] (call once, in `Handler::setup`).
pub fn take_config<C: 'static>() -> Result<C, String> {
    SLOT.with(|s| s.borrow_mut().take())
        .and_then(|b| b.downcast::<C>().ok())
        .map(|b| *b)
        .ok_or_else(|| "service configuration missing: start the service through its run()".into())
}
