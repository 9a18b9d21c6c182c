//! Where a thread starts a burst of work. Two one-thread shards woken by the same job
//! notification can land on the same core while the other idles: the second then
//! waits for the first's enumeration, or for the next load balance, a few milliseconds
//! (BENCHMARKS.md, "The demo job: what each design choice bought"). A hop moves the
//! caller once onto a given core and then lets it go anywhere again, so the scheduler
//! can still move it.

/// Moves the calling thread onto CPU `index % n` of the `n` CPUs it may run on, then
/// allows it every one of them again. Returns the CPU it moved to, or `None` when it
/// was there already or the move is not possible (one CPU, or an error: nothing
/// changed).
pub fn hop_to_cpu(index: usize) -> Option<usize> {
    #[cfg(target_os = "linux")]
    {
        hop_linux(index)
    }
    #[cfg(not(target_os = "linux"))]
    {
        let _ = index;
        None
    }
}

#[cfg(target_os = "linux")]
fn hop_linux(index: usize) -> Option<usize> {
    let size = std::mem::size_of::<libc::cpu_set_t>();
    #[allow(
        unsafe_code,
        reason = "sched_getaffinity/sched_setaffinity/sched_getcpu need libc"
    )]
    // SAFETY: the calls act on the calling thread (pid 0) with a `cpu_set_t` that lives
    // across them and the size of that type; CPU_* only touch that set.
    unsafe {
        let mut allowed: libc::cpu_set_t = std::mem::zeroed();
        if libc::sched_getaffinity(0, size, &mut allowed) != 0 {
            return None;
        }
        let cpus: Vec<usize> = (0..libc::CPU_SETSIZE as usize)
            .filter(|&c| libc::CPU_ISSET(c, &allowed))
            .collect();
        if cpus.len() < 2 {
            return None;
        }
        let target = cpus[index % cpus.len()];
        if usize::try_from(libc::sched_getcpu()).ok() == Some(target) {
            return None;
        }
        let mut one: libc::cpu_set_t = std::mem::zeroed();
        libc::CPU_SET(target, &mut one);
        if libc::sched_setaffinity(0, size, &one) != 0 {
            return None;
        }
        // Back to every allowed CPU: the thread stays where it is until the scheduler
        // has a reason to move it.
        libc::sched_setaffinity(0, size, &allowed);
        Some(target)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_hop_lands_on_the_cpu_and_leaves_every_cpu_allowed() {
        let n = std::thread::available_parallelism().map_or(1, |n| n.get());
        std::thread::spawn(move || {
            #[allow(
                unsafe_code,
                reason = "reading the thread's CPU and affinity in the test"
            )]
            // SAFETY: as in `hop_linux`.
            let (before, after) = unsafe {
                let size = std::mem::size_of::<libc::cpu_set_t>();
                let mut before: libc::cpu_set_t = std::mem::zeroed();
                libc::sched_getaffinity(0, size, &mut before);
                for i in 0..2 * n {
                    let moved = hop_to_cpu(i);
                    if let Some(cpu) = moved {
                        // Just moved there: the thread is on it (nothing else pins it).
                        assert_eq!(libc::sched_getcpu() as usize, cpu);
                    }
                }
                let mut after: libc::cpu_set_t = std::mem::zeroed();
                libc::sched_getaffinity(0, size, &mut after);
                (
                    (0..n).filter(|&c| libc::CPU_ISSET(c, &before)).count(),
                    (0..n).filter(|&c| libc::CPU_ISSET(c, &after)).count(),
                )
            };
            assert_eq!(before, after, "every CPU allowed again after the hops");
        })
        .join()
        .expect("the test thread");
    }
}
