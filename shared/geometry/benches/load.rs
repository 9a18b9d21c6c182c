//! Load-time bench (filled in below in a later commit).
fn main() {}
