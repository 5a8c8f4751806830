//! include params
// Neighbour grid, step 3 of the counting sort: place every particle in its cell's slice of the
// sorted order, then gather every per-particle array into that order, so that neighbour loops
// read memory in cell order. The atomic ranks of grid_count depend on thread scheduling; sorting
// each cell's slice by particle index makes the order, and so every sum over neighbours, the same
// on every run (a resumed run repeats an uninterrupted one bit for bit).
// The data is copied bit for bit: vec4<u32> stands for any 16-byte element, u32 for any 4-byte one.
@group(0) @binding(0) var<uniform> count: Count;
@group(0) @binding(1) var<storage, read> particle_cell: array<u32>;
@group(0) @binding(2) var<storage, read> particle_rank: array<u32>;
@group(0) @binding(3) var<storage, read> cell_start: array<u32>;
@group(0) @binding(4) var<storage, read_write> sorted_index: array<u32>;
@group(0) @binding(5) var<storage, read> order: array<u32>;
@group(0) @binding(6) var<storage, read> src_vec4: array<vec4<u32>>;
@group(0) @binding(7) var<storage, read_write> dst_vec4: array<vec4<u32>>;
@group(0) @binding(8) var<storage, read> src_u32: array<u32>;
@group(0) @binding(9) var<storage, read_write> dst_u32: array<u32>;

// count.n = particles
@compute @workgroup_size(WG_SIZE)
fn scatter_index(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= count.n) {
        return;
    }
    sorted_index[cell_start[particle_cell[i]] + particle_rank[i]] = i;
}

// count.n = cells: insertion sort of each cell's slice (a few dozen particles at most)
@compute @workgroup_size(WG_SIZE)
fn sort_cells(@builtin(global_invocation_id) gid: vec3<u32>) {
    let c = gid.x;
    if (c >= count.n) {
        return;
    }
    let begin = cell_start[c];
    let end = cell_start[c + 1u];
    for (var k = begin + 1u; k < end; k++) {
        let v = sorted_index[k];
        var m = k;
        while (m > begin && sorted_index[m - 1u] > v) {
            sorted_index[m] = sorted_index[m - 1u];
            m--;
        }
        sorted_index[m] = v;
    }
}

@compute @workgroup_size(WG_SIZE)
fn permute_vec4(@builtin(global_invocation_id) gid: vec3<u32>) {
    let s = gid.x;
    if (s >= count.n) {
        return;
    }
    dst_vec4[s] = src_vec4[order[s]];
}

@compute @workgroup_size(WG_SIZE)
fn permute_u32(@builtin(global_invocation_id) gid: vec3<u32>) {
    let s = gid.x;
    if (s >= count.n) {
        return;
    }
    dst_u32[s] = src_u32[order[s]];
}
