//! Viscosity models (the non-pressure forces share `accel`, cleared each step).
pub mod monaghan2005;
