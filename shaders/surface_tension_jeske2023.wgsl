//! include fluid_neighbours wall_neighbours particles linear boundary_velocity enthalpy
// Implicit surface tension: Jeske, Westhofen, Loeschner, Fernandez-Fernandez, Bender,
// "Implicit Surface Tension for SPH Fluid Simulation", ACM TOG 43(1), 2023, doi
// 10.1145/3631936, as SPlisHSPlasH 2.16 computes it (src/sim/surface_tension/jeske2023.rs):
// a cohesion between neighbours weighted by the kernel capped at one particle diameter,
//   W~(r) = 10/7 min(W(r), W(2R)),  G~ = 10/7 grad W beyond 2R, 0 inside it,
// linearised over the step into the pair weight (1/kg)
//   w_ij = 2/rho_ij [W~ + dt G~ . (v_i - v_j) - dt W~ (rho'_i + rho'_j) / rho_ij]
// (jeske.linearised = 1), or frozen at the step's start, w_ij = 2/rho_ij W~ (0: the default;
// the linearised terms make a drop at rest jitter, docs/design.md),
//   rho_ij = rho_i + rho_j, clamped at 0 (the reference does not; the clamp keeps A definite),
// and integrated by backward Euler, solved for the velocity change dv by conjugate gradients
// (linear_cg.wgsl):
//   (A u)_i = u_i + dt^2 sigma sum_j w_ij (u_i - u_j),
//   b_i = -dt sigma sum_j w_ij (x_ij + dt (v_i - v_j)),   then a_i += dv_i / dt.
// Adhesion (jeske.adhesion = 1) against the walls' Akinci particles, each with psi_b = rho0 V_b
// as its mass and its body's coefficient sigma_b (the reference has it for volume maps only):
//   w_ib = (m + psi_b)/m / rho_ib [W^ + dt G^ . (v_i - v_b) - dt W^ rho'_i / rho_ib],
//   rho_ib = rho_i + rho0, W^ = min(W(r), W(2R)), G^ = grad W beyond 2R (no 10/7), clamped at 0;
//   A gains dt^2 sum_b sigma_b w_ib u_i, b gains -dt sum_b sigma_b w_ib (x_ib + dt (v_i - v_b)).
// With volume contraction (per-particle support radii): a pair takes the kernel of the mean
// radius h_ij (a wall pair the mean of h_i and h), the cap at its diameter 2 R_ij = 2 R h_ij / h,
// and the weight times (h / h_ij)^(3 - d) (`calibration`: the material's gamma at any radius);
// for a wall pair the factor is approximate, V_b keeping the wall's spacing.
// gamma(T) (jeske.varies = 1): each particle's s_i = gamma(T_i) / gamma_ref, the pair weight
// w_ij times (s_i + s_j) / 2 (symmetric); without it the factor is exactly 1.
// Passes:
// `scale_of_temperature`: s_i from the particle's enthalpy, gamma per row of the enthalpy
//                 table interpolated as T is
// `density_rate`: rho'_i = sum_j m_j (v_i - v_j) . grad W_ij (the continuity equation's rate)
// `apply`:        ap = A p; joined to the implicit viscosity's solve (jeske.joint = 1, p and
//                 ap its vectors), ap += (A - I) p after the viscosity's A p
// `rhs`:          b, A's diagonal 1 + dt^2 (sigma sum_j w_ij + sum_b sigma_b w_ib) (the
//                 preconditioner) and the walls' sum_b sigma_b w_ib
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
// rho'_i (kg/(m^d s)); one unread entry with frozen weights
@group(0) @binding(7) var<storage, read_write> rate: array<f32>;
@group(0) @binding(9) var<storage, read> p: array<vec4<f32>>;
@group(0) @binding(10) var<storage, read_write> ap: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read> r: array<vec4<f32>>;
@group(0) @binding(12) var<storage, read_write> z: array<vec4<f32>>;
// A's diagonal
@group(0) @binding(13) var<storage, read_write> diagonal: array<f32>;
@group(0) @binding(15) var<storage, read_write> b: array<vec4<f32>>;
@group(0) @binding(16) var<storage, read> x: array<vec4<f32>>;
@group(0) @binding(14) var<storage, read> nbr_slots: array<u32>;
// xyz: boundary particle position, w: its volume V_b (m^3)
@group(0) @binding(19) var<storage, read> bpos: array<vec4<f32>>;
// the boundary particles' velocities (m/s), read only where params.moving_boundary is 1
@group(0) @binding(20) var<storage, read> bvel: array<vec4<f32>>;
// per boundary particle: sigma_b of its body
@group(0) @binding(21) var<storage, read> adhesion: array<f32>;
// per particle: sum_b sigma_b w_ib (`rhs`, for `apply`)
@group(0) @binding(22) var<storage, read_write> wall_sum: array<f32>;
// per particle: s_i = gamma(T_i) / gamma_ref (read where jeske.varies is 1)
@group(0) @binding(23) var<storage, read_write> scale: array<f32>;
@group(0) @binding(24) var<storage, read> enthalpy_table: array<vec4<f32>>;
// gamma (N/m) per row of enthalpy_table
@group(0) @binding(25) var<storage, read> surface_tension_rows: array<f32>;
@group(0) @binding(26) var<storage, read> enthalpy: array<f32>;
// per particle: its thermal tag (shared/thermal.wgsl: the material above bit 0)
@group(0) @binding(27) var<storage, read> tags: array<u32>;
// Keep in sync with src/sim/surface_tension/jeske2023.rs.
struct JeskeParams {
    // the cohesion coefficient sigma (N/m in 3D, N/m^2 in 2D)
    sigma: f32,
    // 1: a wall adheres (the walls' terms), 0: none
    adhesion: u32,
    // 1: the terms join the implicit viscosity's solve (viscosity_weiler2018.wgsl)
    joint: u32,
    // 1: gamma(T), each particle's scale
    varies: u32,
    // gamma_ref (N/m): sigma's gamma
    gamma_ref: f32,
    // 1: the pair weights linearised over the step (the paper's and the reference's), 0:
    // frozen at the step's start (W~ alone)
    linearised: u32,
    _pad2: f32,
    _pad3: f32,
}
@group(0) @binding(17) var<uniform> jeske: JeskeParams;
@group(0) @binding(18) var<storage, read> control: SolverControl;

const CAP_SCALE: f32 = 10.0 / 7.0;

// The coefficient's factor for a pair of kernel k: sigma is calibrated at params.h
// (cpu::jeske2023::coefficient), and with the geometric support radius a pair at h_ij takes
// the same surface tension with (h / h_ij)^(3 - d) times it (exactly 1 in 3D).
fn calibration(k: Kernel) -> f32 {
    if (!VARIABLE_SUPPORT || params.dim == 3u) {
        return 1.0;
    }
    return params.h / k.h;
}

// w_ij of particle i (kernel ki at xi, velocity vi) and neighbour j, x = x_i - x_j, the cap at
// the pair's diameter 2 R_ij, times the pair's calibration.
fn weight(i: u32, ki: Kernel, vi: vec3<f32>, j: u32, d: vec3<f32>) -> f32 {
    let r = length(d);
    let k = pair_kernel(ki, pos[j].w);
    let diameter = 2.0 * kernel_radius(k);
    let w = CAP_SCALE * min(kernel_w(k, r), kernel_w(k, diameter));
    let rho_ij = rho[i] + rho[j];
    var omega = 2.0 / rho_ij * w;
    if (jeske.linearised != 0u) {
        let g = select(vec3<f32>(0.0), CAP_SCALE * kernel_grad(k, d, r), r > diameter);
        let dt = params.dt;
        omega = 2.0 / rho_ij * (w + dt * dot(g, vi - vel[j].xyz) - dt * w * (rate[i] + rate[j]) / rho_ij);
    }
    var s = 1.0;
    if (jeske.varies != 0u) {
        s = 0.5 * (scale[i] + scale[j]);
    }
    return s * calibration(k) * max(omega, 0.0);
}

// sigma_b w_ib of particle i and wall particle b, x = x_i - x_b.
fn wall_weight(i: u32, ki: Kernel, vi: vec3<f32>, b: u32, d: vec3<f32>) -> f32 {
    let r = length(d);
    let k = wall_kernel(ki);
    let diameter = 2.0 * kernel_radius(k);
    let w = min(kernel_w(k, r), kernel_w(k, diameter));
    let rho0 = fluid_rest_density(pos[i].w);
    let m = fluid_mass(i);
    let psi = rho0 * bpos[b].w;
    let rho_ib = rho[i] + rho0;
    var omega = (m + psi) / m / rho_ib * w;
    if (jeske.linearised != 0u) {
        let g = select(vec3<f32>(0.0), kernel_grad(k, d, r), r > diameter);
        let vb = boundary_velocity(b);
        let dt = params.dt;
        omega = (m + psi) / m / rho_ib * (w + dt * dot(g, vi - vb) - dt * w * rate[i] / rho_ib);
    }
    return adhesion[b] * calibration(k) * max(omega, 0.0);
}

@compute @workgroup_size(WG_SIZE)
fn scale_of_temperature(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_fluid) {
        return;
    }
    let at = table_row(enthalpy[i], tags[i]);
    let gamma = row_value(at, surface_tension_rows[at.lo], surface_tension_rows[at.lo + 1u]);
    scale[i] = gamma / jeske.gamma_ref;
}

@compute @workgroup_size(WG_SIZE)
fn density_rate(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_fluid) {
        return;
    }
    let ki = fluid_kernel(pos[i].w);
    let xi = pos[i].xyz;
    let vi = vel[i].xyz;
    var sum = 0.0;
    var n = fluid_neighbours(i);
    while (next_fluid(&n)) {
        let d = separation(xi, pos[n.j].xyz);
        // 0 for the padding j = i (d = 0)
        sum += fluid_mass(n.j) * dot(vi - vel[n.j].xyz, pair_grad(ki, pos[n.j].w, d, length(d)));
    }
    rate[i] = sum;
}

@compute @workgroup_size(WG_SIZE)
fn apply(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (solver_done() || i >= params.n_fluid) {
        return;
    }
    let ki = fluid_kernel(pos[i].w);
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
    // the walls' term last: it adds exactly 0 without adhesion
    let dt2 = params.dt * params.dt;
    var own = pi;
    if (jeske.joint != 0u) {
        own = ap[i].xyz;
    }
    ap[i] = vec4<f32>(own + dt2 * jeske.sigma * sum + dt2 * wall_sum[i] * pi, 0.0);
}

@compute @workgroup_size(WG_SIZE)
fn rhs(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_fluid) {
        return;
    }
    let ki = fluid_kernel(pos[i].w);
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
    var wall_pull = vec3<f32>(0.0);
    var wall_total = 0.0;
    if (jeske.adhesion != 0u) {
        var m = wall_neighbours(i);
        while (next_wall(&m)) {
            let d = separation(xi, bpos[m.b].xyz);
            let w = wall_weight(i, ki, vi, m.b, d);
            wall_pull += w * (d + dt * (vi - boundary_velocity(m.b)));
            wall_total += w;
        }
    }
    // the walls' terms last: they add exactly 0 without adhesion
    b[i] = vec4<f32>(-dt * jeske.sigma * pull - dt * wall_pull, 0.0);
    wall_sum[i] = wall_total;
    diagonal[i] = 1.0 + dt * dt * jeske.sigma * total + dt * dt * wall_total;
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
