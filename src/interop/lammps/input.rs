//! The input script (placeholder).
