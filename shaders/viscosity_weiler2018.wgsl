//! include fluid_neighbours wall_neighbours particles linear
// Implicit viscosity: Weiler, Koschier, Brand, Bender, "A Physically Consistent Implicit
// Viscosity Solver for SPH Fluids", Computer Graphics Forum 37(2), 2018, doi 10.1111/cgf.13349,
// the Laplacian of its Eq. 8 (Monaghan's form with the 2(d+2) factor), integrated by backward
// Euler and solved for the velocity change dv of the step (src/sim/viscosity/weiler2018.rs):
//   (A u)_i = u_i - dt/rho_i (L u)_i,
//   (L u)_i = 2(d+2) [ sum_j mu_ij (m_j/rho_j) (u_ij . x_ij) / (|x_ij|^2 + 0.01 h^2) grad W_ij
//                    + w sum_b mu_i (rho0 V_b / rho_i) (u_i . x_ib) / (|x_ib|^2 + 0.01 h^2) grad W_ib ]
//   A dv = b = v - A v = dt/rho_i (L v)_i,   then a_i += dv_i / dt,
// with mu_ij = (mu_i + mu_j) / 2 (mu_i = nu_i rho0 per particle, viscosity.nu), w = 1 for
// no-slip walls (the boundary term of SPlisHSPlasH's Viscosity_Weiler2018 with mu_b = mu_i), 0
// for slip. A is symmetric positive definite for one particle mass (each pair block is a
// multiple of x_ij x_ij^T, grad W_ij pointing along x_ij), solved by conjugate gradients
// (linear_cg.wgsl) with these passes:
// `apply`:        ap = A p (the operator; the setup runs it once on p = v)
// `rhs`:          b = p - ap with p = v
// `block`:        the inverse of each particle's 3x3 diagonal block of A (the block-Jacobi
//                 preconditioner; 2D leaves the z row and column at 1)
// `precondition`: z = P_i^-1 r
// `accelerate`:   a_i += x_i / dt (x: the solution dv, or b for the explicit form of the same
//                 Laplacian, a_i += (L v)_i / rho_i)
// `apply` and `precondition` do nothing once the solve is done. Keep in step with
// src/cpu/weiler2018.rs.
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
    // 1: no-slip walls (boundary viscosity mu_i), 0: slip
    walls: f32,
    _pad0: f32,
    _pad1: f32,
    _pad2: f32,
}
@group(0) @binding(17) var<uniform> weiler: WeilerParams;
@group(0) @binding(18) var<storage, read> control: SolverControl;

fn mu(j: u32) -> f32 {
    return nu[j] * fluid_rest_density(j);
}

// (A p)_i.
fn a_times_p(i: u32) -> vec3<f32> {
    let ki = fluid_kernel(i);
    let xi = pos[i].xyz;
    let pi = p[i].xyz;
    let mu_i = mu(i);
    let eta = 0.01 * ki.h * ki.h;
    var sum = vec3<f32>(0.0);
    var n = fluid_neighbours(i);
    while (next_fluid(&n)) {
        let j = n.j;
        let d = xi - pos[j].xyz;
        let r2 = dot(d, d);
        let w = 0.5 * (mu_i + mu(j)) * fluid_mass(j) / (rho[j] * (r2 + eta));
        // 0 for the padding j = i (d = 0)
        sum += (w * dot(pi - p[j].xyz, d)) * pair_grad(ki, j, d, sqrt(r2));
    }
    let rho_i = rho[i];
    if (weiler.walls != 0.0) {
        let wall = mu_i * fluid_rest_density(i) / rho_i;
        var m = wall_neighbours(i);
        while (next_wall(&m)) {
            let bp = bpos[m.b];
            let d = xi - bp.xyz;
            let r2 = dot(d, d);
            sum += (wall * bp.w * dot(pi, d) / (r2 + eta)) * wall_grad(ki, m.b, d, sqrt(r2));
        }
    }
    let c = 2.0 * f32(params.dim + 2u) * params.dt / rho_i;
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
    b[i] = vec4<f32>(p[i].xyz - ap[i].xyz, 0.0);
}

@compute @workgroup_size(WG_SIZE)
fn block(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_fluid) {
        return;
    }
    let ki = fluid_kernel(i);
    let xi = pos[i].xyz;
    let mu_i = mu(i);
    let eta = 0.01 * ki.h * ki.h;
    var sum = mat3x3<f32>(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    var n = fluid_neighbours(i);
    while (next_fluid(&n)) {
        let j = n.j;
        let d = xi - pos[j].xyz;
        let r2 = dot(d, d);
        let w = 0.5 * (mu_i + mu(j)) * fluid_mass(j) / (rho[j] * (r2 + eta));
        let g = w * pair_grad(ki, j, d, sqrt(r2));
        // g d^T, column k = g d_k
        sum += mat3x3<f32>(g * d.x, g * d.y, g * d.z);
    }
    let rho_i = rho[i];
    if (weiler.walls != 0.0) {
        let wall = mu_i * fluid_rest_density(i) / rho_i;
        var m = wall_neighbours(i);
        while (next_wall(&m)) {
            let bp = bpos[m.b];
            let d = xi - bp.xyz;
            let r2 = dot(d, d);
            let g = (wall * bp.w / (r2 + eta)) * wall_grad(ki, m.b, d, sqrt(r2));
            sum += mat3x3<f32>(g * d.x, g * d.y, g * d.z);
        }
    }
    let c = 2.0 * f32(params.dim + 2u) * params.dt / rho_i;
    let one = mat3x3<f32>(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(0.0, 0.0, 1.0));
    preconditioner[i] = inverse(one - c * sum);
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
