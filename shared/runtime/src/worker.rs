//! One background computation at a time, so a long enumeration or graph build never
//! blocks the service loop: it keeps heartbeating (the supervisor would otherwise take
//! it for hung), keeps accepting requests and still stops on a signal.
//!
//! A worker made [`Worker::with_waker`] wakes the service loop when it finishes, so the
//! result is picked up at once; without one (unit tests) the handler reports
//! `Work::Pending` and the loop polls again within `PENDING_POLL`.
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use crate::Waker;

type Slot<T> = Arc<Mutex<Option<Result<T, WorkerPanic>>>>;

/// A computation that panicked, with the panic's message.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("the worker thread panicked: {0}")]
pub struct WorkerPanic(pub String);

/// The scheduling of a worker thread.
#[derive(Debug, Clone, Copy)]
enum Priority {
    /// As the service.
    Normal,
    /// Nice [`BACKGROUND_NICE`](crate::BACKGROUND_NICE).
    Lowered,
    /// `SCHED_IDLE` ([`lower_this_thread`](crate::lower_this_thread)).
    Background,
}

/// A background computation returning `T`.
#[derive(Debug)]
pub struct Worker<T> {
    handle: Option<JoinHandle<()>>,
    slot: Slot<T>,
    waker: Option<Waker>,
}

impl<T> Default for Worker<T> {
    fn default() -> Self {
        Self {
            handle: None,
            slot: Arc::new(Mutex::new(None)),
            waker: None,
        }
    }
}

/// Whether `w` is busy and will not wake the loop when done (its handler should then
/// report `Work::Pending`).
pub fn unwoken<T: Send + 'static>(w: &Worker<T>) -> bool {
    w.is_busy() && !w.wakes_loop()
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> WorkerPanic {
    WorkerPanic(
        p.downcast_ref::<String>()
            .cloned()
            .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_else(|| "no message".into()),
    )
}

impl<T: Send + 'static> Worker<T> {
    /// A worker that wakes the service loop (`Setup::waker`) when it finishes.
    pub fn with_waker(waker: Waker) -> Self {
        Self {
            waker: Some(waker),
            ..Self::default()
        }
    }

    /// Whether finishing wakes the loop (else the handler should report `Pending`).
    pub fn wakes_loop(&self) -> bool {
        self.waker.is_some()
    }

    /// Whether a computation is running (or finished and not collected).
    pub fn is_busy(&self) -> bool {
        self.handle.is_some()
    }

    /// Starts `f` on a named thread that inherits the current tracing span.
    pub fn start(
        &mut self,
        name: &str,
        f: impl FnOnce() -> T + Send + 'static,
    ) -> std::io::Result<()> {
        self.spawn(name, Priority::Normal, f)
    }

    /// [`Worker::start`] at background priority ([`lower_this_thread`](crate::lower_this_thread)):
    /// for persistence that runs beside a job's critical path (shard files, artifacts).
    pub fn start_background(
        &mut self,
        name: &str,
        f: impl FnOnce() -> T + Send + 'static,
    ) -> std::io::Result<()> {
        self.spawn(name, Priority::Background, f)
    }

    /// [`Worker::start`] at a lowered priority
    /// ([`nice_this_thread`](crate::nice_this_thread) to
    /// [`BACKGROUND_NICE`](crate::BACKGROUND_NICE)): for heavy work on a job's critical
    /// path that must still yield to the plan path (a graph's build). Threads it starts
    /// (a rayon pool made there) inherit the nice value.
    pub fn start_lowered(
        &mut self,
        name: &str,
        f: impl FnOnce() -> T + Send + 'static,
    ) -> std::io::Result<()> {
        self.spawn(name, Priority::Lowered, f)
    }

    fn spawn(
        &mut self,
        name: &str,
        priority: Priority,
        f: impl FnOnce() -> T + Send + 'static,
    ) -> std::io::Result<()> {
        let span = tracing::Span::current();
        let slot = Arc::clone(&self.slot);
        let waker = self.waker.clone();
        self.handle = Some(
            std::thread::Builder::new()
                .name(name.into())
                .spawn(move || {
                    match priority {
                        Priority::Normal => {}
                        Priority::Lowered => crate::nice_this_thread(crate::BACKGROUND_NICE),
                        Priority::Background => crate::lower_this_thread(),
                    }
                    let result = {
                        let _entered = span.enter();
                        std::panic::catch_unwind(std::panic::AssertUnwindSafe(f))
                            .map_err(|p| panic_message(&*p))
                    };
                    *slot.lock().unwrap_or_else(|p| p.into_inner()) = Some(result);
                    if let Some(w) = waker {
                        w.wake();
                    }
                })?,
        );
        Ok(())
    }

    /// The result once the computation finished (a panic becomes `Err`).
    pub fn finished(&mut self) -> Option<Result<T, WorkerPanic>> {
        self.handle.as_ref()?;
        let result = self.slot.lock().unwrap_or_else(|p| p.into_inner()).take()?;
        // The thread only returns after filling the slot: detach it.
        self.handle = None;
        Some(result)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_result_and_a_panic_come_back() {
        let mut w = Worker::default();
        w.start("t", || 6 * 7).unwrap();
        let r = loop {
            if let Some(r) = w.finished() {
                break r;
            }
            std::thread::yield_now();
        };
        assert_eq!(r, Ok(42));
        assert!(!w.is_busy());
        let mut p: Worker<u32> = Worker::default();
        p.start("p", || panic!("boom")).unwrap();
        let r = loop {
            if let Some(r) = p.finished() {
                break r;
            }
            std::thread::yield_now();
        };
        assert_eq!(r, Err(WorkerPanic("boom".to_string())));
        assert_eq!(
            r.unwrap_err().to_string(),
            "the worker thread panicked: boom"
        );
    }
}
