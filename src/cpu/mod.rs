//! Scalar CPU references of the GPU stages, same names, written to be compared with the shaders
//! rather than to be fast. Used by the tests.

pub mod akinci2012;
pub mod dfsph;
pub mod enthalpy;
pub mod kernel;
pub mod neighbours;
pub mod viscosity;
