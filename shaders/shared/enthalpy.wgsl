// The enthalpy tables (src/scene/materials.rs EnthalpyTable), one per material: rows (T in K,
// h in J/kg, lambda in W/(m K), liquid fraction) with h increasing. The buffer begins with one
// header row per material, (index of its first row, its row count, 0, 0), then the rows. A
// stage that includes this declares `enthalpy_table: array<vec4<f32>>`.
// Keep in step with ThermalCount in src/sim/thermal/enthalpy.rs.
struct ThermalCount {
    // workgroups of enthalpy_temperature's `temperature` (partials to reduce)
    groups: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
};

struct TableInterval {
    a: vec4<f32>,
    b: vec4<f32>,
};

// The rows of material m around h by binary search: the last row with h_row <= h and the next
// one; below the first row the first interval, above the last the last.
fn enthalpy_interval(h: f32, m: u32) -> TableInterval {
    let head = enthalpy_table[m];
    var lo = u32(head.x);
    var hi = lo + u32(head.y) - 1u;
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
