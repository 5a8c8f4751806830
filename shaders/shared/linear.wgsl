//! include params
// The control block of an iterative solver (src/sim/linear/mod.rs `SolverControl`) and the
// convergence settings of the mean-residual check (linear_converge.wgsl). Keep in sync with
// src/sim/linear/mod.rs.
struct SolverControl {
    // iterations the GPU check counted
    iterations: u32,
    // set at convergence or at the iteration limit: later iterations do nothing
    done: u32,
    // the residual of the last iteration, and of the one before where a solver records it
    residual: f32,
    previous: f32,
}

struct Convergence {
    min_iterations: u32,
    max_iterations: u32,
    // converged once the residual is at most this (after min_iterations)
    tolerance: f32,
    // the residual is the mean of the per-particle residuals times dt^dt_power (0 or 1)
    dt_power: u32,
}

// Solver passes stop doing work once the check has set `done` (the stage declares
// `control: SolverControl`). The per-particle passes have no barrier, so each invocation
// reads the flag itself (a barrier costs llvmpipe a coroutine switch per invocation).
fn solver_done() -> bool {
    return control.done != 0u;
}

// The scalars of a conjugate-gradient solve (shaders/linear_cg.wgsl), written by
// linear_dot.wgsl's `total` (slots in src/sim/linear/cg.rs). Keep in sync with
// src/sim/linear/cg.rs.
struct CgScalars {
    // r . z of the last iteration
    rz: f32,
    // r . z and r . r of this one
    rz_new: f32,
    rr: f32,
    // p . A p; b . b, or x . x where the residual is measured against the solution
    pap: f32,
    bb: f32,
    // b . b
    b_norm2: f32,
    _pad1: f32,
    _pad2: f32,
}
