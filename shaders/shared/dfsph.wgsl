//! include params
// Parameters and control block of one DFSPH solver (divergence-free or constant-density).
// Keep in sync with src/sim/pressure/dfsph.rs (`SolverParams`, `SolverControl`).
struct SolverParams {
    min_iterations: u32,
    max_iterations: u32,
    // divergence solver: particles with fewer neighbours (fluid + boundary) get no source term
    neighbour_threshold: u32,
    // 0: divergence-free solver (error scaled by dt), 1: constant-density solver
    mode: u32,
    // stop once the average error (a fraction of rho0) is below this
    max_error: f32,
    // cap of the warm-start value kappa_prev * dt_prev^c (c = 1 or 2)
    warm_start_cap: f32,
    // fraction of the capped value it starts from
    warm_start: f32,
    _pad: f32,
}

struct SolverControl {
    iterations: u32,
    done: u32,
    error: f32,
    _pad: u32,
}

// dt for the divergence solver, dt^2 for the density solver: the power of dt that turns the
// operator A kappa into the unit of the source term.
fn solver_scale() -> f32 {
    if (solver.mode == 0u) {
        return params.dt;
    }
    return params.dt * params.dt;
}

fn solver_prev_scale() -> f32 {
    if (solver.mode == 0u) {
        return params.dt_prev;
    }
    return params.dt_prev * params.dt_prev;
}

// Solver passes stop doing work once the GPU-side convergence check has set `done`. The
// per-particle passes have no barrier, so each invocation reads the flag itself (a barrier
// costs llvmpipe a coroutine switch per invocation).
fn solver_is_done() -> bool {
    return control.done != 0u;
}
