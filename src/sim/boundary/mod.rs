//! Rigid boundaries: Akinci 2012 boundary particles, the force the fluid exerts on them, and
//! the prescribed motion of moving bodies.
pub mod akinci2012;
pub mod akinci2012_force;
pub mod rigid_motion;
