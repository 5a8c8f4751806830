// The enthalpy table (src/scene/materials.rs EnthalpyTable): rows (T in K, h in J/kg, lambda in
// W/(m K), liquid fraction) with h increasing. A stage that includes this declares
// `enthalpy_table: array<vec4<f32>>` and passes its row count.
// Keep in step with ThermalCount in src/sim/thermal/enthalpy.rs.
struct ThermalCount {
    // table rows
    rows: u32,
    // workgroups of enthalpy_temperature's `temperature` (partials to reduce)
    groups: u32,
    _pad0: u32,
    _pad1: u32,
};

struct TableInterval {
    a: vec4<f32>,
    b: vec4<f32>,
};

// The rows around h by binary search: the last row with h_row <= h and the next one; below
// the first row the first interval, above the last the last.
fn enthalpy_interval(h: f32, rows: u32) -> TableInterval {
    var lo = 0u;
    var hi = rows - 1u;
    while (hi - lo > 1u) {
        let mid = (lo + hi) / 2u;
        if (enthalpy_table[mid].y <= h) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return TableInterval(enthalpy_table[lo], enthalpy_table[hi]);
}
