//! include params kernel
// The kernel and material contract of the pair passes: every pass takes a particle's kernel,
// a pair's kernel value and gradient, and a neighbour's mass, volume and rest density from
// these functions, never from `params` itself. Keep in sync with src/cpu/kernel.rs and
// src/cpu/volume_contraction.rs.

// x_a - x_b between two particles: across the faces of a periodic axis (params.period) the
// nearest image's.
fn separation(a: vec3<f32>, b: vec3<f32>) -> vec3<f32> {
    let d = a - b;
    if (params.periodic == 0u) {
        return d;
    }
    let p = params.period.xyz;
    return select(d, d - p * round(d / p), p > vec3<f32>(0.0));
}

// x back into the domain along its periodic axes (a particle that left through a periodic
// face comes in through the opposite one).
fn wrap_periodic(x: vec3<f32>) -> vec3<f32> {
    let period = params.period.xyz;
    let lo = params.domain_min.xyz;
    return select(x, x - period * floor((x - lo) / period), period > vec3<f32>(0.0));
}

// Support radii. Without volume contraction every particle has params.h and the arguments hi,
// hj below are not read. With it (VARIABLE_SUPPORT, which src/gpu/shaders.rs sets to true for
// such a scene's pipelines: a constant, so the constant-h path compiles without the
// branches), fluid particle i's support
// radius h_i is its pos.w (written by the volume contraction stage from its rest density,
// src/sim/volume_contraction/geometric.rs, or from the particle distribution,
// distribution.rs), and a pair of fluid particles takes the kernel of the mean
// radius h_ij = (h_i + h_j) / 2: W_ij = W_ji and grad_i W_ij = -grad_j W_ji, so pair forces
// and heat fluxes stay pairwise conservative. A fluid particle and a boundary particle take the
// mean of h_i and the boundary's h (wall_kernel); boundary pairs keep params.h.
const VARIABLE_SUPPORT: bool = false;

// The kernel of fluid particle i, hi = pos[i].w.
fn fluid_kernel(hi: f32) -> Kernel {
    if (!VARIABLE_SUPPORT) {
        return kernel_for(params.h, params.dim);
    }
    return kernel_for(hi, params.dim);
}

// The kernel of boundary particle b.
fn boundary_kernel(b: u32) -> Kernel {
    return kernel_for(params.h, params.dim);
}

// The kernel of the pair (i, j) of fluid particles, ki = fluid_kernel(h_i), hj = pos[j].w.
fn pair_kernel(ki: Kernel, hj: f32) -> Kernel {
    if (!VARIABLE_SUPPORT) {
        return ki;
    }
    return kernel_for(0.5 * (ki.h + hj), params.dim);
}

// W and grad_i W of the pair (i, j) of fluid particles, ki = fluid_kernel(h_i), hj = pos[j].w,
// x = x_i - x_j, r = |x|.
fn pair_w(ki: Kernel, hj: f32, r: f32) -> f32 {
    return kernel_w(pair_kernel(ki, hj), r);
}

fn pair_grad(ki: Kernel, hj: f32, x: vec3<f32>, r: f32) -> vec3<f32> {
    return kernel_grad(pair_kernel(ki, hj), x, r);
}

// The kernel of a fluid particle of kernel ki and a boundary particle: the mean radius's, the
// wall particle taking the radius h of the spacing it is sampled at, as a fluid pair does.
fn wall_kernel(ki: Kernel) -> Kernel {
    if (!VARIABLE_SUPPORT) {
        return ki;
    }
    return kernel_for(0.5 * (ki.h + params.h), params.dim);
}

// The same for a fluid particle of kernel ki and boundary particle b, x = x_i - x_b (from
// the wall's side, x = x_b - x_i: the gradient with respect to x_b).
fn wall_w(ki: Kernel, b: u32, r: f32) -> f32 {
    return kernel_w(wall_kernel(ki), r);
}

fn wall_grad(ki: Kernel, b: u32, x: vec3<f32>, r: f32) -> vec3<f32> {
    return kernel_grad(wall_kernel(ki), x, r);
}

// The same for boundary particle b (kb = boundary_kernel(b)) and boundary particle c.
fn boundary_pair_w(kb: Kernel, c: u32, r: f32) -> f32 {
    return kernel_w(kb, r);
}

fn boundary_pair_grad(kb: Kernel, c: u32, x: vec3<f32>, r: f32) -> vec3<f32> {
    return kernel_grad(kb, x, r);
}

// The particle radius (m) that goes with kernel k: params.radius at params.h, in proportion
// to it otherwise (the geometric rule keeps h / R, so a pair's R_ij is (R_i + R_j) / 2; the
// distribution baselines do not keep it, and refuse the surface tension that takes it).
fn kernel_radius(k: Kernel) -> f32 {
    if (!VARIABLE_SUPPORT) {
        return params.radius;
    }
    return params.radius * k.h / params.h;
}

// Every pair within this distance is in the neighbour lists (m): the grid's cell size.
fn support_radius_max() -> f32 {
    return params.support_max;
}

// The reach of the pair (i, j) of fluid particles in the neighbour lists (m): h_ij.
fn pair_reach(hi: f32, hj: f32) -> f32 {
    if (!VARIABLE_SUPPORT) {
        return params.h;
    }
    return 0.5 * (hi + hj);
}

// The reach of fluid particle i (hi = pos[i].w) towards the boundary particles (m).
fn wall_reach(hi: f32) -> f32 {
    if (!VARIABLE_SUPPORT) {
        return params.h;
    }
    return 0.5 * (hi + params.h);
}

// Mass (kg) of fluid particle j: one mass for every fluid particle.
fn fluid_mass(j: u32) -> f32 {
    return params.mass;
}

// rho0_i / rho0_ref of fluid particle i (hi = pos[i].w), rho0_ref = params.rest_density, the
// rest density the particle mass was sampled at: 1 without volume contraction; with it
// (h_i = h (rho0_ref / rho0_i)^(1/d), the seed's geometric rule) (h / h_i)^d; where the radius
// follows the particle distribution instead (the baselines of
// src/sim/volume_contraction/distribution.rs), every particle's params.rest_scale.
fn rest_ratio(hi: f32) -> f32 {
    if (!VARIABLE_SUPPORT) {
        return 1.0;
    }
    if (params.rest_scale > 0.0) {
        return params.rest_scale;
    }
    let s = params.h / hi;
    return select(s * s, s * s * s, params.dim == 3u);
}

// x^(1/d), d = params.dim.
fn dim_root(x: f32) -> f32 {
    return select(sqrt(x), pow(x, 1.0 / 3.0), params.dim == 3u);
}

// The seed's geometric support radius of a particle of density rho (kg/m^3), h (rho0_ref /
// rho)^(1/d), the inverse of rest_ratio (src/cpu/volume_contraction.rs geometric_support).
fn geometric_support(rho: f32) -> f32 {
    return params.h * dim_root(params.rest_density / rho);
}

// m / rho0_ref (m^3): the volume the pressure force weighs kappa with.
fn reference_volume() -> f32 {
    return params.volume;
}

// Rest density rho0_i (kg/m^3) and rest volume m / rho0_i (m^3) of fluid particle i.
fn fluid_rest_density(hi: f32) -> f32 {
    if (!VARIABLE_SUPPORT) {
        return params.rest_density;
    }
    return params.rest_density * rest_ratio(hi);
}

fn fluid_volume(hi: f32) -> f32 {
    if (!VARIABLE_SUPPORT) {
        return params.volume;
    }
    return params.volume / rest_ratio(hi);
}
