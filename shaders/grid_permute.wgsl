//! include params
// Neighbour grid, step 3 of the counting sort: scatter every per-particle array to its sorted
// slot cell_start[cell] + rank, so that neighbour loops read memory in cell order.
// The data is copied bit for bit: vec4<u32> stands for any 16-byte element, u32 for any 4-byte one.
@group(0) @binding(0) var<uniform> count: Count;
@group(0) @binding(1) var<storage, read> particle_cell: array<u32>;
@group(0) @binding(2) var<storage, read> particle_rank: array<u32>;
@group(0) @binding(3) var<storage, read> cell_start: array<u32>;
@group(0) @binding(4) var<storage, read> src_vec4: array<vec4<u32>>;
@group(0) @binding(5) var<storage, read_write> dst_vec4: array<vec4<u32>>;
@group(0) @binding(6) var<storage, read> src_u32: array<u32>;
@group(0) @binding(7) var<storage, read_write> dst_u32: array<u32>;

fn sorted_slot(i: u32) -> u32 {
    return cell_start[particle_cell[i]] + particle_rank[i];
}

@compute @workgroup_size(WG_SIZE)
fn permute_vec4(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= count.n) {
        return;
    }
    dst_vec4[sorted_slot(i)] = src_vec4[i];
}

@compute @workgroup_size(WG_SIZE)
fn permute_u32(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= count.n) {
        return;
    }
    dst_u32[sorted_slot(i)] = src_u32[i];
}
