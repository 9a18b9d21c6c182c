//! Spin-then-block waiting for the low-latency request-response path.
use std::time::{Duration, Instant};

use iceoryx2::port::listener::Listener;

use crate::{Ipc, RuntimeError, iox_err};

/// Drains all pending notifications of `listener` (a WaitSet wakes up again at once if
/// they are left). Returns the number drained.
pub fn drain(listener: &Listener<Ipc>) -> Result<u64, RuntimeError> {
    listener.try_wait(|_| {}).map_err(iox_err("drain listener"))
}

/// Calls `poll` until it yields a value: first busy for `spin_budget` (polling sees an
/// answer within microseconds, a wake-up through the event socket costs far more at the
/// tail), then blocking on `wakeup` (the paired event service) in short slices until
/// `timeout`. Returns `Ok(None)` on timeout. Blocking slices are short (≤ 10 ms) so a
/// lost notification costs at most one slice.
///
/// ```no_run
/// # fn demo(listener: &iceoryx2::port::listener::Listener<pingrip_runtime::Ipc>) {
/// use std::time::Duration;
/// let mut n = 0;
/// let got = pingrip_runtime::spin_then_wait(
///     Duration::from_micros(200), Duration::from_secs(1), Some(listener),
///     || { n += 1; Ok::<_, pingrip_runtime::RuntimeError>((n > 3).then_some(n)) },
/// );
/// # }
/// ```
pub fn spin_then_wait<T, E: From<RuntimeError>>(
    spin_budget: Duration,
    timeout: Duration,
    wakeup: Option<&Listener<Ipc>>,
    mut poll: impl FnMut() -> Result<Option<T>, E>,
) -> Result<Option<T>, E> {
    let start = Instant::now();
    loop {
        if let Some(v) = poll()? {
            return Ok(Some(v));
        }
        let elapsed = start.elapsed();
        if elapsed >= timeout {
            return Ok(None);
        }
        if elapsed < spin_budget {
            core::hint::spin_loop();
            continue;
        }
        let slice = (timeout - elapsed).min(Duration::from_millis(10));
        match wakeup {
            Some(l) => {
                l.timed_wait(|_| {}, slice)
                    .map_err(iox_err("wait for wake-up"))?;
            }
            None => std::thread::sleep(slice.min(Duration::from_millis(1))),
        }
    }
}

/// Blocks until any of `listeners` has a notification pending or `timeout` passes
/// (one `poll(2)` on their file descriptors; nothing is drained, and a signal ends the
/// wait early). Returns whether one is readable. For a client that waits on several
/// event services without keeping a WaitSet.
pub fn wait_any(listeners: &[&Listener<Ipc>], timeout: Duration) -> bool {
    use iceoryx2::prelude::FileDescriptorBased;
    let mut fds: Vec<libc::pollfd> = listeners
        .iter()
        .map(|l| libc::pollfd {
            // SAFETY: the descriptor is only polled, never closed or kept; the
            // listener outlives this call.
            #[allow(unsafe_code, reason = "the listener's raw descriptor, for poll(2)")]
            fd: unsafe { l.file_descriptor().native_handle() },
            events: libc::POLLIN,
            revents: 0,
        })
        .collect();
    let ms = timeout.as_micros().div_ceil(1000).min(i32::MAX as u128) as i32;
    // SAFETY: `fds` is a valid array of `fds.len()` pollfd records for the whole call.
    #[allow(
        unsafe_code,
        reason = "poll(2) on the listeners' descriptors needs libc"
    )]
    let n = unsafe { libc::poll(fds.as_mut_ptr(), fds.len() as libc::nfds_t, ms) };
    n > 0
}
