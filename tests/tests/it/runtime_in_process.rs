//! The runtime driven in-process (`run(config, shutdown)` in a thread): it serves, it
//! heartbeats, and it stops on `Shutdown::request` and on the stop event.
use std::time::Duration;

use iceoryx2::prelude::*;
use pingrip_runtime::{NoConfig, ServiceConfig, Shutdown, StopReason, catalog, create_node, run};
use pingrip_tests::echo_service;
use pingrip_tests::fixtures::Echo;
use pingrip_tests::harness::{DEADLINE, TestDomain, ping, poll_until};
use pingrip_wire::services as names;

fn config(d: &TestDomain, name: &str) -> ServiceConfig {
    let mut cfg = ServiceConfig::new(name);
    cfg.iceoryx = d.settings();
    cfg.heartbeat_period = Duration::from_millis(20);
    cfg.spin_budget = Duration::from_micros(100);
    cfg
}

#[test]
fn serves_heartbeats_and_stops_on_request() {
    let d = TestDomain::new("rt-request");
    let cfg = config(&d, "echo");
    // The test plays the supervisor: it owns the heartbeat service and listens.
    let node = create_node("test-observer", &d.config).unwrap();
    let hb = catalog::heartbeat(&node, "echo", 0, Some(Duration::from_secs(5))).unwrap();
    let hb_listener = hb.listener_builder().create().unwrap();

    let shutdown = Shutdown::new();
    let worker = {
        let (cfg, shutdown) = (cfg.clone(), shutdown.clone());
        std::thread::spawn(move || run::<Echo<false>>(&cfg, NoConfig {}, &shutdown))
    };
    poll_until(DEADLINE, "an echo", || {
        ping(
            &d.config,
            &echo_service("echo"),
            7,
            Duration::from_millis(500),
        )
        .ok()
    });
    let mut beats = 0u64;
    poll_until(DEADLINE, "three heartbeats", || {
        beats += hb_listener.try_wait(|_| {}).unwrap();
        (beats >= 3).then_some(())
    });
    shutdown.request();
    assert_eq!(worker.join().unwrap().unwrap(), StopReason::Requested);
}

#[test]
fn stops_on_the_supervisor_stop_event() {
    let d = TestDomain::new("rt-stop");
    let cfg = config(&d, "echo");
    let node = create_node("test-stopper", &d.config).unwrap();
    let stop = catalog::event(&node, names::STOP)
        .unwrap()
        .notifier_builder()
        .default_event_id(EventId::new(names::EVENT_STOP))
        .create()
        .unwrap();
    let shutdown = Shutdown::new();
    let worker = {
        let (cfg, shutdown) = (cfg.clone(), shutdown.clone());
        std::thread::spawn(move || run::<Echo<false>>(&cfg, NoConfig {}, &shutdown))
    };
    poll_until(DEADLINE, "an echo", || {
        ping(
            &d.config,
            &echo_service("echo"),
            1,
            Duration::from_millis(500),
        )
        .ok()
    });
    stop.notify().unwrap();
    let reason = worker.join().unwrap().unwrap();
    assert_eq!(reason, StopReason::StopEvent);
}

#[test]
fn invalid_config_is_a_clear_error() {
    let mut cfg = ServiceConfig::new("echo");
    cfg.instance = 2;
    let err = run::<Echo<false>>(&cfg, NoConfig {}, &Shutdown::new()).unwrap_err();
    assert!(
        err.to_string().contains("instance 2 of 1 is out of range"),
        "{err}"
    );
}

/// Echo that fails (before answering) on the value 13: the loop must log and go on.
#[derive(Debug)]
struct FailsOn13 {
    server: iceoryx2::port::server::Server<pingrip_runtime::Ipc, u64, (), u64, ()>,
    notifier: iceoryx2::port::notifier::Notifier<pingrip_runtime::Ipc>,
}

impl pingrip_runtime::Handler for FailsOn13 {
    type Config = NoConfig;

    fn setup(
        _: NoConfig,
        setup: &mut pingrip_runtime::Setup<'_>,
    ) -> pingrip_runtime::HandlerResult<Self> {
        let name = echo_service(&setup.config().name);
        let svc = setup
            .node()
            .service_builder(&pingrip_runtime::service_name(&name)?)
            .request_response::<u64, u64>()
            .open_or_create()
            .map_err(|e| format!("{e:?}"))?;
        let server = svc
            .server_builder()
            .create()
            .map_err(|e| format!("{e:?}"))?;
        let notifier = setup.notifier(&name)?;
        setup.wake_on(&name)?;
        Ok(Self { server, notifier })
    }

    fn poll(
        &mut self,
        _: &pingrip_runtime::Context<'_>,
    ) -> pingrip_runtime::HandlerResult<pingrip_runtime::Work> {
        let Some(req) = self.server.receive().map_err(|e| format!("{e:?}"))? else {
            return Ok(pingrip_runtime::Work::Idle);
        };
        if *req.payload() == 13 {
            return Err("request 13 is unlucky".into());
        }
        req.send_copy(*req.payload())
            .map_err(|e| format!("{e:?}"))?;
        self.notifier.notify().map_err(|e| format!("{e:?}"))?;
        Ok(pingrip_runtime::Work::Busy)
    }
}

#[test]
fn a_failing_request_is_logged_and_the_service_keeps_serving() {
    let d = TestDomain::new("rt-errors");
    let cfg = config(&d, "flaky");
    let shutdown = Shutdown::new();
    let worker = {
        let (cfg, shutdown) = (cfg.clone(), shutdown.clone());
        std::thread::spawn(move || run::<FailsOn13>(&cfg, NoConfig {}, &shutdown))
    };
    let svc = echo_service("flaky");
    poll_until(DEADLINE, "an echo", || {
        ping(&d.config, &svc, 1, Duration::from_millis(500)).ok()
    });
    assert!(ping(&d.config, &svc, 13, Duration::from_millis(200)).is_err());
    assert_eq!(ping(&d.config, &svc, 14, DEADLINE).unwrap(), 14);
    shutdown.request();
    assert_eq!(worker.join().unwrap().unwrap(), StopReason::Requested);
}
