// Pressure acceleration of DFSPH in kappa form (Bender & Koschier 2017, eq. 10 with
// kappa = p / rho^2 in units of rho0), boundary mirrored with the particle's own kappa
// (Akinci et al. 2012):
// a_i = -sum_j V_j (kappa_i + kappa_j) grad W_ij - [|kappa_i| > 1e-5] kappa_i gb_i
// with the boundary sum gb_i = gamma sum_b V_b grad W_ib of this step from dfsph_factor
// (boundary_grad; gamma = pressure.boundary_volume_scale).
// Needs globals: params, pos_kappa (x_i, kappa_i of the solver running: one vec4 load per
// neighbour instead of two; written by the solver's initialisation and its Jacobi passes),
// boundary_grad, nbrs (array<vec4<u32>>, four neighbours at a time; shared/neighbours.wgsl),
// nbr_count.
fn pressure_pair(kr: Kernel, xi: vec3<f32>, ki: f32, j: u32) -> vec3<f32> {
    let pj = pos_kappa[j];
    let x = xi - pj.xyz;
    return (ki + pj.w) * kernel_grad(kr, x, length(x));
}

fn pressure_accel(i: u32) -> vec3<f32> {
    let kr = kernel_for(params.h, params.dim);
    let pi = pos_kappa[i];
    let xi = pi.xyz;
    let ki = pi.w;
    let packed = nbr_count[i];
    var a = vec3<f32>(0.0);
    for (var g = 0u; g < nbr_fluid_groups(packed); g++) {
        let q = nbrs[nbr_fluid_group(i, g)];
        a -= pressure_pair(kr, xi, ki, q.x);
        a -= pressure_pair(kr, xi, ki, q.y);
        a -= pressure_pair(kr, xi, ki, q.z);
        a -= pressure_pair(kr, xi, ki, q.w);
    }
    a *= params.volume;
    if (abs(ki) > 1.0e-5) {
        a -= ki * boundary_grad[i].xyz;
    }
    return a;
}
