//! Pressure solvers.
pub mod dfsph;
