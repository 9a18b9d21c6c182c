//! The service catalogue: the supervisor's creation and a child's open agree on types
//! and QoS, and slices travel zero-copy (loaned, written in place) with their header.
use std::time::Duration;

use iceoryx2::prelude::*;
use pingrip_runtime::catalog::{self, Catalog};
use pingrip_runtime::create_node;
use pingrip_tests::harness::TestDomain;
use pingrip_wire::pipeline::{Grasp, Reason};
use pingrip_wire::{MessageKind, WireHeader};

#[test]
fn supervisor_creates_and_children_open_every_service() {
    let d = TestDomain::new("catalog");
    let sup = create_node("sup", &d.config).unwrap();
    let _owner = Catalog::open_or_create(&sup).unwrap();
    let _hb = catalog::heartbeat(&sup, "grasp-enum", 1, Some(Duration::from_millis(500))).unwrap();
    let child = create_node("child", &d.config).unwrap();
    let _opened = Catalog::open_or_create(&child).unwrap();
    let hb = catalog::heartbeat(&child, "grasp-enum", 1, None).unwrap();
    assert_eq!(
        hb.static_config().deadline(),
        Some(Duration::from_millis(500))
    );
}

#[test]
fn grasp_batches_travel_as_loaned_slices() {
    let d = TestDomain::new("slices");
    let node = create_node("shard", &d.config).unwrap();
    let svc = catalog::grasps(&node).unwrap();
    let publisher = svc
        .publisher_builder()
        .initial_max_slice_len(64)
        .allocation_strategy(AllocationStrategy::PowerOfTwo)
        .create()
        .unwrap();
    let subscriber = svc.subscriber_builder().create().unwrap();
    let mut batch = publisher.loan_slice_uninit(100).unwrap();
    *batch.user_header_mut() = WireHeader::new(MessageKind::GraspBatch, 9)
        .with_shard(1, 2)
        .with_seq(0, 1);
    let batch = batch.write_from_fn(|i| {
        let mut g = Grasp {
            quadruple: i as u32,
            ..Grasp::default()
        };
        if i % 2 == 0 {
            g.feasibility.reason = Reason::PinHitsPart { pin: 3 };
        }
        g
    });
    batch.send().unwrap();
    let sample = subscriber.receive().unwrap().expect("a batch");
    sample.user_header().check(MessageKind::GraspBatch).unwrap();
    assert!(sample.user_header().is_last());
    assert_eq!(sample.payload().len(), 100);
    assert_eq!(sample.payload()[99].quadruple, 99);
    assert!(sample.payload()[99].feasible());
    // The reason, with its values, travels too: online clients see why.
    assert_eq!(
        sample.payload()[98].feasibility.reason,
        Reason::PinHitsPart { pin: 3 }
    );
}
