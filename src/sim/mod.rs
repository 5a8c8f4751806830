//! The simulation: particle state, neighbour grid, and the step schedule built from the scene.

pub mod boundary;
pub mod grid;
pub mod params;
pub mod pressure;
pub mod solid;
pub mod state;
pub mod stats;
pub mod step;
pub mod thermal;
pub mod viscosity;

pub use step::{FrameData, MemoryEstimate, Simulation};
