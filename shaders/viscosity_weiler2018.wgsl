//! include fluid_neighbours wall_neighbours particles grid linear boundary_velocity
// Implicit viscosity: Weiler, Koschier, Brand, Bender, "A Physically Consistent Implicit
// Viscosity Solver for SPH Fluids", Computer Graphics Forum 37(2), 2018, doi 10.1111/cgf.13349,
// the Laplacian of its Eq. 8 (Monaghan's form with the 2(d+2) factor), integrated by backward
// Euler and solved for the velocity change dv of the step (src/sim/viscosity/weiler2018.rs);
// or, by `operator = "morris1997"`, the Laplacian of Morris, Fox & Zhu 1997 (J. Comput. Phys.
// 136: 2 sum_j mu_ij (m_j/rho_j) (x_ij . grad W_ij) / (|x_ij|^2 + 0.01 h^2) u_ij, the
// walls' term likewise with u_i) in the same solve:
//   (A u)_i = u_i - dt/rho_i (L u)_i,
//   (L u)_i = 2(d+2) [ sum_j mu_ij (m_j/rho_j) (u_ij . x_ij) / (|x_ij|^2 + 0.01 h^2) grad W_ij
//                    + w sum_b mu_i (rho0 V_b / rho_i) (u_i . x_ib) / (|x_ib|^2 + 0.01 h^2) grad W_ib ]
//   A dv = b = v - A v = dt/rho_i (L v)_i,   then a_i += dv_i / dt,
// with volume contraction every pair takes its kernel of the mean radius h_ij (a wall pair of
// (h_i + h) / 2) and 0.01 h_ij^2, and rho0 is the particle's own rho0_i;
// with mu_ij = (mu_i + mu_j) / 2 (mu_i: the fluid's one weiler.mu, or nu_i rho0_i per particle
// from the tables, viscosity.nu), w = 1 for
// no-slip walls (the boundary term of SPlisHSPlasH's Viscosity_Weiler2018 with mu_b = mu_i), 0
// for slip. A is symmetric positive definite for one particle mass (each pair block is a
// multiple of x_ij x_ij^T, grad W_ij pointing along x_ij), solved by conjugate gradients
// (linear_cg.wgsl) with these passes:
// `apply`:        ap = A p (the operator; the setup runs it once on p = v)
// `mirror`:       per boundary particle v~_b = sum_j v_j W_bj / sum_j W_bj over the fluid around
//                 it, for no-slip walls (Adami, Hu & Adams 2012, J. Comput. Phys. 231,
//                 "A generalized wall boundary condition for SPH"): in the walls' term a wall
//                 particle moves at u_b = 2 v_b - v~_b (v_b its own velocity, 0 at rest), so the
//                 velocity at the wall's surface is the wall's; taken at this step's start
//                 (lagged). Walls `at_rest` take u_b = v_b.
// `rhs`:          b = p - ap with p = v, minus the walls' known part dt/rho_i c sum_b w_ib
//                 term(u_b), c the Laplacian's factor (none for walls at rest that do not move)
// `block`:        the inverse of each particle's 3x3 diagonal block of A (the block-Jacobi
//                 preconditioner; in 2D its z row and column meet no residual)
// `precondition`: z = P_i^-1 r
// `accelerate`:   a_i += x_i / dt (x: the solution dv, or b for the explicit form of the same
//                 Laplacian, a_i += (L v)_i / rho_i)
// `apply` and `precondition` do nothing once the solve is done. With weiler.joint = 1 the
// surface tension (surface_tension_jeske2023.wgsl) joins the solve: its `apply` adds its
// part of A p after this one's, `rhs` adds its b and `block` its diagonal less one. Keep in
// step with src/cpu/weiler2018.rs.
@group(0) @binding(0) var<uniform> params: SimParams;
@group(0) @binding(1) var<storage, read> pos: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> rho: array<f32>;
@group(0) @binding(4) var<storage, read> nbr_groups: array<vec4<u32>>;
@group(0) @binding(5) var<storage, read> nbr_count: array<u32>;
@group(0) @binding(6) var<storage, read_write> accel: array<vec4<f32>>;
// xyz: boundary particle position, w: its volume V_b (m^3)
@group(0) @binding(7) var<storage, read> bpos: array<vec4<f32>>;
// per particle: nu = mu / rho0 (m^2/s)
@group(0) @binding(8) var<storage, read> nu: array<f32>;
@group(0) @binding(9) var<storage, read> p: array<vec4<f32>>;
@group(0) @binding(10) var<storage, read_write> ap: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read> r: array<vec4<f32>>;
@group(0) @binding(12) var<storage, read_write> z: array<vec4<f32>>;
@group(0) @binding(13) var<storage, read_write> preconditioner: array<mat3x3<f32>>;
@group(0) @binding(14) var<storage, read> nbr_slots: array<u32>;
@group(0) @binding(15) var<storage, read_write> b: array<vec4<f32>>;
@group(0) @binding(16) var<storage, read> x: array<vec4<f32>>;
// Keep in sync with src/sim/viscosity/weiler2018.rs.
struct WeilerParams {
    // 1: the walls' term (boundary viscosity mu_i), 0: slip walls
    walls: f32,
    // 0: Weiler 2018's operator, 1: Morris, Fox & Zhu 1997's
    morris: u32,
    // 1: no-slip walls whose particles move at -v~_b (`mirror`), 0: at rest
    mirror: u32,
    // 1: the surface tension's b and diagonal join the system (joint_b, joint_diagonal)
    joint: u32,
    // the fluid's one dynamic viscosity (Pa s); 0: each particle's, nu_i rho0_i
    mu: f32,
    _pad0: f32,
    _pad1: f32,
    _pad2: f32,
}
@group(0) @binding(17) var<uniform> weiler: WeilerParams;
@group(0) @binding(18) var<storage, read> control: SolverControl;
@group(0) @binding(2) var<storage, read> vel: array<vec4<f32>>;
// the fluid grid's cells (this step's sort)
@group(0) @binding(19) var<storage, read> cell_start: array<u32>;
// per boundary particle: v~_b, the Shepard mean of the fluid velocities around it (m/s)
@group(0) @binding(20) var<storage, read_write> wall_mean: array<vec4<f32>>;
// the boundary particles' velocities v_b (m/s), read only where params.moving_boundary is 1
@group(0) @binding(21) var<storage, read> bvel: array<vec4<f32>>;
// the joining surface tension's b and A's diagonal (read where weiler.joint is 1)
@group(0) @binding(22) var<storage, read> joint_b: array<vec4<f32>>;
@group(0) @binding(23) var<storage, read> joint_diagonal: array<f32>;

// mu_j: one for the fluid, or nu_j rho0_j from the tables (nu_j = mu(T_j) / rho0_j).
fn mu(j: u32) -> f32 {
    if (weiler.mu > 0.0) {
        return weiler.mu;
    }
    return nu[j] * fluid_rest_density(pos[j].w);
}

// 0.01 h^2 of a pair's kernel k, in the denominator |d|^2 + eta.
fn eta_of(k: Kernel) -> f32 {
    return 0.01 * k.h * k.h;
}

// One pair's term of L u without its weight: (u . d) grad W (Weiler 2018, a central force),
// or (d . grad W) u (Morris 1997).
fn pair_term(u: vec3<f32>, d: vec3<f32>, grad: vec3<f32>) -> vec3<f32> {
    if (weiler.morris != 0u) {
        return dot(d, grad) * u;
    }
    return dot(u, d) * grad;
}

// The same term's part on u_i, as a matrix: grad d^T, or (d . grad) I.
fn pair_block(d: vec3<f32>, grad: vec3<f32>) -> mat3x3<f32> {
    if (weiler.morris != 0u) {
        let s = dot(d, grad);
        return mat3x3<f32>(vec3<f32>(s, 0.0, 0.0), vec3<f32>(0.0, s, 0.0), vec3<f32>(0.0, 0.0, s));
    }
    return mat3x3<f32>(grad * d.x, grad * d.y, grad * d.z);
}

// A fluid pair's weight mu_ij (m_j/rho_j) / (|d|^2 + eta), mu_i of particle i.
fn fluid_weight(mu_i: f32, j: u32, r2: f32, eta: f32) -> f32 {
    return 0.5 * (mu_i + mu(j)) * fluid_mass(j) / (rho[j] * (r2 + eta));
}

// A wall pair's: w mu_i (rho0_i V_b / rho_i) / (|d|^2 + eta), w = weiler.walls.
fn wall_weight(i: u32, volume: f32, r2: f32, eta: f32) -> f32 {
    return weiler.walls * mu(i) * fluid_rest_density(pos[i].w) * volume / (rho[i] * (r2 + eta));
}

// Particle i (kernel ki at xi) and wall particle b: the separation, the kernel gradient and
// the pair's weight, as `apply`, `rhs` and `block` use them.
struct WallPair {
    d: vec3<f32>,
    grad: vec3<f32>,
    w: f32,
}

fn wall_pair(i: u32, ki: Kernel, xi: vec3<f32>, b: u32) -> WallPair {
    let bp = bpos[b];
    let d = separation(xi, bp.xyz);
    let r2 = dot(d, d);
    let eta = eta_of(wall_kernel(ki));
    return WallPair(d, wall_grad(ki, b, d, sqrt(r2)), wall_weight(i, bp.w, r2, eta));
}

// The velocity u_b that wall particle b takes in the walls' term: 2 v_b - v~_b for mirrored
// no-slip walls, v_b for walls at rest (v_b = 0 where no boundary body moves).
fn wall_velocity(b: u32) -> vec3<f32> {
    let v = boundary_velocity(b);
    if (weiler.mirror != 0u) {
        return 2.0 * v - wall_mean[b].xyz;
    }
    return v;
}

// 2(d+2) for Weiler 2018's operator, 2 for Morris 1997's.
fn laplacian_factor() -> f32 {
    return select(2.0 * f32(params.dim + 2u), 2.0, weiler.morris != 0u);
}

// (A p)_i.
fn a_times_p(i: u32) -> vec3<f32> {
    let ki = fluid_kernel(pos[i].w);
    let xi = pos[i].xyz;
    let pi = p[i].xyz;
    let mu_i = mu(i);
    var sum = vec3<f32>(0.0);
    var n = fluid_neighbours(i);
    while (next_fluid(&n)) {
        let j = n.j;
        let d = separation(xi, pos[j].xyz);
        let r2 = dot(d, d);
        let kij = pair_kernel(ki, pos[j].w);
        // 0 for the padding j = i (d = 0)
        let grad = kernel_grad(kij, d, sqrt(r2));
        sum += fluid_weight(mu_i, j, r2, eta_of(kij)) * pair_term(pi - p[j].xyz, d, grad);
    }
    let rho_i = rho[i];
    if (weiler.walls != 0.0) {
        var m = wall_neighbours(i);
        while (next_wall(&m)) {
            let q = wall_pair(i, ki, xi, m.b);
            sum += q.w * pair_term(pi, q.d, q.grad);
        }
    }
    let c = laplacian_factor() * params.dt / rho_i;
    return pi - c * sum;
}

@compute @workgroup_size(WG_SIZE)
fn apply(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (solver_done() || i >= params.n_fluid) {
        return;
    }
    ap[i] = vec4<f32>(a_times_p(i), 0.0);
}

// The inverse of a symmetric positive definite 3x3 block by its adjugate (the identity where
// the determinant vanishes, which an SPD block never has).
fn inverse(m: mat3x3<f32>) -> mat3x3<f32> {
    let c0 = cross(m[1], m[2]);
    let c1 = cross(m[2], m[0]);
    let c2 = cross(m[0], m[1]);
    let det = dot(m[0], c0);
    if (!(abs(det) > 1.0e-30)) {
        return mat3x3<f32>(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(0.0, 0.0, 1.0));
    }
    return transpose(mat3x3<f32>(c0, c1, c2)) * (1.0 / det);
}

@compute @workgroup_size(WG_SIZE)
fn rhs(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_fluid) {
        return;
    }
    var change = p[i].xyz - ap[i].xyz;
    if (weiler.walls != 0.0 && (weiler.mirror != 0u || params.moving_boundary != 0u)) {
        let ki = fluid_kernel(pos[i].w);
        let xi = pos[i].xyz;
        var sum = vec3<f32>(0.0);
        var m = wall_neighbours(i);
        while (next_wall(&m)) {
            let q = wall_pair(i, ki, xi, m.b);
            sum += q.w * pair_term(wall_velocity(m.b), q.d, q.grad);
        }
        change -= laplacian_factor() * params.dt / rho[i] * sum;
    }
    if (weiler.joint != 0u) {
        change += joint_b[i].xyz;
    }
    b[i] = vec4<f32>(change, 0.0);
}

@compute @workgroup_size(WG_SIZE)
fn mirror(@builtin(global_invocation_id) gid: vec3<u32>) {
    let b = gid.x;
    if (b >= params.n_boundary) {
        return;
    }
    let xb = bpos[b].xyz;
    let h2 = support_radius_max() * support_radius_max();
    var sum = vec3<f32>(0.0);
    var weight = 0.0;
    var rows = cell_rows(xb);
    while (next_row(&rows)) {
        // loop bounds loaded once (a load in the condition runs every iteration)
        let end = cell_start[rows.end];
        for (var j = cell_start[rows.first]; j < end; j++) {
            let d = separation(xb, pos[j].xyz);
            let r2 = dot(d, d);
            if (r2 < h2) {
                let w = wall_w(fluid_kernel(pos[j].w), b, sqrt(r2));
                sum += w * vel[j].xyz;
                weight += w;
            }
        }
    }
    wall_mean[b] = vec4<f32>(select(vec3<f32>(0.0), sum / weight, weight > 0.0), 0.0);
}

@compute @workgroup_size(WG_SIZE)
fn block(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_fluid) {
        return;
    }
    let ki = fluid_kernel(pos[i].w);
    let xi = pos[i].xyz;
    let mu_i = mu(i);
    var sum = mat3x3<f32>(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    var n = fluid_neighbours(i);
    while (next_fluid(&n)) {
        let j = n.j;
        let d = separation(xi, pos[j].xyz);
        let r2 = dot(d, d);
        let kij = pair_kernel(ki, pos[j].w);
        let grad = kernel_grad(kij, d, sqrt(r2));
        sum += fluid_weight(mu_i, j, r2, eta_of(kij)) * pair_block(d, grad);
    }
    let rho_i = rho[i];
    if (weiler.walls != 0.0) {
        var m = wall_neighbours(i);
        while (next_wall(&m)) {
            let q = wall_pair(i, ki, xi, m.b);
            sum += q.w * pair_block(q.d, q.grad);
        }
    }
    let c = laplacian_factor() * params.dt / rho_i;
    var diagonal = 1.0;
    if (weiler.joint != 0u) {
        diagonal = joint_diagonal[i];
    }
    let one = mat3x3<f32>(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(0.0, 0.0, 1.0));
    preconditioner[i] = inverse(diagonal * one - c * sum);
}

@compute @workgroup_size(WG_SIZE)
fn precondition(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (solver_done() || i >= params.n_fluid) {
        return;
    }
    z[i] = vec4<f32>(preconditioner[i] * r[i].xyz, 0.0);
}

@compute @workgroup_size(WG_SIZE)
fn accelerate(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_fluid) {
        return;
    }
    accel[i] = vec4<f32>(accel[i].xyz + x[i].xyz / params.dt, 0.0);
}
