//! include linear
// Preconditioned conjugate gradients (Hestenes & Stiefel 1952; Saad, "Iterative Methods for
// Sparse Linear Systems", 2003, Alg. 9.1) on vectors with one vec4 per unknown; the operator
// A and the preconditioner M^-1 are passes of the method that owns the solve, and the dots
// are linear_dot.wgsl's (src/sim/linear/cg.rs records the order):
// start:      ap = A x0 (operator); `start`: r = b - ap; z = M^-1 r; dots r.z, r.r, and b.b
//             (x.x where the residual is measured against the solution) into `bb` with b.b
//             into `b_norm2`; `begin`: p = z, the control block's start (done if |r| <=
//             tolerance |b|; for b = 0, x = 0 and done)
// iteration:  ap = A p; dot p.ap; `update`: alpha = r.z / p.ap, x += alpha p, r -= alpha ap;
//             z = M^-1 r; dots r.z, r.r (and x.x, b.b); `direction`: p = z + beta p,
//             beta = (r.z)_new / r.z, unless this iteration ends the solve; `close`: the
//             iteration counted, residual = |r| / sqrt(bb), done at convergence (after
//             min_iterations) or the limit.
// Every pass but `start` and `begin` does nothing once the solve is done.
@group(0) @binding(0) var<uniform> count: Count;
@group(0) @binding(1) var<uniform> convergence: Convergence;
@group(0) @binding(2) var<storage, read_write> x: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> b: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> r: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read> z: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read_write> p: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read> ap: array<vec4<f32>>;
@group(0) @binding(8) var<storage, read_write> scalars: CgScalars;
@group(0) @binding(9) var<storage, read_write> control: SolverControl;

// |r| / |b|, or |r| / |x| against the solution but never against less than 1e-3 |b| (a
// solution that small is zero to the solve's precision).
fn relative_residual() -> f32 {
    return sqrt(scalars.rr / max(scalars.bb, max(1.0e-6 * scalars.b_norm2, 1.0e-30)));
}

// The iteration `it` (1 for the first) ends the solve.
fn ends(it: u32) -> bool {
    let converged = it >= convergence.min_iterations && relative_residual() <= convergence.tolerance;
    return converged || it >= convergence.max_iterations;
}

@compute @workgroup_size(WG_SIZE)
fn start(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i < count.n) {
        r[i] = b[i] - ap[i];
    }
}

@compute @workgroup_size(WG_SIZE)
fn begin(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    // b = 0: the solution is x = 0, whatever the warm start
    let zero = scalars.b_norm2 == 0.0;
    if (i < count.n) {
        p[i] = z[i];
        if (zero) {
            x[i] = vec4<f32>(0.0);
        }
    }
    if (i == 0u) {
        scalars.rz = scalars.rz_new;
        let residual = select(relative_residual(), 0.0, zero);
        // a start within the tolerance takes no iteration
        control = SolverControl(0u, select(0u, 1u, residual <= convergence.tolerance), residual, residual);
    }
}

@compute @workgroup_size(WG_SIZE)
fn update(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (solver_done() || i >= count.n) {
        return;
    }
    let alpha = select(0.0, scalars.rz / scalars.pap, scalars.pap != 0.0);
    x[i] += alpha * p[i];
    r[i] -= alpha * ap[i];
}

@compute @workgroup_size(WG_SIZE)
fn direction(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (solver_done() || i >= count.n || ends(control.iterations + 1u)) {
        return;
    }
    let beta = scalars.rz_new / scalars.rz;
    p[i] = z[i] + beta * p[i];
}

@compute @workgroup_size(1)
fn close() {
    if (solver_done()) {
        return;
    }
    let it = control.iterations + 1u;
    control.done = select(0u, 1u, ends(it));
    control.previous = control.residual;
    control.iterations = it;
    control.residual = relative_residual();
    scalars.rz = scalars.rz_new;
}
