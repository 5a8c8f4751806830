//! Rigid boundaries.
pub mod akinci2012;
