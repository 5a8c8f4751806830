//! include neighbours
// The fluid neighbours of particle i in list order, padding included:
//   var n = fluid_neighbours(i);
//   while (next_fluid(&n)) { ... n.j ... }
// Indices are loaded four at a time: on llvmpipe a load at a per-invocation address is a
// loop over the SIMD lanes, and one vec4 costs one such loop instead of four (`smelt bench
// pairs`).
struct FluidNeighbours {
    // the current neighbour
    j: u32,
    // slots visited, and the padded count
    k: u32,
    end: u32,
    // the row's first group
    row: u32,
    // the current group of four
    group: vec4<u32>,
}

fn fluid_neighbours(i: u32) -> FluidNeighbours {
    let end = (nbr_fluid_count(nbr_count[i]) + 3u) & ~3u;
    return FluidNeighbours(i, 0u, end, i * (params.nbr_cap / 4u), vec4<u32>(i));
}

fn next_fluid(n: ptr<function, FluidNeighbours>) -> bool {
    let k = (*n).k;
    if (k >= (*n).end) {
        return false;
    }
    let c = k & 3u;
    if (c == 0u) {
        (*n).group = nbr_groups[(*n).row + (k >> 2u)];
    }
    (*n).j = (*n).group[c];
    (*n).k = k + 1u;
    return true;
}
