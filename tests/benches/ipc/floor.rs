//! What this machine allows a plan query at best, measured in the same run:
//!
//! - the bare iceoryx2 round trip of `pingrip/plan` (its message types and QoS, in a
//!   domain of its own): a thread answers every request at once with the same wire
//!   steps, the caller polls. No pingrip service loop, no planning.
//! - how often a busy core is taken away, and for how long: a thread reads the clock in
//!   a loop and records every gap over 2 µs (timer and host interrupts of the VM).
//!
//! A query of `t` µs with both ends spinning is hit by a gap with a probability between
//! `t · rate` and `2 · t · rate` (each end's core is on the critical path for part of
//! the query), and then takes one gap longer: the p99 jumps by a gap as soon as that
//! probability passes 1 %. Measured here: at a p50 of 8 µs it has, at 6.7 µs it has not,
//! so the probability is close to `t · rate`.

#[allow(clippy::wildcard_imports)] // the bench's own imports
use super::*;

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Gaps of a busy core: per second, and their median length (µs).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Gaps {
    pub(crate) per_second: f64,
    pub(crate) median_us: f64,
}

/// Spins on the clock for `secs` and records the gaps longer than 2 µs.
pub(crate) fn core_gaps(secs: f64) -> Gaps {
    let start = Instant::now();
    let mut last = start;
    let mut gaps = Vec::new();
    while start.elapsed().as_secs_f64() < secs {
        let now = Instant::now();
        let d = (now - last).as_nanos() as u64;
        if d > 2_000 {
            gaps.push(d);
        }
        last = now;
    }
    let n = gaps.len();
    let median_us = if n == 0 { 0.0 } else { stats(gaps).p50 };
    Gaps {
        per_second: n as f64 / secs,
        median_us,
    }
}

/// Round trips of `pingrip/plan` between two threads, answered with `steps`.
pub(crate) fn bare_round_trips(steps: &[PlanStep], n: usize) -> Stats {
    let domain = TestDomain::new("bench-floor");
    let stop = Arc::new(AtomicBool::new(false));
    let server = {
        let (cfg, stop, steps) = (domain.config.clone(), Arc::clone(&stop), steps.to_vec());
        std::thread::spawn(move || {
            let node = create_node("bench-floor-server", &cfg).expect("node");
            let server = catalog::plan(&node)
                .expect("plan service")
                .server_builder()
                .initial_max_slice_len(pingrip_path_search::STEPS_PER_REPLY)
                .allocation_strategy(iceoryx2::prelude::AllocationStrategy::Static)
                .create()
                .expect("server");
            while !stop.load(Ordering::Relaxed) {
                if let Ok(Some(active)) = server.receive() {
                    let reply = active.loan_slice_uninit(steps.len()).expect("loan");
                    reply
                        .write_from_slice(&steps)
                        .send()
                        .expect("send the reply");
                }
            }
        })
    };
    let node = create_node("bench-floor-client", &domain.config).expect("node");
    let client = catalog::plan(&node)
        .expect("plan service")
        .client_builder()
        .create()
        .expect("client");
    // Until the server thread has its port: one answered request.
    let deadline = Instant::now() + Duration::from_secs(10);
    let ask = || {
        client
            .loan_uninit()
            .expect("loan")
            .write_payload(PlanRequest::default())
            .send()
            .expect("send")
    };
    loop {
        assert!(Instant::now() < deadline, "the floor server never answered");
        let pending = ask();
        let t = Instant::now();
        while t.elapsed() < Duration::from_millis(50) {
            if let Ok(Some(_)) = pending.receive() {
                break;
            }
        }
        if t.elapsed() < Duration::from_millis(50) {
            break;
        }
    }
    let mut ns = Vec::with_capacity(n);
    for i in 0..n + 1000 {
        let t = Instant::now();
        let pending = ask();
        let got = loop {
            if let Ok(Some(r)) = pending.receive() {
                break r.payload().to_vec();
            }
        };
        let dt = t.elapsed().as_nanos() as u64;
        black_box(got);
        if i >= 1000 {
            ns.push(dt);
        }
    }
    stop.store(true, Ordering::Relaxed);
    server.join().expect("the floor server");
    stats(ns)
}
