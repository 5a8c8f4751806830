//! Heat: specific enthalpy per particle, conduction (explicit or implicit), temperature from
//! enthalpy, conducting walls, heat sources and surface losses.
pub mod enthalpy;
mod heat_source;
mod implicit;
mod walls;

pub use heat_source::{GpuHeatSource, HeatParams, POWER};
