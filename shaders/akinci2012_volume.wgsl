//! include particles grid
// Boundary particle volume (Akinci et al. 2012, "Versatile rigid-fluid coupling for
// incompressible SPH", ACM TOG 31(4), eq. 4): V_b = 1 / sum_k W(x_b - x_k) over the boundary
// particles k of b's motion group (bpos_in.w: every static body together, each moving body
// alone; b included). psi_b = rho0 V_b. Runs once at setup, on the sorted boundary; writes xyz
// unchanged and w = V_b.
@group(0) @binding(0) var<uniform> params: SimParams;
@group(0) @binding(1) var<storage, read> bpos_in: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> bcell_start: array<u32>;
@group(0) @binding(3) var<storage, read_write> bpos: array<vec4<f32>>;

@compute @workgroup_size(WG_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let b = gid.x;
    if (b >= params.n_boundary) {
        return;
    }
    let kb = boundary_kernel(b);
    let xb = bpos_in[b].xyz;
    let group = bpos_in[b].w;
    var sum = 0.0;
    var rows = cell_rows(xb);
    while (next_row(&rows)) {
        // loop bounds loaded once (a load in the condition runs every iteration)
        let end = bcell_start[rows.end];
        for (var k = bcell_start[rows.first]; k < end; k++) {
            let xk = bpos_in[k];
            if (xk.w == group) {
                sum += boundary_pair_w(kb, k, length(separation(xb, xk.xyz)));
            }
        }
    }
    bpos[b] = vec4<f32>(xb, 1.0 / sum);
}
