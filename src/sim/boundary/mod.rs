//! Rigid boundaries: Akinci 2012 boundary particles, and the force the fluid exerts on them.
pub mod akinci2012;
pub mod akinci2012_force;
