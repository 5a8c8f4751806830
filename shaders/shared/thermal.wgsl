// The thermal state per particle, (T in K, lambda in W/(m K), liquid fraction, tag): the tag
// holds bit 0 for a particle of a held (prescribed-temperature) body and its material above
// (src/sim/state.rs thermal_tag), as an exact small integer in f32.
fn tag_held(tag: f32) -> bool {
    return (u32(tag) & 1u) == 1u;
}

fn tag_material(tag: f32) -> u32 {
    return u32(tag) >> 1u;
}

// A wall particle's thermal state is (T in K, lambda in W/(m K), liquid fraction, tag); its tag
// holds bit 0 for a conducting wall (one with a material) and the material above
// (src/sim/state.rs wall_tag). A held wall has tag 0 and its temperature only, an insulated
// one tag 0 and T = -1.
fn wall_conducts(tag: f32) -> bool {
    return (u32(tag) & 1u) == 1u;
}

// An insulated wall takes no part in conduction. Decided by the tag first, so that a
// conducting wall stays one at any temperature.
fn wall_insulated(wall: vec4<f32>) -> bool {
    return !wall_conducts(wall.w) && wall.x <= 0.0;
}
