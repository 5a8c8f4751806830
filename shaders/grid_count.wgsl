//! include params grid
// Neighbour grid, step 1 of the counting sort (Hoetzlein 2014): cell of each particle, and its
// rank inside the cell from an atomic counter. cell_start holds the counts until prefix_sum runs.
@group(0) @binding(0) var<uniform> params: SimParams;
@group(0) @binding(1) var<uniform> count: Count;
@group(0) @binding(2) var<storage, read> positions: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read_write> cell_start: array<atomic<u32>>;
@group(0) @binding(4) var<storage, read_write> particle_cell: array<u32>;
@group(0) @binding(5) var<storage, read_write> particle_rank: array<u32>;

@compute @workgroup_size(WG_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= count.n) {
        return;
    }
    let c = cell_index(cell_coord(positions[i].xyz));
    particle_cell[i] = c;
    particle_rank[i] = atomicAdd(&cell_start[c], 1u);
}
