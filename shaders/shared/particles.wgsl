//! include params kernel
// The kernel and material contract of the pair passes: every pass takes a particle's kernel,
// a pair's kernel value and gradient, and a neighbour's mass, volume and rest density from
// these functions, never from `params` itself. Today every particle has the support radius
// params.h and the fluid's one mass and rest density; a per-particle support radius or rest
// density (rho0(T)) changes these functions, not the passes. Keep in sync with
// src/cpu/kernel.rs.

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

// The kernel of fluid particle i.
fn fluid_kernel(i: u32) -> Kernel {
    return kernel_for(params.h, params.dim);
}

// The kernel of boundary particle b.
fn boundary_kernel(b: u32) -> Kernel {
    return kernel_for(params.h, params.dim);
}

// W and grad_i W of the pair (i, j) of fluid particles, ki = fluid_kernel(i), x = x_i - x_j,
// r = |x|.
fn pair_w(ki: Kernel, j: u32, r: f32) -> f32 {
    return kernel_w(ki, r);
}

fn pair_grad(ki: Kernel, j: u32, x: vec3<f32>, r: f32) -> vec3<f32> {
    return kernel_grad(ki, x, r);
}

// The same for a fluid particle of kernel ki and boundary particle b, x = x_i - x_b (from
// the wall's side, x = x_b - x_i: the gradient with respect to x_b).
fn wall_w(ki: Kernel, b: u32, r: f32) -> f32 {
    return kernel_w(ki, r);
}

fn wall_grad(ki: Kernel, b: u32, x: vec3<f32>, r: f32) -> vec3<f32> {
    return kernel_grad(ki, x, r);
}

// The same for boundary particle b (kb = boundary_kernel(b)) and boundary particle c.
fn boundary_pair_w(kb: Kernel, c: u32, r: f32) -> f32 {
    return kernel_w(kb, r);
}

fn boundary_pair_grad(kb: Kernel, c: u32, x: vec3<f32>, r: f32) -> vec3<f32> {
    return kernel_grad(kb, x, r);
}

// Every pair within this distance is in the neighbour lists (m): the grid's cell size.
fn support_radius_max() -> f32 {
    return params.h;
}

// Mass (kg), rest density (kg/m^3) and rest volume m / rho0 (m^3) of fluid particle j.
fn fluid_mass(j: u32) -> f32 {
    return params.mass;
}

fn fluid_rest_density(j: u32) -> f32 {
    return params.rest_density;
}

fn fluid_volume(j: u32) -> f32 {
    return params.volume;
}
