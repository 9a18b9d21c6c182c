//! One background computation at a time, so a long enumeration or graph build never
//! blocks the service loop: it keeps heartbeating (the supervisor would otherwise take
//! it for hung), keeps accepting requests and still stops on a signal.
//!
//! The loop does not wake when the worker finishes; a handler with a busy worker
//! reports `Work::Pending`, so the loop polls again within `PENDING_POLL`.
use std::thread::JoinHandle;

/// A background computation returning `T`.
#[derive(Debug)]
pub struct Worker<T> {
    handle: Option<JoinHandle<T>>,
}

impl<T> Default for Worker<T> {
    fn default() -> Self {
        Self { handle: None }
    }
}

impl<T: Send + 'static> Worker<T> {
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
        let span = tracing::Span::current();
        self.handle = Some(
            std::thread::Builder::new()
                .name(name.into())
                .spawn(move || {
                    let _entered = span.enter();
                    f()
                })?,
        );
        Ok(())
    }

    /// The result once the computation finished (a panic becomes `Err`).
    pub fn finished(&mut self) -> Option<Result<T, String>> {
        if !self.handle.as_ref()?.is_finished() {
            return None;
        }
        let handle = self.handle.take()?;
        Some(handle.join().map_err(|p| {
            p.downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "the worker panicked".into())
        }))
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
        assert_eq!(r, Err("boom".to_string()));
    }
}
