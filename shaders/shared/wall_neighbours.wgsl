//! include neighbours
// The boundary neighbours of a fluid particle, from the back of its list row
// (shared/neighbours.wgsl; the stage declares them as `nbr_slots: array<u32>`):
//   var n = wall_neighbours(i);
//   while (next_wall(&n)) { ... n.b ... }
struct WallNeighbours {
    // the current boundary particle
    b: u32,
    // neighbours visited, and their count
    k: u32,
    end: u32,
    // the row's last slot
    last: u32,
}

fn wall_neighbours(i: u32) -> WallNeighbours {
    let last = i * params.nbr_cap + params.nbr_cap - 1u;
    return WallNeighbours(0u, 0u, nbr_boundary_count(nbr_count[i]), last);
}

fn next_wall(n: ptr<function, WallNeighbours>) -> bool {
    let k = (*n).k;
    if (k >= (*n).end) {
        return false;
    }
    (*n).b = nbr_slots[(*n).last - k];
    (*n).k = k + 1u;
    return true;
}
