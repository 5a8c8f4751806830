//! include colour_field
// Explicit surface tension and adhesion: Akinci, Akinci, Teschner, "Versatile Surface Tension
// and Adhesion for SPH Fluids", ACM TOG 32(6), 2013, doi 10.1145/2508363.2508395, as
// SPlisHSPlasH 2.16 computes it with the paper's cohesion kernel
// (src/sim/surface_tension/akinci2013.rs), the explicit baseline of the implicit Jeske 2023:
// `normals`: n_i = h sum_j (m_j / rho_j) grad W_ij (fluid only)
// `forces`:  a_i += sum_j K_ij [-gamma m_j C(r) x_ij / r - gamma (n_i - n_j)]
//                   - beta sum_b rho0 V_b A(r) x_ib / r   (akinci.adhesion = 1),
//            K_ij = 2 rho0 / (rho_i + rho_j); the direction terms left out at r^2 <= 1e-9
//            (the padding j = i adds nothing),
// with volume contraction (per-particle support radii): C at the pair's h_ij (A at the wall
// pair's), rho0 the pair's mean rest density, and gamma times (h_ij / h)^(d + 1) in the
// cohesion and the adhesion, (h_ij / h)^(d - 2) in the curvature term (`similarity`),
//   C(r) = 32 / (pi h^9) (h - r)^3 r^3 for h/2 < r <= h,
//          32 / (pi h^9) [2 (h - r)^3 r^3 - h^6 / 64] for 0 < r <= h/2,
//   A(r) = 0.007 / h^3.25 (-4 r^2 / h + 6 r - 2 h)^(1/4) for h/2 < r <= h.
// Keep in step with src/cpu/akinci2013.rs.
@group(0) @binding(0) var<uniform> params: SimParams;
@group(0) @binding(1) var<storage, read> pos: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> rho: array<f32>;
@group(0) @binding(4) var<storage, read> nbr_groups: array<vec4<u32>>;
@group(0) @binding(5) var<storage, read> nbr_count: array<u32>;
@group(0) @binding(6) var<storage, read_write> accel: array<vec4<f32>>;
// per particle: n_i (dimensionless)
@group(0) @binding(7) var<storage, read_write> normal: array<vec4<f32>>;
@group(0) @binding(14) var<storage, read> nbr_slots: array<u32>;
// xyz: boundary particle position, w: its volume V_b (m^3)
@group(0) @binding(19) var<storage, read> bpos: array<vec4<f32>>;
// per boundary particle: beta of its body
@group(0) @binding(21) var<storage, read> adhesion: array<f32>;
// Keep in sync with src/sim/surface_tension/akinci2013.rs.
struct AkinciParams {
    // the model's gamma
    gamma: f32,
    // 1: a wall adheres (the walls' term), 0: none
    adhesion: u32,
    _pad1: f32,
    _pad2: f32,
}
@group(0) @binding(17) var<uniform> akinci: AkinciParams;

// C(r) in q = r / h: 32 / (pi h^3) (1 - q)^3 q^3, and 32 / (pi h^3) [2 (1 - q)^3 q^3 - 1/64]
// inside h/2, so that no power of h leaves f32's range.
fn cohesion_kernel(h: f32, r: f32) -> f32 {
    if (r > h || r <= 0.0) {
        return 0.0;
    }
    let q = r / h;
    let c = 32.0 / (PI * h * h * h);
    let s = (1.0 - q) * (1.0 - q) * (1.0 - q) * q * q * q;
    if (2.0 * q > 1.0) {
        return c * s;
    }
    return c * (2.0 * s - 1.0 / 64.0);
}

// A(r) in q: 0.007 / h^3 (-4 q^2 + 6 q - 2)^(1/4).
fn adhesion_kernel(h: f32, r: f32) -> f32 {
    if (r > h || 2.0 * r <= h) {
        return 0.0;
    }
    let q = r / h;
    return 0.007 / (h * h * h) * pow(max(-4.0 * q * q + 6.0 * q - 2.0, 0.0), 0.25);
}

// The model's factors at a pair of kernel k, x: the cohesion's and the adhesion's
// (h_ij / h)^(d + 1), y: the curvature term's (h_ij / h)^(d - 2): under the geometric rule's
// similarity (mass fixed, rho0 as h^-d) a surface force per mass goes as h^(d - 2), C and A as
// h^-3, the normals not at all, so the model at h_ij acts as at the h gamma was calibrated at.
// Both 1 without volume contraction.
fn similarity(k: Kernel) -> vec2<f32> {
    if (!VARIABLE_SUPPORT) {
        return vec2<f32>(1.0);
    }
    let s = k.h / params.h;
    let curvature = select(1.0, s, params.dim == 3u);
    return vec2<f32>(curvature * s * s * s, curvature);
}

@compute @workgroup_size(WG_SIZE)
fn normals(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_fluid) {
        return;
    }
    let ki = fluid_kernel(pos[i].w);
    normal[i] = vec4<f32>(ki.h * fluid_colour_gradient(i, ki, pos[i].xyz), 0.0);
}

@compute @workgroup_size(WG_SIZE)
fn forces(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_fluid) {
        return;
    }
    let ki = fluid_kernel(pos[i].w);
    let xi = pos[i].xyz;
    let ni = normal[i].xyz;
    let rho0 = fluid_rest_density(pos[i].w);
    var a = vec3<f32>(0.0);
    var n = fluid_neighbours(i);
    while (next_fluid(&n)) {
        let j = n.j;
        let pj = pos[j];
        let d = separation(xi, pj.xyz);
        let r2 = dot(d, d);
        let k = pair_kernel(ki, pj.w);
        let s = similarity(k);
        var f = -akinci.gamma * s.y * (ni - normal[j].xyz);
        if (r2 > 1.0e-9) {
            let r = sqrt(r2);
            f -= akinci.gamma * s.x * fluid_mass(j) * cohesion_kernel(k.h, r) * d / r;
        }
        let rho0_ij = 0.5 * (rho0 + fluid_rest_density(pj.w));
        a += 2.0 * rho0_ij / (rho[i] + rho[j]) * f;
    }
    if (akinci.adhesion != 0u) {
        let k = wall_kernel(ki);
        let s = similarity(k);
        var m = wall_neighbours(i);
        while (next_wall(&m)) {
            let d = separation(xi, bpos[m.b].xyz);
            let r2 = dot(d, d);
            if (r2 > 1.0e-9) {
                let r = sqrt(r2);
                let beta = adhesion[m.b] * s.x;
                a -= beta * rho0 * bpos[m.b].w * adhesion_kernel(k.h, r) * d / r;
            }
        }
    }
    accel[i] = vec4<f32>(accel[i].xyz + a, 0.0);
}
