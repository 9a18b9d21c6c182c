//! Round-trip latency of a request-response ping through the runtime: the echo fixture
//! handler in `run()` and a client using `spin_then_wait`, once blocking at once
//! (spin budget 0) and once spinning 200 µs before blocking.
//! `cargo run --release -p pingrip-tests --example pingpong`
use std::time::{Duration, Instant};

use iceoryx2::prelude::*;
use pingrip_runtime::{
    NoConfig, ServiceConfig, Shutdown, create_node, run, service_name, spin_then_wait,
};
use pingrip_tests::echo_service;
use pingrip_tests::fixtures::Echo;
use pingrip_tests::harness::{DEADLINE, TestDomain, ping, poll_until};
use pingrip_wire::services as names;

fn measure(spin: Duration, rounds: usize) -> Vec<Duration> {
    let d = TestDomain::new("pingpong");
    let mut cfg = ServiceConfig::new("echo");
    cfg.iceoryx = d.settings();
    cfg.spin_budget = spin;
    let shutdown = Shutdown::new();
    let server = {
        let (cfg, shutdown) = (cfg.clone(), shutdown.clone());
        std::thread::spawn(move || run::<Echo<false>>(&cfg, NoConfig {}, &shutdown))
    };
    let name = echo_service("echo");
    poll_until(DEADLINE, "echo", || {
        ping(&d.config, &name, 0, Duration::from_millis(500)).ok()
    });

    let node = create_node("pingpong-client", &d.config).expect("node");
    let sn = service_name(&name).expect("name");
    let svc = node
        .service_builder(&sn)
        .request_response::<u64, u64>()
        .open()
        .expect("open");
    let ev = node.service_builder(&sn).event().open().expect("event");
    let wake = ev.listener_builder().create().expect("listener");
    let notifier = ev
        .notifier_builder()
        .default_event_id(EventId::new(names::EVENT_DATA))
        .create()
        .expect("notifier");
    let client = svc.client_builder().create().expect("client");
    let mut lat = Vec::with_capacity(rounds);
    for i in 0..rounds as u64 {
        let t = Instant::now();
        let pending = client.send_copy(i).expect("send");
        notifier.notify().expect("notify");
        let got = spin_then_wait(spin, DEADLINE, Some(&wake), || {
            Ok::<_, pingrip_runtime::RuntimeError>(
                pending.receive().ok().flatten().map(|r| *r.payload()),
            )
        })
        .expect("wait");
        assert_eq!(got, Some(i));
        lat.push(t.elapsed());
        // Let the server go idle (and block) between requests when not spinning.
        if spin.is_zero() {
            std::thread::sleep(Duration::from_micros(200));
        }
    }
    shutdown.request();
    let _ = server.join();
    lat.sort();
    lat
}

fn main() {
    for spin in [Duration::ZERO, Duration::from_micros(200)] {
        let lat = measure(spin, 5000);
        let q = |p: f64| lat[((lat.len() as f64 - 1.0) * p) as usize];
        println!(
            "spin budget {:>6?}: p50 {:>9?}  p99 {:>9?}  p99.9 {:>9?}",
            spin,
            q(0.5),
            q(0.99),
            q(0.999)
        );
    }
}
