//! Background threads that must not compete with a job's critical path.

/// The nice value of [`lower_this_thread`]: CFS then gives a runnable thread of nice 0
/// about nine times its share, so persistence work runs in the gaps of a busy core.
pub const BACKGROUND_NICE: i32 = 10;

/// Lowers the calling thread's scheduling priority to [`BACKGROUND_NICE`] (Linux: the nice
/// value is per thread under NPTL, see setpriority(2)). Only ever lowers it; a failure is
/// ignored (the work still runs, at normal priority).
pub fn lower_this_thread() {
    // SAFETY: setpriority(2) on the calling thread (who = 0); no memory is involved.
    #[allow(unsafe_code, reason = "setpriority needs libc")]
    unsafe {
        libc::setpriority(libc::PRIO_PROCESS, 0, BACKGROUND_NICE);
    }
}
