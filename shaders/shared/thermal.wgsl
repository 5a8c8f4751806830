// The thermal state per particle, (T in K, lambda in W/(m K), liquid fraction, tag): the tag
// holds bit 0 for a particle of a held (prescribed-temperature) body and its material above
// (src/sim/state.rs thermal_tag), as an exact small integer in f32.
fn tag_held(tag: f32) -> bool {
    return (u32(tag) & 1u) == 1u;
}

fn tag_material(tag: f32) -> u32 {
    return u32(tag) >> 1u;
}

// A wall particle's thermal state is (T in K, lambda in W/(m K), liquid fraction, tag), T <= 0
// for an insulated wall; its tag holds bit 0 for a conducting wall (one with a material) and
// the material above (src/sim/state.rs wall_tag). A held wall has the temperature only.
fn wall_conducts(tag: f32) -> bool {
    return (u32(tag) & 1u) == 1u;
}
