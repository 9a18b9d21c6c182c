//! Why a grasp is not feasible: the first physical check that failed.
use std::fmt;

use iceoryx2_bb_derive_macros::ZeroCopySend;
use iceoryx2_bb_elementary_traits::zero_copy_send::ZeroCopySend;
use serde::{Deserialize, Serialize};

/// The verdict of the physical checks on a grasp: feasible, or the first check that
/// failed with the values it compared. `Display` gives it in words.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, ZeroCopySend)]
#[repr(C)]
#[type_name("pingrip::Reason")]
pub enum Reason {
    /// Every check passed (or the paper's model skipped them).
    #[default]
    Feasible,
    /// The jaw separation with the absolute heights is outside the actuator's range.
    JawOutOfRange {
        /// The separation the grasp needs (mm).
        jaw_mm: f64,
        /// The actuator's smallest separation (mm).
        min_mm: f64,
        /// The actuator's largest separation (mm).
        max_mm: f64,
    },
    /// The part reaches the retracted pin tips (the top plate side).
    PartReachesPins {
        /// Height of the part's top above the bottom plate (mm).
        top_mm: f64,
        /// Height of the retracted pin tips (mm).
        tips_mm: f64,
    },
    /// A pin's tip sphere or shaft hits the (non-convex) part.
    PinHitsPart {
        /// The pin, 1 to 3 in increasing face index.
        pin: u32,
    },
}

impl Reason {
    /// True for [`Reason::Feasible`].
    pub fn is_feasible(&self) -> bool {
        matches!(self, Reason::Feasible)
    }

    /// A short stable name of the variant (for tables and counts).
    pub fn code(&self) -> &'static str {
        match self {
            Reason::Feasible => "feasible",
            Reason::JawOutOfRange { .. } => "jaw-out-of-range",
            Reason::PartReachesPins { .. } => "part-reaches-pins",
            Reason::PinHitsPart { .. } => "pin-hits-part",
        }
    }
}

impl fmt::Display for Reason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Reason::Feasible => f.write_str("feasible"),
            Reason::JawOutOfRange {
                jaw_mm,
                min_mm,
                max_mm,
            } => write!(
                f,
                "jaw separation {jaw_mm:.3} mm is outside the actuator range [{min_mm}, {max_mm}] mm"
            ),
            Reason::PartReachesPins { top_mm, tips_mm } => write!(
                f,
                "the part reaches {top_mm:.3} mm, not below the retracted pin tips at {tips_mm:.3} mm"
            ),
            Reason::PinHitsPart { pin } => write!(f, "pin {pin} (tip or shaft) hits the part"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_name_the_values() {
        let r = Reason::JawOutOfRange {
            jaw_mm: 12.3456,
            min_mm: 20.0,
            max_mm: 80.0,
        };
        assert_eq!(
            r.to_string(),
            "jaw separation 12.346 mm is outside the actuator range [20, 80] mm"
        );
        assert_eq!(
            Reason::PinHitsPart { pin: 2 }.to_string(),
            "pin 2 (tip or shaft) hits the part"
        );
        assert!(Reason::default().is_feasible());
        assert!(!r.is_feasible());
        assert_eq!(r.code(), "jaw-out-of-range");
    }

    #[test]
    fn json_keeps_the_variant_and_values() {
        let r = Reason::PartReachesPins {
            top_mm: 1.5,
            tips_mm: 1.0,
        };
        let back: Reason = serde_json::from_str(&serde_json::to_string(&r).unwrap()).unwrap();
        assert_eq!(back, r);
    }
}
