//! include params
// Exclusive prefix sum in place, multi-level (Blelloch 1990 block scheme): `scan_blocks` scans
// blocks of SCAN_BLOCK values and writes each block's total to block_sums; block_sums is then
// scanned the same way (the next level), and `add_offsets` adds the scanned block totals back.
const SCAN_THREADS: u32 = 256u;
const SCAN_PER_THREAD: u32 = 4u;
// keep in sync with src/sim/grid.rs (SCAN_BLOCK)
const SCAN_BLOCK: u32 = 1024u;

@group(0) @binding(0) var<uniform> count: Count;
@group(0) @binding(1) var<storage, read_write> data: array<u32>;
@group(0) @binding(2) var<storage, read_write> block_sums: array<u32>;

var<workgroup> partial: array<u32, SCAN_THREADS>;

@compute @workgroup_size(SCAN_THREADS)
fn scan_blocks(@builtin(local_invocation_id) lid: vec3<u32>, @builtin(workgroup_id) wid: vec3<u32>) {
    let t = lid.x;
    let base = wid.x * SCAN_BLOCK + t * SCAN_PER_THREAD;
    var v: array<u32, SCAN_PER_THREAD>;
    var total = 0u;
    for (var k = 0u; k < SCAN_PER_THREAD; k++) {
        let idx = base + k;
        var x = 0u;
        if (idx < count.n) {
            x = data[idx];
        }
        v[k] = total;
        total += x;
    }
    partial[t] = total;
    workgroupBarrier();
    // Hillis-Steele inclusive scan of the thread totals
    for (var offset = 1u; offset < SCAN_THREADS; offset *= 2u) {
        var add = 0u;
        if (t >= offset) {
            add = partial[t - offset];
        }
        workgroupBarrier();
        partial[t] += add;
        workgroupBarrier();
    }
    let before = partial[t] - total;
    for (var k = 0u; k < SCAN_PER_THREAD; k++) {
        let idx = base + k;
        if (idx < count.n) {
            data[idx] = before + v[k];
        }
    }
    if (t == SCAN_THREADS - 1u) {
        block_sums[wid.x] = partial[t];
    }
}

@compute @workgroup_size(SCAN_THREADS)
fn add_offsets(@builtin(local_invocation_id) lid: vec3<u32>, @builtin(workgroup_id) wid: vec3<u32>) {
    let offset = block_sums[wid.x];
    let base = wid.x * SCAN_BLOCK + lid.x * SCAN_PER_THREAD;
    for (var k = 0u; k < SCAN_PER_THREAD; k++) {
        let idx = base + k;
        if (idx < count.n) {
            data[idx] += offset;
        }
    }
}
