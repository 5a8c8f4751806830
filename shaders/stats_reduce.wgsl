//! include params stats
// Final reduction of the per-workgroup statistics of advect.wgsl into one record.
const REDUCE_THREADS: u32 = 256u;

@group(0) @binding(0) var<uniform> params: SimParams;
@group(0) @binding(1) var<storage, read> partials: array<Stats>;
@group(0) @binding(2) var<storage, read_write> stats: Stats;

@compute @workgroup_size(REDUCE_THREADS)
fn main(@builtin(local_invocation_id) lid: vec3<u32>) {
    let n_partials = (params.n_fluid + WG_SIZE - 1u) / WG_SIZE;
    var s = stats_empty();
    for (var k = lid.x; k < n_partials; k += REDUCE_THREADS) {
        s = stats_merge(s, partials[k]);
    }
    wg_stats[lid.x] = s;
    stats_reduce_workgroup(lid.x, REDUCE_THREADS);
    if (lid.x == 0u) {
        stats = wg_stats[0];
    }
}
