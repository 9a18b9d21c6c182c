//! A client reads received graphs in place: it keeps samples while the service lets it
//! borrow more, copies past that, and never blocks its own receiving.
use iceoryx2::prelude::*;
use pingrip_client::Leases;
use pingrip_runtime::catalog::{self, GRAPH_BORROWED};
use pingrip_runtime::create_node;
use pingrip_tests::harness::TestDomain;
use pingrip_wire::{MessageKind, WireHeader};

#[test]
fn graphs_are_kept_in_place_up_to_the_borrow_limit_then_copied() {
    let d = TestDomain::new("received");
    let node = create_node("client", &d.config).unwrap();
    let svc = catalog::graph(&node).unwrap();
    let publisher = svc
        .publisher_builder()
        .initial_max_slice_len(16)
        .allocation_strategy(AllocationStrategy::PowerOfTwo)
        .create()
        .unwrap();
    let subscriber = svc.subscriber_builder().create().unwrap();
    let limit = GRAPH_BORROWED - 1;
    let leases = Leases::new(limit);
    let send = |job: u64| {
        let mut s = publisher.loan_slice_uninit(1000 + job as usize).unwrap();
        *s.user_header_mut() = WireHeader::new(MessageKind::GraphTargets, job).with_seq(1, 2);
        s.write_from_fn(|i| (i as u32) ^ (job as u32))
            .send()
            .unwrap();
    };
    let mut kept = Vec::new();
    for job in 0..2 * GRAPH_BORROWED as u64 {
        send(job);
        // Receiving never fails: at most `limit` samples are held, one is free.
        let sample = subscriber.receive().unwrap().expect("a graph slice");
        kept.push((job, leases.keep(sample)));
        assert_eq!(leases.held(), (job as usize + 1).min(limit));
    }
    for (job, r) in &kept {
        assert_eq!(r.is_shared(), (*job as usize) < limit, "job {job}");
        assert_eq!(r.len(), 1000 + *job as usize);
        assert!(
            r.iter()
                .enumerate()
                .all(|(i, v)| *v == (i as u32) ^ (*job as u32))
        );
    }
    // Dropping kept samples gives their leases back; a copy holds none.
    kept.drain(..3);
    assert_eq!(leases.held(), limit - 3);
    let copy = kept[0].1.clone();
    assert!(!copy.is_shared());
    assert_eq!(copy, kept[0].1);
    send(99);
    let r = leases.keep(subscriber.receive().unwrap().expect("a graph slice"));
    assert!(r.is_shared());
    assert_eq!(leases.held(), limit - 2);
}
