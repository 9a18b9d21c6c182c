//! Signalling a process group: the supervisor's children and a client's cell each lead
//! their own group.

/// Sends `sig` to the whole process group `pgid` (the child is its group's leader).
/// Errors (the group is gone) are ignored.
pub fn signal_group(pgid: u32, sig: i32) {
    let Ok(pgid) = i32::try_from(pgid) else {
        return;
    };
    if pgid <= 1 {
        return;
    }
    // SAFETY: kill(2) with a negative pid signals a process group; no memory involved.
    #[allow(unsafe_code, reason = "kill(2) on a process group needs libc")]
    unsafe {
        libc::kill(-pgid, sig);
    }
}
