//! Background threads that must not compete with a job's critical path.

/// The nice value [`lower_this_thread`] falls back to where `SCHED_IDLE` is refused:
/// CFS then gives a runnable thread of nice 0 about nine times its share.
pub const BACKGROUND_NICE: i32 = 10;

/// Moves the calling thread to the `SCHED_IDLE` policy (sched(7): it runs when no
/// normal thread wants the core, with a weight of 3 against 1024 when it must share),
/// or, where that is refused, to nice `BACKGROUND_NICE` (10). Persistence threads (shard files,
/// artifacts) use it: on a 2-core cell they would otherwise take a core from the
/// job that follows them. Policy and nice value are per thread under NPTL. Only ever
/// lowers the priority; a failure leaves the thread as it was (the work still runs).
pub fn lower_this_thread() {
    let param = libc::sched_param { sched_priority: 0 };
    // SAFETY: sched_setscheduler(2) and setpriority(2) on the calling thread (pid 0);
    // `param` outlives the call.
    #[allow(unsafe_code, reason = "sched_setscheduler/setpriority need libc")]
    unsafe {
        if libc::sched_setscheduler(0, libc::SCHED_IDLE, &param) != 0 {
            libc::setpriority(libc::PRIO_PROCESS, 0, BACKGROUND_NICE);
        }
    }
}

/// Lowers the calling thread's nice value to `nice` (never raises it: a value below the
/// thread's own is ignored). The thread keeps the normal policy: it still takes a core
/// that nothing else wants at once, and CFS gives a runnable thread of nice 0 about
/// nine times its share at nice 10.
pub fn nice_this_thread(nice: i32) {
    // SAFETY: getpriority(2) and setpriority(2) on the calling thread (who = 0 is the
    // calling thread under NPTL); no memory is passed.
    #[allow(unsafe_code, reason = "getpriority/setpriority need libc")]
    unsafe {
        let now = libc::getpriority(libc::PRIO_PROCESS, 0);
        if nice > now {
            libc::setpriority(libc::PRIO_PROCESS, 0, nice);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lowered_thread_runs_under_sched_idle_and_others_do_not() {
        let policy = std::thread::spawn(|| {
            lower_this_thread();
            // SAFETY: sched_getscheduler(2) of the calling thread.
            #[allow(unsafe_code, reason = "sched_getscheduler needs libc")]
            unsafe {
                libc::sched_getscheduler(0)
            }
        })
        .join()
        .expect("thread");
        assert_eq!(policy, libc::SCHED_IDLE);
        // SAFETY: as above, on this (untouched) test thread.
        #[allow(unsafe_code, reason = "sched_getscheduler needs libc")]
        let mine = unsafe { libc::sched_getscheduler(0) };
        assert_eq!(mine, libc::SCHED_OTHER);
    }

    #[test]
    fn a_niced_thread_keeps_the_normal_policy_and_is_never_raised() {
        let (before, policy, nice, kept) = std::thread::spawn(|| {
            // SAFETY: getpriority(2) of the calling thread.
            #[allow(unsafe_code, reason = "getpriority needs libc")]
            let before = unsafe { libc::getpriority(libc::PRIO_PROCESS, 0) };
            nice_this_thread(BACKGROUND_NICE);
            nice_this_thread(BACKGROUND_NICE - 5);
            // SAFETY: sched_getscheduler(2) and getpriority(2) of the calling thread.
            #[allow(unsafe_code, reason = "sched_getscheduler/getpriority need libc")]
            unsafe {
                let p = libc::sched_getscheduler(0);
                let n = libc::getpriority(libc::PRIO_PROCESS, 0);
                // A thread it starts inherits the value.
                let child = std::thread::spawn(|| libc::getpriority(libc::PRIO_PROCESS, 0))
                    .join()
                    .expect("thread");
                (before, p, n, child)
            }
        })
        .join()
        .expect("thread");
        // A test run under a higher nice value than 10 keeps its own.
        let want = before.max(BACKGROUND_NICE);
        assert_eq!(policy, libc::SCHED_OTHER);
        assert_eq!(nice, want);
        assert_eq!(kept, want);
    }
}
