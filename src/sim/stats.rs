//! Per-step statistics: the simulation's own, reduced on the GPU (advect.wgsl per workgroup,
//! stats_reduce.wgsl over all), and the columns the stages add (a row of stats.csv).

use bytemuck::{Pod, Zeroable};

/// Keep in sync with `Stats` in shaders/shared/stats.wgsl (a test checks the size).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct GpuStats {
    pub kinetic_energy: f32,
    pub volume: f32,
    pub speed2_max: f32,
    pub speed_max_id: u32,
    pub compression_max: f32,
    pub compression_max_id: u32,
    pub bad: u32,
    pub bad_id: u32,
    /// sum -m g . (x - the domain's lowest corner) (J; J/m in 2D), >= 0.
    pub potential_energy: f32,
    pub _pad: u32,
}

/// A value of a stage's stats column.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cell {
    Int(u64),
    Real(f64),
}

impl Cell {
    pub fn value(self) -> f64 {
        match self {
            Cell::Int(v) => v as f64,
            Cell::Real(v) => v,
        }
    }
}

/// What one step reports: the columns every run has (the first of stats.csv), then those of
/// its stages in schedule order.
#[derive(Clone, Debug, Default)]
pub struct StepReport {
    pub step: u64,
    /// Time at the end of the step (s).
    pub time: f64,
    pub dt: f64,
    pub particles: u32,
    pub kinetic_energy: f64,
    /// sum -m g . (x - the domain's lowest corner) (J; J/m in 2D), not a column.
    pub potential_energy: f64,
    /// Final average density error of the constant-density solver (fraction of rho0).
    pub density_error: f64,
    /// Largest compression (rho - rho0) / rho0 at the start of the step, and its particle.
    pub density_error_max: f64,
    pub compression_max_id: u32,
    /// Final average error of the divergence-free solver (fraction of rho0).
    pub divergence_error: f64,
    pub pressure_iterations: u32,
    pub divergence_iterations: u32,
    pub volume: f64,
    /// The largest speed (m/s) and its particle.
    pub v_max: f64,
    pub speed_max_id: u32,
    /// Attempts of the step that were redone at a smaller dt (sim::control).
    pub retries: u32,
    /// Whether every solve of the step ended within its tolerance.
    pub converged: bool,
    pub wall_ms: f64,
    /// The stages' columns, by name.
    pub columns: Vec<(&'static str, Cell)>,
}

impl StepReport {
    /// A stage's column.
    pub fn column(&self, name: &str) -> Option<f64> {
        self.columns
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, c)| c.value())
    }
}
