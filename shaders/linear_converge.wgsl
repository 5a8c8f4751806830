//! include linear
// The convergence check of a solve whose iterations leave a residual per particle: residual =
// sum of the particles' residuals / n (times dt where convergence.dt_power = 1, so that both
// DFSPH solvers compare a fraction of rho0); counts the iteration and sets `done` at
// convergence (after min_iterations) or at max_iterations. One 256-thread workgroup.
const CHECK_THREADS: u32 = 256u;

@group(0) @binding(0) var<uniform> params: SimParams;
@group(0) @binding(1) var<uniform> convergence: Convergence;
@group(0) @binding(2) var<storage, read> residual: array<f32>;
@group(0) @binding(3) var<storage, read_write> control: SolverControl;

var<workgroup> wg_sum: array<f32, CHECK_THREADS>;
var<workgroup> wg_done: u32;

@compute @workgroup_size(CHECK_THREADS)
fn mean(@builtin(local_invocation_id) lid: vec3<u32>) {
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
        if (convergence.dt_power == 1u) {
            err *= params.dt;
        }
        let it = control.iterations + 1u;
        let converged = it >= convergence.min_iterations && err <= convergence.tolerance;
        control.iterations = it;
        control.residual = err;
        control.done = select(0u, 1u, converged || it >= convergence.max_iterations);
    }
}
