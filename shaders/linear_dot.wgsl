//! include linear
// Dot products of vectors with one vec4 per unknown (the w components take part), for the
// conjugate gradients (src/sim/linear/cg.rs): `partial` has each of out.partials invocations
// sum u0 . v0 (and, for a pair, u1 . v1) over the entries t, t + out.partials, ... into
// partials[t], with no barrier (on llvmpipe a workgroup barrier switches every invocation's
// coroutine: a tree per workgroup made the dot products half of a CG iteration), and `total`
// sums the partials in one workgroup into scalars[out.first] (and scalars[out.first + 1]).
// Both do nothing once the solve is done.
struct DotOut {
    // the first of the scalar slots written
    first: u32,
    // invocations of `partial` (the partials to sum)
    partials: u32,
    // 1: two dot products, 0: u0 . v0 alone
    pair: u32,
    _pad0: u32,
}

@group(0) @binding(0) var<uniform> count: Count;
@group(0) @binding(1) var<uniform> out: DotOut;
@group(0) @binding(2) var<storage, read> u0: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> v0: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> u1: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read> v1: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read_write> partials: array<vec2<f32>>;
@group(0) @binding(7) var<storage, read_write> scalars: array<f32>;
@group(0) @binding(8) var<storage, read> control: SolverControl;

const TOTAL_THREADS: u32 = 256u;
var<workgroup> wg: array<vec2<f32>, TOTAL_THREADS>;
var<workgroup> wg_done: u32;

// Sums wg[0 .. threads] into wg[0].
fn reduce(t: u32, threads: u32) {
    workgroupBarrier();
    for (var s = threads / 2u; s > 0u; s >>= 1u) {
        if (t < s) {
            wg[t] += wg[t + s];
        }
        workgroupBarrier();
    }
}

fn done(t: u32) -> bool {
    if (t == 0u) {
        wg_done = control.done;
    }
    return workgroupUniformLoad(&wg_done) != 0u;
}

@compute @workgroup_size(WG_SIZE)
fn partial(@builtin(global_invocation_id) gid: vec3<u32>) {
    let t = gid.x;
    if (control.done != 0u || t >= out.partials) {
        return;
    }
    var d = vec2<f32>(0.0);
    for (var i = t; i < count.n; i += out.partials) {
        d.x += dot(u0[i], v0[i]);
        if (out.pair == 1u) {
            d.y += dot(u1[i], v1[i]);
        }
    }
    partials[t] = d;
}

@compute @workgroup_size(TOTAL_THREADS)
fn total(@builtin(local_invocation_index) t: u32) {
    if (done(t)) {
        return;
    }
    var d = vec2<f32>(0.0);
    for (var g = t; g < out.partials; g += TOTAL_THREADS) {
        d += partials[g];
    }
    wg[t] = d;
    reduce(t, TOTAL_THREADS);
    if (t == 0u) {
        scalars[out.first] = wg[0].x;
        if (out.pair == 1u) {
            scalars[out.first + 1u] = wg[0].y;
        }
    }
}
