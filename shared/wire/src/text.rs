//! Fixed-capacity strings used inside messages.
use iceoryx2_bb_container::string::StaticString;

/// Capacity of a service/child name on the wire (bytes).
pub type ChildName = StaticString<32>;
/// Capacity of a human-readable error message on the wire (bytes).
pub type Message = StaticString<120>;

/// Builds a [`ChildName`], truncating at the capacity (names are validated by the
/// supervisor config, so truncation only hits hand-made values).
pub fn child_name(s: &str) -> ChildName {
    ChildName::from_str_truncated(s).unwrap_or_default()
}

/// Builds a [`Message`], truncating at the capacity. Non-ASCII input is replaced by
/// `?` because the fixed string only holds bytes < 128.
pub fn message(s: &str) -> Message {
    let ascii: String = s
        .chars()
        .map(|c| if c.is_ascii() && c != '\0' { c } else { '?' })
        .collect();
    Message::from_str_truncated(&ascii).unwrap_or_default()
}
