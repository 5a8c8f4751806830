// Neighbour list layout, built once per step by grid_neighbours.wgsl:
// row i has nbr_cap slots (a multiple of 4); fluid neighbours fill it from the front, boundary
// neighbours from the back; nbr_count[i] = n_fluid | (n_boundary << 16). The fluid part is
// padded with i itself to a multiple of 4, so that the pair passes read it four indices at a
// time (bound as array<vec4<u32>>; a vec4 load costs llvmpipe one loop over the lanes, four
// u32 loads four loops; `smelt bench pairs`), and the boundary part one at a time (bound again
// as array<u32>). The padding adds exactly 0 to every sum of kernel-gradient terms
// (grad W_ii = 0, and so conduction_weight = 0); a sum of W must leave it out (W(0) > 0).
// Keep in sync with src/sim/grid.rs.

fn nbr_fluid_count(packed: u32) -> u32 {
    return packed & 0xffffu;
}

fn nbr_boundary_count(packed: u32) -> u32 {
    return packed >> 16u;
}

// Groups of four fluid neighbours of row i, and the index of group g in array<vec4<u32>>.
fn nbr_fluid_groups(packed: u32) -> u32 {
    return (nbr_fluid_count(packed) + 3u) / 4u;
}

fn nbr_fluid_group(i: u32, g: u32) -> u32 {
    return i * (params.nbr_cap / 4u) + g;
}

fn nbr_boundary_slot(i: u32, k: u32) -> u32 {
    return i * params.nbr_cap + params.nbr_cap - 1u - k;
}
