// D_i = V_i sum_j (v_i - v_j) . grad W_ij + sum_b V_b v_i . grad W_ib (Bender & Koschier 2017,
// eq. 9, divided by rho0; boundary particles are static). Positive means compression.
// Needs globals: params, pos, vel, bpos, nbrs, nbr_count.
fn velocity_divergence(i: u32) -> f32 {
    let kr = kernel_for(params.h, params.dim);
    let xi = pos[i].xyz;
    let vi = vel[i].xyz;
    let packed = nbr_count[i];
    var fluid = 0.0;
    for (var k = 0u; k < nbr_fluid_count(packed); k++) {
        let j = nbrs[nbr_fluid_slot(i, k)];
        let x = xi - pos[j].xyz;
        fluid += dot(vi - vel[j].xyz, kernel_grad(kr, x, length(x)));
    }
    var boundary = 0.0;
    for (var k = 0u; k < nbr_boundary_count(packed); k++) {
        let b = bpos[nbrs[nbr_boundary_slot(i, k)]];
        let x = xi - b.xyz;
        boundary += b.w * dot(vi, kernel_grad(kr, x, length(x)));
    }
    return params.volume * fluid + boundary;
}
