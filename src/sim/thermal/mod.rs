//! Heat: specific enthalpy per particle, conduction, temperature from enthalpy.
pub mod enthalpy;
