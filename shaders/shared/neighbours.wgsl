//! include params
// The neighbour lists, built once per step by grid_neighbours.wgsl (src/sim/grid.rs), and the
// loops over them. Row i has params.nbr_cap slots (a multiple of 4): fluid neighbours from the
// front, padded with i itself to a multiple of 4, boundary neighbours from the back;
// nbr_count[i] = fluid | (boundary << 16). The padding adds exactly 0 to every sum of
// kernel-gradient terms (grad W_ii = 0); a sum of W leaves it out (W(0) > 0).
// A stage that includes this file declares `nbr_count: array<u32>`; one that visits fluid
// neighbours (shared/fluid_neighbours.wgsl) the rows as `nbr_groups: array<vec4<u32>>`, four
// indices per load, and one that visits boundary neighbours (shared/wall_neighbours.wgsl) the
// rows as `nbr_slots: array<u32>`.
// Keep in sync with src/sim/grid.rs.

fn nbr_fluid_count(packed: u32) -> u32 {
    return packed & 0xffffu;
}

fn nbr_boundary_count(packed: u32) -> u32 {
    return packed >> 16u;
}
