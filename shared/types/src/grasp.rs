//! An immobilizing grasp and its pins.
use iceoryx2_bb_derive_macros::ZeroCopySend;
use iceoryx2_bb_elementary_traits::zero_copy_send::ZeroCopySend;
use serde::{Deserialize, Serialize};

use crate::Reason;

/// One pin of a grasp.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::Pin")]
pub struct Pin {
    /// Grid column, prototype normalised (min q = 0).
    pub q: i32,
    /// Grid row, prototype normalised (min r = 0).
    pub r: i32,
    /// Extension in steps, normalised (min h = 0).
    pub h: i32,
    /// Index of the part face it touches.
    pub face: u32,
    /// Pin tip centre in the object frame of the bottom (grid units).
    pub centre: [f64; 3],
    /// Contact point on the real part, mesh frame (mm).
    pub contact: [f64; 3],
}

/// The physical verdict on a grasp and how it would be executed.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::Feasibility")]
pub struct Feasibility {
    /// [`Reason::Feasible`], or the first physical check that failed.
    pub reason: Reason,
    /// Added to the normalised heights for execution (most clearance).
    pub height_offset: i32,
    /// Jaw separation with the absolute heights (mm).
    pub jaw_mm: f64,
}

impl Feasibility {
    /// True when every physical check passed (or the paper's model skipped them).
    pub fn feasible(&self) -> bool {
        self.reason.is_feasible()
    }
}

/// An immobilizing grasp: bottom support + prototype + normalised heights, with the
/// continuous parameters they determine.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::Grasp")]
pub struct Grasp {
    /// Index of the bottom support (hull facet).
    pub bottom: u32,
    /// Index of the work unit (a bottom and a first pin face) that found it: grasps
    /// merged from shards by this index, stably, come out in the order of one
    /// unsharded run.
    pub quadruple: u32,
    /// The three pins, in increasing face index.
    pub pins: [Pin; 3],
    /// μ of the face triple (`n = −Σ μ_i n_i`).
    pub mu: [f64; 3],
    /// Object orientation θ0 = α + π (radians).
    pub theta: f64,
    /// Object position in the gripper frame (grid units), prototype normalised.
    pub x: f64,
    /// See `x`.
    pub y: f64,
    /// Jaw separation δ0 for the normalised heights (grid units).
    pub delta: f64,
    /// Centre of pressure on the support, object frame (grid units).
    pub cop: [f64; 2],
    /// The physical verdict.
    pub feasibility: Feasibility,
}

impl Grasp {
    /// True when the grasp passed the physical checks.
    pub fn feasible(&self) -> bool {
        self.feasibility.feasible()
    }

    /// The prototype: the normalised pin positions with their faces.
    pub fn prototype(&self) -> [(i32, i32, u32); 3] {
        self.pins.map(|p| (p.q, p.r, p.face))
    }

    /// The canonical identity of a grasp (docs/CONVENTIONS.md), independent of any
    /// indexing: the bottom's outward normal and the sorted (q, r, h, contact point) of
    /// the pins, with lengths quantised to 1e-6 (normal) and 1e-6 mm (contacts) so equal
    /// grasps compare equal.
    pub fn canonical_key(&self, bottom_normal: [f64; 3]) -> CanonicalKey {
        let qz = |x: f64| (x * 1e6).round() as i64;
        let mut pins = self.pins.map(|p| (p.q, p.r, p.h, p.contact.map(qz)));
        pins.sort_unstable();
        CanonicalKey {
            normal: bottom_normal.map(qz),
            pins,
        }
    }

    /// Width and height of the prototype's bounding box in grid steps.
    pub fn extent(&self) -> (i32, i32) {
        let w = self.pins.iter().map(|p| p.q).max().unwrap_or(0);
        let h = self.pins.iter().map(|p| p.r).max().unwrap_or(0);
        (w, h)
    }
}

/// See [`Grasp::canonical_key`].
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct CanonicalKey {
    /// Quantised outward normal of the bottom.
    pub normal: [i64; 3],
    /// Sorted pins: (q, r, h, quantised contact).
    pub pins: [(i32, i32, i32, [i64; 3]); 3],
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pin(q: i32, r: i32, h: i32) -> Pin {
        Pin {
            q,
            r,
            h,
            face: 0,
            centre: [0.0; 3],
            contact: [q as f64, r as f64, 1.0 / 3.0],
        }
    }

    #[test]
    fn layouts_are_pinned() {
        // The wire's schema version guards these sizes; change both together.
        assert_eq!(core::mem::size_of::<Pin>(), 64);
        assert_eq!(core::mem::size_of::<Reason>(), 32);
        assert_eq!(core::mem::size_of::<Feasibility>(), 48);
        assert_eq!(
            core::mem::size_of::<Grasp>(),
            8 + 3 * 64 + 24 + 32 + 16 + 48
        );
    }

    #[test]
    fn the_key_ignores_pin_order_and_float_noise() {
        let mut a = Grasp {
            pins: [pin(0, 0, 1), pin(2, 1, 0), pin(1, 3, 2)],
            ..Grasp::default()
        };
        let key = a.canonical_key([0.0, 0.0, -1.0]);
        a.pins.swap(0, 2);
        a.pins[1].contact[0] += 1e-9;
        assert_eq!(a.canonical_key([0.0, 0.0, -1.0 + 1e-9]), key);
        a.pins[1].h += 1;
        assert_ne!(a.canonical_key([0.0, 0.0, -1.0]), key);
        assert_eq!(a.extent(), (2, 3));
    }

    #[test]
    fn feasible_is_the_reason() {
        let mut g = Grasp::default();
        assert!(g.feasible());
        g.feasibility.reason = Reason::PinHitsPart { pin: 1 };
        assert!(!g.feasible());
    }
}
