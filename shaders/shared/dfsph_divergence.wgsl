//! include fluid_neighbours particles
// D_i = V_i sum_j (v_i - v_j) . grad W_ij + gamma sum_b V_b (v_i - v_b) . grad W_ib (Bender &
// Koschier 2017, eq. 9, divided by rho0), with gb.xyz = gamma sum_b V_b grad W_ib and gb.w =
// gamma sum_b V_b v_b . grad W_ib from dfsph_factor (gamma = pressure.boundary_volume_scale;
// w = 0 where the boundary is at rest).
// Positive means compression. Needs globals: params, pos, vel and the neighbour lists
// (shared/neighbours.wgsl).
fn velocity_divergence(i: u32, gb: vec4<f32>) -> f32 {
    let ki = fluid_kernel(i);
    let xi = pos[i].xyz;
    let vi = vel[i].xyz;
    var fluid = 0.0;
    var n = fluid_neighbours(i);
    while (next_fluid(&n)) {
        let x = separation(xi, pos[n.j].xyz);
        fluid += dot(vi - vel[n.j].xyz, pair_grad(ki, n.j, x, length(x)));
    }
    // the one rest volume factored out of the sum (with per-particle volumes it moves inside)
    return fluid_volume(i) * fluid + dot(vi, gb.xyz) - gb.w;
}
