//! include fluid_neighbours particles
// Pressure acceleration of DFSPH in kappa form (Bender & Koschier 2017, eq. 10 with
// kappa = p / rho^2 in units of rho0), boundary mirrored with the particle's own kappa
// (Akinci et al. 2012):
// a_i = -sum_j V_j (kappa_i + kappa_j) grad W_ij - [|kappa_i| > 1e-5] kappa_i gb_i
// with the boundary sum gb_i = gamma sum_b V_b grad W_ib of this step from dfsph_factor
// (boundary_grad; gamma = pressure.boundary_volume_scale).
// Needs globals: params, pos_kappa (x_i, kappa_i of the solver running: one vec4 load per
// neighbour instead of two; written by the solver's initialisation and its Jacobi passes),
// boundary_grad and the neighbour lists (shared/neighbours.wgsl).
fn pressure_accel(i: u32) -> vec3<f32> {
    let kr = fluid_kernel(i);
    let pi = pos_kappa[i];
    let xi = pi.xyz;
    let ki = pi.w;
    var a = vec3<f32>(0.0);
    var n = fluid_neighbours(i);
    while (next_fluid(&n)) {
        let pj = pos_kappa[n.j];
        let x = separation(xi, pj.xyz);
        a -= (ki + pj.w) * pair_grad(kr, n.j, x, length(x));
    }
    // the one rest volume factored out of the sum (with per-particle volumes it moves inside)
    a *= fluid_volume(i);
    if (abs(ki) > 1.0e-5) {
        a -= ki * boundary_grad[i].xyz;
    }
    return a;
}
