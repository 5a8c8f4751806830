//! One driver for the iterative solvers that run on the GPU (DFSPH's two Jacobi solves, the
//! implicit heat solve). A solver's iterations are passes that update its unknowns and a
//! 16-byte control block on the GPU (`SolverControl`); the driver records a chunk of
//! iterations, reads the control block back, and asks the solver's stopping rule whether to
//! stop or how many more to record. Iterations after convergence cost nothing where the GPU
//! decides (`GpuDecides`: each pass returns once `done` is set); where the host decides from
//! the residuals (`Contraction`), the chunk is sized so that it ends where the solve is
//! expected to converge.
//! Shared kernels: shaders/linear_converge.wgsl (the mean of per-particle residuals against a
//! tolerance, into the control block). CPU twin: src/cpu/linear.rs.

pub mod cg;
pub mod stopping;
pub mod velocity_solve;

use super::encoding::Encoding;
use crate::error::GpuError;
use bytemuck::{Pod, Zeroable};
pub use stopping::{Contraction, GpuDecides, Stopping};

/// A solver's control block. Keep in sync with `SolverControl` in shaders/shared/linear.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct SolverControl {
    /// Iterations the GPU counted (solvers whose GPU check counts them).
    pub iterations: u32,
    /// Set by the GPU check at convergence or at the iteration limit.
    pub done: u32,
    /// The residual of the last iteration, in the solver's unit.
    pub residual: f32,
    /// The residual of the iteration before (solvers that record it).
    pub previous: f32,
}

/// The convergence settings of the mean-residual check (shaders/linear_converge.wgsl). Keep
/// in sync with `Convergence` in shaders/shared/linear.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct Convergence {
    pub min_iterations: u32,
    pub max_iterations: u32,
    /// Converged once the residual is at most this, after min_iterations.
    pub tolerance: f32,
    /// The residual is the mean of the particles' residuals times dt^dt_power (0 or 1).
    pub dt_power: u32,
}

/// A solver's GPU side, as the driver sees it.
pub trait Iterations {
    /// Records `count` iterations, the first of them iteration number `done` of this solve.
    fn encode(&self, e: &mut Encoding, done: u32, count: u32);
    /// The control block the iterations update.
    fn control(&self) -> &wgpu::Buffer;
    /// The most iterations one solve may take.
    fn max_iterations(&self) -> u32;
}

/// How a solve ended.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Solved {
    /// The control block after the last chunk.
    pub control: SolverControl,
    /// Iterations recorded (for a solver whose GPU stops early, more than it ran).
    pub recorded: u32,
}

/// Runs a solve: chunks of iterations, each followed by a read of the control block, until
/// the stopping rule ends it.
pub fn solve(
    e: &mut Encoding,
    solver: &dyn Iterations,
    stop: &mut dyn Stopping,
) -> Result<Solved, GpuError> {
    let max = solver.max_iterations();
    let mut chunk = stop.first_chunk(max).clamp(1, max);
    let mut recorded = 0;
    loop {
        solver.encode(e, recorded, chunk);
        recorded += chunk;
        let bytes = e.read(&[(solver.control(), 16)])?;
        let control: SolverControl = bytemuck::pod_read_unaligned(&bytes[0]);
        match stop.next(&control, recorded, chunk, max) {
            Some(more) if recorded < max => chunk = more.clamp(1, max - recorded),
            _ => return Ok(Solved { control, recorded }),
        }
    }
}
