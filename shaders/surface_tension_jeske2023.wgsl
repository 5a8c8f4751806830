//! include fluid_neighbours particles linear
// Implicit surface tension: Jeske, Westhofen, Loeschner, Fernandez-Fernandez, Bender,
// "Implicit Surface Tension for SPH Fluid Simulation", ACM TOG 43(1), 2023, doi
// 10.1145/3631936, as SPlisHSPlasH 2.16 computes it (src/sim/surface_tension/jeske2023.rs):
// a cohesion between neighbours weighted by the kernel capped at one particle diameter,
//   W~(r) = 10/7 min(W(r), W(2R)),  G~ = 10/7 grad W beyond 2R, 0 inside it,
// linearised over the step into the pair weight (1/kg)
//   w_ij = 2/rho_ij [W~ + dt G~ . (v_i - v_j) - dt W~ (rho'_i + rho'_j) / rho_ij],
//   rho_ij = rho_i + rho_j, clamped at 0 (the reference does not; the clamp keeps A definite),
// and integrated by backward Euler, solved for the velocity change dv by conjugate gradients
// (linear_cg.wgsl):
//   (A u)_i = u_i + dt^2 sigma sum_j w_ij (u_i - u_j),
//   b_i = -dt sigma sum_j w_ij (x_ij + dt (v_i - v_j)),   then a_i += dv_i / dt.
// Passes:
// `density_rate`: rho'_i = sum_j m_j (v_i - v_j) . grad W_ij (the continuity equation's rate)
// `apply`:        ap = A p
// `rhs`:          b, and A's diagonal 1 + dt^2 sigma sum_j w_ij (the preconditioner)
// `precondition`: z = r / diagonal
// `accelerate`:   a_i += dv_i / dt
// `apply` and `precondition` do nothing once the solve is done. The padding j = i of the
// neighbour rows is left out (W~(0) is not 0). Keep in step with src/cpu/jeske2023.rs.
@group(0) @binding(0) var<uniform> params: SimParams;
@group(0) @binding(1) var<storage, read> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> vel: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> rho: array<f32>;
@group(0) @binding(4) var<storage, read> nbr_groups: array<vec4<u32>>;
@group(0) @binding(5) var<storage, read> nbr_count: array<u32>;
@group(0) @binding(6) var<storage, read_write> accel: array<vec4<f32>>;
// rho'_i (kg/(m^d s))
@group(0) @binding(7) var<storage, read_write> rate: array<f32>;
@group(0) @binding(9) var<storage, read> p: array<vec4<f32>>;
@group(0) @binding(10) var<storage, read_write> ap: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read> r: array<vec4<f32>>;
@group(0) @binding(12) var<storage, read_write> z: array<vec4<f32>>;
// A's diagonal
@group(0) @binding(13) var<storage, read_write> diagonal: array<f32>;
@group(0) @binding(15) var<storage, read_write> b: array<vec4<f32>>;
@group(0) @binding(16) var<storage, read> x: array<vec4<f32>>;
// Keep in sync with src/sim/surface_tension/jeske2023.rs.
struct JeskeParams {
    // the cohesion coefficient sigma (N/m in 3D, N/m^2 in 2D)
    sigma: f32,
    _pad0: f32,
    _pad1: f32,
    _pad2: f32,
}
@group(0) @binding(17) var<uniform> jeske: JeskeParams;
@group(0) @binding(18) var<storage, read> control: SolverControl;

const CAP_SCALE: f32 = 10.0 / 7.0;

// w_ij of particle i (kernel ki at xi, velocity vi) and neighbour j, x = x_i - x_j.
fn weight(i: u32, ki: Kernel, vi: vec3<f32>, j: u32, d: vec3<f32>) -> f32 {
    let r = length(d);
    let diameter = 2.0 * params.radius;
    let w = CAP_SCALE * min(pair_w(ki, j, r), pair_w(ki, j, diameter));
    let g = select(vec3<f32>(0.0), CAP_SCALE * pair_grad(ki, j, d, r), r > diameter);
    let rho_ij = rho[i] + rho[j];
    let dt = params.dt;
    let omega = 2.0 / rho_ij * (w + dt * dot(g, vi - vel[j].xyz) - dt * w * (rate[i] + rate[j]) / rho_ij);
    return max(omega, 0.0);
}

@compute @workgroup_size(WG_SIZE)
fn density_rate(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_fluid) {
        return;
    }
    let ki = fluid_kernel(i);
    let xi = pos[i].xyz;
    let vi = vel[i].xyz;
    var sum = 0.0;
    var n = fluid_neighbours(i);
    while (next_fluid(&n)) {
        let d = separation(xi, pos[n.j].xyz);
        // 0 for the padding j = i (d = 0)
        sum += fluid_mass(n.j) * dot(vi - vel[n.j].xyz, pair_grad(ki, n.j, d, length(d)));
    }
    rate[i] = sum;
}

@compute @workgroup_size(WG_SIZE)
fn apply(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (solver_done() || i >= params.n_fluid) {
        return;
    }
    let ki = fluid_kernel(i);
    let xi = pos[i].xyz;
    let vi = vel[i].xyz;
    let pi = p[i].xyz;
    var sum = vec3<f32>(0.0);
    var n = fluid_neighbours(i);
    while (next_fluid(&n)) {
        if (n.j != i) {
            sum += weight(i, ki, vi, n.j, separation(xi, pos[n.j].xyz)) * (pi - p[n.j].xyz);
        }
    }
    ap[i] = vec4<f32>(pi + params.dt * params.dt * jeske.sigma * sum, 0.0);
}

@compute @workgroup_size(WG_SIZE)
fn rhs(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_fluid) {
        return;
    }
    let ki = fluid_kernel(i);
    let xi = pos[i].xyz;
    let vi = vel[i].xyz;
    let dt = params.dt;
    var pull = vec3<f32>(0.0);
    var total = 0.0;
    var n = fluid_neighbours(i);
    while (next_fluid(&n)) {
        if (n.j != i) {
            let d = separation(xi, pos[n.j].xyz);
            let w = weight(i, ki, vi, n.j, d);
            pull += w * (d + dt * (vi - vel[n.j].xyz));
            total += w;
        }
    }
    b[i] = vec4<f32>(-dt * jeske.sigma * pull, 0.0);
    diagonal[i] = 1.0 + dt * dt * jeske.sigma * total;
}

@compute @workgroup_size(WG_SIZE)
fn precondition(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (solver_done() || i >= params.n_fluid) {
        return;
    }
    z[i] = vec4<f32>(r[i].xyz / diagonal[i], 0.0);
}

@compute @workgroup_size(WG_SIZE)
fn accelerate(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_fluid) {
        return;
    }
    accel[i] = vec4<f32>(accel[i].xyz + x[i].xyz / params.dt, 0.0);
}
