// The thermal statistics' workgroup reduction, shared by enthalpy_temperature.wgsl (the fluid)
// and enthalpy_wall.wgsl (conducting walls): per thread T min, T max, sum T, sum of the heat,
// sum of the liquid fraction, reduced over the workgroup into slot 0.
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
