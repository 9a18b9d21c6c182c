//! path-search service: plan queries
