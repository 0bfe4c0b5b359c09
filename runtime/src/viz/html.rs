//! HTML viewer.
