//! Stop requests: SIGTERM/SIGINT or an in-process request.
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};

/// Last SIGTERM/SIGINT received (0: none); written by the signal handler.
static SIGNALLED: AtomicI32 = AtomicI32::new(0);

extern "C" fn on_signal(sig: libc::c_int) {
    // Only an atomic store: async-signal-safe.
    SIGNALLED.store(sig, Ordering::SeqCst);
}

/// A cloneable stop flag. [`Shutdown::with_signals`] also observes SIGTERM/SIGINT
/// (process-wide); [`Shutdown::new`] only observes [`Shutdown::request`] (tests).
#[derive(Debug, Clone, Default)]
pub struct Shutdown {
    flag: Arc<AtomicBool>,
    signals: bool,
}

impl Shutdown {
    /// A flag that only [`Shutdown::request`] sets.
    pub fn new() -> Self {
        Self::default()
    }

    /// Installs SIGTERM/SIGINT handlers that record the signal (no `SA_RESTART`, so a
    /// blocking wait returns) and returns a flag observing them.
    pub fn with_signals() -> Self {
        for sig in [libc::SIGTERM, libc::SIGINT] {
            // SAFETY: `on_signal` is async-signal-safe (one atomic store); the sigaction
            // struct is fully initialised before the call.
            #[allow(unsafe_code, reason = "installing a signal handler needs libc")]
            unsafe {
                let mut sa: libc::sigaction = core::mem::zeroed();
                sa.sa_sigaction = on_signal as *const () as libc::sighandler_t;
                libc::sigemptyset(&mut sa.sa_mask);
                sa.sa_flags = 0;
                libc::sigaction(sig, &sa, core::ptr::null_mut());
            }
        }
        Self {
            flag: Arc::new(AtomicBool::new(false)),
            signals: true,
        }
    }

    /// Requests a stop.
    pub fn request(&self) {
        self.flag.store(true, Ordering::SeqCst);
    }

    /// Whether a stop was requested (or, with signals, a signal arrived).
    pub fn is_requested(&self) -> bool {
        self.flag.load(Ordering::SeqCst) || self.signal().is_some()
    }

    /// The signal that requested the stop, if any.
    pub fn signal(&self) -> Option<i32> {
        if !self.signals {
            return None;
        }
        match SIGNALLED.load(Ordering::SeqCst) {
            0 => None,
            s => Some(s),
        }
    }
}
