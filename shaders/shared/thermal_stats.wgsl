//! include params
// The thermal statistics' workgroup reduction, shared by enthalpy_temperature.wgsl (the fluid)
// and enthalpy_wall.wgsl (conducting walls): per thread T min, T max, sum T, sum of the heat,
// sum of the liquid fraction, reduced over the workgroup into slot 0, and stored per workgroup
// as two vec4 (T min, T max, sum T, sum heat), (sum liquid fraction, 0, 0, 0) in `partials`
// (declared by the stage).
var<workgroup> t_min: array<f32, WG_SIZE>;
var<workgroup> t_max: array<f32, WG_SIZE>;
var<workgroup> t_sum: array<f32, WG_SIZE>;
var<workgroup> h_sum: array<f32, WG_SIZE>;
var<workgroup> f_sum: array<f32, WG_SIZE>;

fn reduce_shared(t: u32) {
    workgroupBarrier();
    for (var s = WG_SIZE / 2u; s > 0u; s >>= 1u) {
        if (t < s) {
            t_min[t] = min(t_min[t], t_min[t + s]);
            t_max[t] = max(t_max[t], t_max[t + s]);
            t_sum[t] += t_sum[t + s];
            h_sum[t] += h_sum[t + s];
            f_sum[t] += f_sum[t + s];
        }
        workgroupBarrier();
    }
}

// Thread t's slot before it adds its particle.
fn clear_shared(t: u32) {
    t_min[t] = 3.0e38;
    t_max[t] = -3.0e38;
    t_sum[t] = 0.0;
    h_sum[t] = 0.0;
    f_sum[t] = 0.0;
}

// Workgroup g's reduced values into `partials` (thread 0).
fn store_partials(t: u32, g: u32) {
    if (t == 0u) {
        partials[2u * g] = vec4<f32>(t_min[0], t_max[0], t_sum[0], h_sum[0]);
        partials[2u * g + 1u] = vec4<f32>(f_sum[0], 0.0, 0.0, 0.0);
    }
}
