//! include params enthalpy thermal thermal_stats
// Temperature, conductivity and liquid fraction from specific enthalpy, by the material's
// enthalpy table (shared/enthalpy.wgsl enthalpy_state). With the per-workgroup statistics of
// the thermal state and their one-workgroup reduction.
@group(0) @binding(0) var<uniform> params: SimParams;
@group(0) @binding(1) var<uniform> tc: ThermalCount;
@group(0) @binding(2) var<storage, read> enthalpy_table: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> enthalpy: array<f32>;
// per particle: its thermal tag (shared/thermal.wgsl)
@group(0) @binding(4) var<storage, read> tags: array<u32>;
@group(0) @binding(5) var<storage, read_write> thermal: array<vec4<f32>>;
// per workgroup: (T min, T max, sum T, sum h), (sum liquid fraction, 0, 0, 0)
@group(0) @binding(6) var<storage, read_write> partials: array<vec4<f32>>;
// the same for all particles
@group(0) @binding(7) var<storage, read_write> totals: array<vec4<f32>, 2>;

@compute @workgroup_size(WG_SIZE)
fn temperature(
    @builtin(global_invocation_id) gid: vec3<u32>,
    @builtin(local_invocation_index) t: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
) {
    let i = gid.x;
    clear_shared(t);
    if (i < params.n_fluid) {
        let h = enthalpy[i];
        let tag = tags[i];
        let s = enthalpy_state(h, tag >> 1u);
        thermal[i] = vec4<f32>(s, f32(tag));
        t_min[t] = s.x;
        t_max[t] = s.x;
        t_sum[t] = s.x;
        h_sum[t] = h;
        f_sum[t] = s.z;
    }
    reduce_shared(t);
    store_partials(t, wid.x);
}

@compute @workgroup_size(WG_SIZE)
fn reduce(@builtin(local_invocation_index) t: u32) {
    clear_shared(t);
    for (var g = t; g < tc.groups; g += WG_SIZE) {
        let a = partials[2u * g];
        t_min[t] = min(t_min[t], a.x);
        t_max[t] = max(t_max[t], a.y);
        t_sum[t] += a.z;
        h_sum[t] += a.w;
        f_sum[t] += partials[2u * g + 1u].x;
    }
    reduce_shared(t);
    if (t == 0u) {
        totals[0] = vec4<f32>(t_min[0], t_max[0], t_sum[0], h_sum[0]);
        totals[1] = vec4<f32>(f_sum[0], 0.0, 0.0, 0.0);
    }
}
