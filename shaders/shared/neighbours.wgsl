// Neighbour list layout, built once per step by grid_neighbours.wgsl:
// row i has nbr_cap slots; fluid neighbours fill it from the front, boundary neighbours from the
// back; nbr_count[i] = n_fluid | (n_boundary << 16). Keep in sync with src/sim/grid.rs.

fn nbr_fluid_count(packed: u32) -> u32 {
    return packed & 0xffffu;
}

fn nbr_boundary_count(packed: u32) -> u32 {
    return packed >> 16u;
}

fn nbr_fluid_slot(i: u32, k: u32) -> u32 {
    return i * params.nbr_cap + k;
}

fn nbr_boundary_slot(i: u32, k: u32) -> u32 {
    return i * params.nbr_cap + params.nbr_cap - 1u - k;
}
