//! include params kernel neighbours
// Explicit SPH viscosity (Monaghan 2005, "Smoothed particle hydrodynamics", Rep. Prog. Phys. 68,
// doi 10.1088/0034-4885/68/8/R01; the Laplacian that Weiler et al. 2018 make implicit):
// a_i += nu 2(d+2) sum_j (m_j / rho_j) (v_ij . x_ij) / (|x_ij|^2 + 0.01 h^2) grad W_ij
// Stable while nu dt / h^2 stays small; the implicit Weiler 2018 solver is its replacement.
@group(0) @binding(0) var<uniform> params: SimParams;
@group(0) @binding(1) var<storage, read> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> vel: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> rho: array<f32>;
@group(0) @binding(4) var<storage, read> nbrs: array<u32>;
@group(0) @binding(5) var<storage, read> nbr_count: array<u32>;
@group(0) @binding(6) var<storage, read_write> accel: array<vec4<f32>>;

@compute @workgroup_size(WG_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_fluid) {
        return;
    }
    let kr = kernel_for(params.h, params.dim);
    let xi = pos[i].xyz;
    let vi = vel[i].xyz;
    let eta = 0.01 * params.h * params.h;
    let packed = nbr_count[i];
    var lap = vec3<f32>(0.0);
    for (var k = 0u; k < nbr_fluid_count(packed); k++) {
        let j = nbrs[nbr_fluid_slot(i, k)];
        let x = xi - pos[j].xyz;
        let r2 = dot(x, x);
        lap += (dot(vi - vel[j].xyz, x) / (rho[j] * (r2 + eta))) * kernel_grad(kr, x, sqrt(r2));
    }
    let c = 2.0 * f32(params.dim + 2u) * params.viscosity * params.mass;
    accel[i] = vec4<f32>(accel[i].xyz + c * lap, 0.0);
}
