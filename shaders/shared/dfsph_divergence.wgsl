// D_i = V_i sum_j (v_i - v_j) . grad W_ij + v_i . sum_b V_b grad W_ib (Bender & Koschier 2017,
// eq. 9, divided by rho0; boundary particles are static, gb = gamma sum_b V_b grad W_ib from
// dfsph_factor, gamma = pressure.boundary_volume_scale).
// Positive means compression. Needs globals: params, pos, vel, nbrs (array<vec4<u32>>, four
// neighbours at a time; shared/neighbours.wgsl), nbr_count.
fn divergence_pair(kr: Kernel, xi: vec3<f32>, vi: vec3<f32>, j: u32) -> f32 {
    let x = xi - pos[j].xyz;
    return dot(vi - vel[j].xyz, kernel_grad(kr, x, length(x)));
}

fn velocity_divergence(i: u32, gb: vec3<f32>) -> f32 {
    let kr = kernel_for(params.h, params.dim);
    let xi = pos[i].xyz;
    let vi = vel[i].xyz;
    let packed = nbr_count[i];
    var fluid = 0.0;
    for (var g = 0u; g < nbr_fluid_groups(packed); g++) {
        let q = nbrs[nbr_fluid_group(i, g)];
        fluid += divergence_pair(kr, xi, vi, q.x);
        fluid += divergence_pair(kr, xi, vi, q.y);
        fluid += divergence_pair(kr, xi, vi, q.z);
        fluid += divergence_pair(kr, xi, vi, q.w);
    }
    return params.volume * fluid + dot(vi, gb);
}
