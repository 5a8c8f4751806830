//! include dfsph
// DFSPH convergence test on the GPU: average error = sum of the particles' residuals / n
// (times dt for the divergence solver, so both compare to a fraction of rho0); counts the
// iteration and sets `done` at convergence (after min_iterations) or at max_iterations.
const CHECK_THREADS: u32 = 256u;

@group(0) @binding(0) var<uniform> params: SimParams;
@group(0) @binding(1) var<uniform> solver: SolverParams;
@group(0) @binding(2) var<storage, read> residual: array<f32>;
@group(0) @binding(3) var<storage, read_write> control: SolverControl;

var<workgroup> wg_sum: array<f32, CHECK_THREADS>;
var<workgroup> wg_done: u32;

@compute @workgroup_size(CHECK_THREADS)
fn main(@builtin(local_invocation_id) lid: vec3<u32>) {
    if (lid.x == 0u) {
        wg_done = control.done;
    }
    if (workgroupUniformLoad(&wg_done) != 0u) {
        return;
    }
    var s = 0.0;
    for (var k = lid.x; k < params.n_fluid; k += CHECK_THREADS) {
        s += residual[k];
    }
    wg_sum[lid.x] = s;
    workgroupBarrier();
    for (var stride = CHECK_THREADS / 2u; stride > 0u; stride /= 2u) {
        if (lid.x < stride) {
            wg_sum[lid.x] += wg_sum[lid.x + stride];
        }
        workgroupBarrier();
    }
    if (lid.x == 0u) {
        var err = wg_sum[0] / f32(params.n_fluid);
        if (solver.mode == 0u) {
            err *= params.dt;
        }
        let it = control.iterations + 1u;
        let converged = it >= solver.min_iterations && err <= solver.max_error;
        control.iterations = it;
        control.error = err;
        control.done = select(0u, 1u, converged || it >= solver.max_iterations);
    }
}
