//! Client of a running pingrip cell.
