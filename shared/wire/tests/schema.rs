//! Pins the wire schema: a layout change without a `SCHEMA_VERSION` bump fails here.
use core::mem::{align_of, size_of};

use iceoryx2::prelude::ZeroCopySend;
use pingrip_wire::pipeline::{Grasp, JobEvent};
use pingrip_wire::*;

#[test]
fn schema_is_pinned() {
    // If this fails you changed a wire type: bump SCHEMA_VERSION and update the table.
    assert_eq!(SCHEMA_VERSION, 8);
    let layout: &[(&str, usize, usize)] = &[
        (
            "WireHeader",
            size_of::<WireHeader>(),
            align_of::<WireHeader>(),
        ),
        (
            "ReplyHeader",
            size_of::<ReplyHeader>(),
            align_of::<ReplyHeader>(),
        ),
        (
            "ErrorResponse",
            size_of::<ErrorResponse>(),
            align_of::<ErrorResponse>(),
        ),
        ("JobHeader", size_of::<JobHeader>(), align_of::<JobHeader>()),
        (
            "GripperParams",
            size_of::<GripperParams>(),
            align_of::<GripperParams>(),
        ),
        ("Grasp", size_of::<Grasp>(), align_of::<Grasp>()),
        ("JobEvent", size_of::<JobEvent>(), align_of::<JobEvent>()),
        ("GraphNode", size_of::<GraphNode>(), align_of::<GraphNode>()),
        (
            "GraphGrasp",
            size_of::<GraphGrasp>(),
            align_of::<GraphGrasp>(),
        ),
        (
            "GraphGraspsHeader",
            size_of::<GraphGraspsHeader>(),
            align_of::<GraphGraspsHeader>(),
        ),
        (
            "PlanRequest",
            size_of::<PlanRequest>(),
            align_of::<PlanRequest>(),
        ),
        ("PlanStep", size_of::<PlanStep>(), align_of::<PlanStep>()),
        (
            "GripperState",
            size_of::<GripperState>(),
            align_of::<GripperState>(),
        ),
        (
            "ChildStatus",
            size_of::<ChildStatus>(),
            align_of::<ChildStatus>(),
        ),
        (
            "StatusQuery",
            size_of::<StatusQuery>(),
            align_of::<StatusQuery>(),
        ),
    ];
    let expected: &[(&str, usize, usize)] = &[
        ("WireHeader", 40, 8),
        ("ReplyHeader", 184, 8),
        ("ErrorResponse", 144, 8),
        ("JobHeader", 160, 8),
        ("GripperParams", 64, 8),
        ("Grasp", 320, 8),
        ("JobEvent", 224, 8),
        ("GraphNode", 16, 4),
        ("GraphGrasp", 80, 8),
        ("GraphGraspsHeader", 104, 8),
        ("PlanRequest", 24, 8),
        ("PlanStep", 144, 8),
        ("GripperState", 80, 8),
        ("ChildStatus", 120, 8),
        ("StatusQuery", 48, 8),
    ];
    assert_eq!(layout, expected);
}

#[test]
fn type_names_are_stable() {
    // SAFETY: `type_name` is only unsafe for hand-written impls; these are derived.
    #[allow(
        unsafe_code,
        reason = "type_name() is an unsafe trait fn; derived impls"
    )]
    let names = unsafe {
        [
            WireHeader::type_name(),
            Grasp::type_name(),
            PlanStep::type_name(),
            ChildStatus::type_name(),
        ]
    };
    assert_eq!(
        names,
        [
            "pingrip::WireHeader",
            "pingrip::Grasp",
            "pingrip::PlanStep",
            "pingrip::ChildStatus"
        ]
    );
}

#[test]
fn unknown_schema_version_is_rejected_with_a_clear_error() {
    let mut hdr = WireHeader::new(MessageKind::PlanRequest, 7);
    hdr.schema_version = SCHEMA_VERSION + 1;
    let err = hdr.check(MessageKind::PlanRequest).unwrap_err();
    assert_eq!(
        err,
        WireError::SchemaMismatch {
            got: SCHEMA_VERSION + 1,
            expected: SCHEMA_VERSION
        }
    );
    assert!(err.to_string().contains(&format!(
        "schema version {} is not supported",
        SCHEMA_VERSION + 1
    )));
}

#[test]
fn wrong_kind_and_bad_shard_are_rejected() {
    let hdr = WireHeader::new(MessageKind::Job, 1).with_shard(2, 2);
    assert!(matches!(
        hdr.check(MessageKind::Job),
        Err(WireError::BadShard { .. })
    ));
    let hdr = WireHeader::new(MessageKind::Job, 1);
    assert!(matches!(
        hdr.check(MessageKind::GraspBatch),
        Err(WireError::UnexpectedKind { .. })
    ));
}

#[test]
fn reply_header_carries_remote_errors() {
    let hdr = ReplyHeader::err(
        MessageKind::PlanReply,
        3,
        ErrorResponse::new(ErrorCode::NotFound, "graph 3 is not built"),
    );
    let err = hdr.check(MessageKind::PlanReply).unwrap_err();
    assert_eq!(
        err.to_string(),
        "remote error NotFound: graph 3 is not built"
    );
    assert!(
        ReplyHeader::ok(MessageKind::PlanReply, 3)
            .check(MessageKind::PlanReply)
            .is_ok()
    );
}

#[test]
fn seq_marks_last_and_messages_truncate() {
    assert!(
        WireHeader::new(MessageKind::GraspBatch, 1)
            .with_seq(2, 3)
            .is_last()
    );
    assert!(
        !WireHeader::new(MessageKind::GraspBatch, 1)
            .with_seq(1, 3)
            .is_last()
    );
    let long = "é".repeat(300);
    assert_eq!(message(&long).len(), 120);
    for raw in 1..=14 {
        let kind = MessageKind::from_raw(raw).expect("kinds 1 to 14 exist");
        assert_eq!(kind as u32, raw);
    }
    assert_eq!(MessageKind::from_raw(15), None);
    assert_eq!(ErrorCode::from_raw(99), ErrorCode::Unknown);
}
