//! include linear
// Parameters of one DFSPH solver (divergence-free or constant-density), besides its
// convergence settings (shared/linear.wgsl). Keep in sync with src/sim/pressure/dfsph/mod.rs
// (`SolverParams`).
struct SolverParams {
    // divergence solver: particles with fewer neighbours (fluid + boundary) get no warm start
    // and their residual is not counted
    neighbour_threshold: u32,
    // 0: divergence-free solver (error scaled by dt), 1: constant-density solver
    mode: u32,
    // cap of the warm-start value: kappa_v,prev dt_prev (divergence-free solver), kappa_prev
    // dt^2 (constant-density solver)
    warm_start_cap: f32,
    // fraction of the capped value it starts from
    warm_start: f32,
}

// dt for the divergence solver, dt^2 for the density solver: the power of dt that turns the
// operator A kappa into the unit of the source term.
fn solver_scale() -> f32 {
    if (solver.mode == 0u) {
        return params.dt;
    }
    return params.dt * params.dt;
}

