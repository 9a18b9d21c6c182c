//! Waking the service loop from a background thread: an eventfd attached to the loop's
//! WaitSet. A worker that finishes calls [`Waker::wake`], so its result is picked up at
//! once instead of at the next heartbeat or [`PENDING_POLL`](crate::PENDING_POLL).
use std::sync::Arc;

use iceoryx2::prelude::{FileDescriptor, FileDescriptorBased, SynchronousMultiplexing};

/// The eventfd (closed when the last [`Waker`] clone is dropped).
#[derive(Debug)]
pub(crate) struct EventFd(FileDescriptor);

impl FileDescriptorBased for EventFd {
    fn file_descriptor(&self) -> &FileDescriptor {
        &self.0
    }
}

impl SynchronousMultiplexing for EventFd {}

impl EventFd {
    fn raw(&self) -> i32 {
        // SAFETY: used only for read/write(2) while `self` (which owns the fd) lives.
        #[allow(unsafe_code, reason = "the raw eventfd for read/write(2)")]
        unsafe {
            self.0.native_handle()
        }
    }
}

/// Wakes one service loop; `Send + Clone`, for worker threads.
#[derive(Debug, Clone)]
pub struct Waker(Arc<EventFd>);

impl Waker {
    /// A new eventfd-backed waker.
    pub fn new() -> std::io::Result<Self> {
        // SAFETY: eventfd(2) has no memory preconditions.
        #[allow(unsafe_code, reason = "eventfd(2) needs libc")]
        let fd = unsafe { libc::eventfd(0, libc::EFD_NONBLOCK | libc::EFD_CLOEXEC) };
        if fd < 0 {
            return Err(std::io::Error::last_os_error());
        }
        FileDescriptor::new(fd)
            .map(|fd| Self(Arc::new(EventFd(fd))))
            .ok_or_else(|| std::io::Error::other("eventfd returned an invalid descriptor"))
    }

    /// Wakes the loop (from any thread; a wake before the loop blocks is not lost).
    pub fn wake(&self) {
        let one: u64 = 1;
        // SAFETY: writes 8 bytes from a live u64 to our own eventfd.
        #[allow(unsafe_code, reason = "write(2) on the eventfd")]
        let _ = unsafe { libc::write(self.0.raw(), (&raw const one).cast(), 8) };
    }

    /// Clears pending wakes (the loop, after each wait).
    pub(crate) fn drain(&self) {
        let mut v: u64 = 0;
        // SAFETY: reads at most 8 bytes into a live u64 from our own non-blocking eventfd.
        #[allow(unsafe_code, reason = "read(2) on the eventfd")]
        let _ = unsafe { libc::read(self.0.raw(), (&raw mut v).cast(), 8) };
    }

    pub(crate) fn attachment(&self) -> &EventFd {
        &self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wake_from_another_thread_is_seen_and_drained() {
        let w = Waker::new().unwrap();
        let w2 = w.clone();
        std::thread::spawn(move || w2.wake()).join().unwrap();
        let mut fds = [libc::pollfd {
            fd: w.attachment().raw(),
            events: libc::POLLIN,
            revents: 0,
        }];
        #[allow(unsafe_code, reason = "poll(2) in a test")]
        let n = unsafe { libc::poll(fds.as_mut_ptr(), 1, 1000) };
        assert_eq!(n, 1);
        w.drain();
        #[allow(unsafe_code, reason = "poll(2) in a test")]
        let n = unsafe { libc::poll(fds.as_mut_ptr(), 1, 0) };
        assert_eq!(n, 0);
    }
}
