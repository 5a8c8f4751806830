//! include params thermal
// Offscreen pictures, from the live simulation buffers: the field that colours each fluid
// particle (with its radius), the conducting walls' temperature or liquid fraction, and the
// automatic colour range from the fluid's values (value_range).
// The value of a view of the field registry (src/sim/fields.rs ViewValue), as the frames
// compute it (src/sim/readout.rs): keep `field` in step with View::evaluate and
// FrameData::scalars. Keep FieldParams in sync with src/render/gpu.rs.
struct FieldParams {
    n: u32,
    // 0: |xyz| of a 16-byte field (in0); 1: (in0 + in1) in2^2 / divisor (the DFSPH pressure);
    // 2: component `component` of a field of `words` f32 per particle (in0); 3: divisor /
    // pos.w^words (the geometric rest density from the support radius)
    op: u32,
    words: u32,
    component: u32,
    divisor: f32,
    radius: f32,
    // value_range: the share of particles left out at each end (0: min..max)
    clip: f32,
    // 1: each particle drawn at its own radius, a quarter of its support radius in pos.w
    // (volume contraction), instead of `radius`
    own_radius: u32,
};

@group(0) @binding(0) var<uniform> fp: FieldParams;
// the fields the view reads, as f32 words
@group(0) @binding(1) var<storage, read> in0: array<f32>;
@group(0) @binding(2) var<storage, read> in1: array<f32>;
@group(0) @binding(3) var<storage, read> in2: array<f32>;
@group(0) @binding(4) var<storage, read> pos: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read_write> values: array<vec2<f32>>;
@group(0) @binding(6) var<storage, read_write> range: array<f32, 2>;

@compute @workgroup_size(WG_SIZE)
fn field(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= fp.n) {
        return;
    }
    var value = 0.0;
    switch fp.op {
        case 0u: {
            let v = vec3<f32>(in0[4u * i], in0[4u * i + 1u], in0[4u * i + 2u]);
            value = sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
        }
        case 1u: {
            value = (in0[i] + in1[i]) * in2[i] * in2[i] / fp.divisor;
        }
        case 3u: {
            let w = pos[i].w;
            value = fp.divisor / select(w * w, w * w * w, fp.words == 3u);
        }
        default: {
            value = in0[fp.words * i + fp.component];
        }
    }
    values[i] = vec2<f32>(value, select(fp.radius, 0.25 * pos[i].w, fp.own_radius != 0u));
}

// The walls' picture values: with heat, in0 bound to the wall particles' state (T, lambda,
// liquid fraction, tag; shared/thermal.wgsl). A conducting wall's particle gets its
// component `component` (temperature or liquid fraction) and the radius in `values`, the
// others radius 0 there (not drawn); `grey`, the grey boundary set's values, the opposite.
@group(0) @binding(8) var<storage, read_write> grey: array<vec2<f32>>;

@compute @workgroup_size(WG_SIZE)
fn wall_field(@builtin(global_invocation_id) gid: vec3<u32>) {
    let b = gid.x;
    if (b >= fp.n) {
        return;
    }
    let conducts = wall_conducts(in0[4u * b + 3u]);
    let value = in0[4u * b + fp.component];
    values[b] = vec2<f32>(value, select(0.0, fp.radius, conducts));
    grey[b] = vec2<f32>(0.0, select(fp.radius, 0.0, conducts));
}

const RANGE_WG: u32 = 256u;
var<workgroup> lo: array<f32, RANGE_WG>;
var<workgroup> hi: array<f32, RANGE_WG>;
var<workgroup> hist: array<atomic<u32>, RANGE_WG>;
// (low, high, 1 while a further round is wanted)
var<workgroup> edges: vec3<f32>;

// One workgroup: the colour range of values[..n].x. Its min and max; with fp.clip > 0 the
// range that leaves out the fraction clip of the values at each end, from a 256-bin histogram
// over the current range, refined once within the edges found (values outside fall into the
// end bins) when those span fewer than 32 bins. An end stays where it was (the min or max, or
// the first round's edge) when its cut falls into the end bin, so a handful of values keeps
// min..max. Keep in step with src/render/mod.rs clipped_range.
@compute @workgroup_size(RANGE_WG)
fn value_range(@builtin(local_invocation_index) t: u32) {
    var a = 3.0e38;
    var b = -3.0e38;
    for (var i = t; i < fp.n; i += RANGE_WG) {
        let x = values[i].x;
        a = min(a, x);
        b = max(b, x);
    }
    lo[t] = a;
    hi[t] = b;
    workgroupBarrier();
    for (var s = RANGE_WG / 2u; s > 0u; s >>= 1u) {
        if (t < s) {
            lo[t] = min(lo[t], lo[t + s]);
            hi[t] = max(hi[t], hi[t + s]);
        }
        workgroupBarrier();
    }
    if (t == 0u) {
        edges = vec3<f32>(lo[0], hi[0], 1.0);
    }
    let cut = u32(floor(fp.clip * f32(fp.n)));
    for (var round = 0u; round < 2u; round++) {
        let e = workgroupUniformLoad(&edges);
        if (cut == 0u || !(e.y > e.x) || e.z == 0.0) {
            break;
        }
        atomicStore(&hist[t], 0u);
        workgroupBarrier();
        let w = (e.y - e.x) / f32(RANGE_WG);
        for (var i = t; i < fp.n; i += RANGE_WG) {
            let k = clamp(i32(floor((values[i].x - e.x) / w)), 0, i32(RANGE_WG) - 1);
            atomicAdd(&hist[k], 1u);
        }
        workgroupBarrier();
        if (t == 0u) {
            // the lowest bin whose count from below passes the cut, and the highest from above
            var below = 0u;
            var k0 = 0u;
            for (; k0 < RANGE_WG - 1u; k0++) {
                below += atomicLoad(&hist[k0]);
                if (below > cut) {
                    break;
                }
            }
            var above = 0u;
            var k1 = RANGE_WG - 1u;
            for (; k1 > 0u; k1--) {
                above += atomicLoad(&hist[k1]);
                if (above > cut) {
                    break;
                }
            }
            let low = select(e.x + f32(k0) * w, e.x, k0 == 0u);
            let high = select(e.x + f32(k1 + 1u) * w, e.y, k1 == RANGE_WG - 1u);
            let again = select(0.0, 1.0, k1 < k0 + 32u);
            edges = vec3<f32>(select(e.xy, vec2<f32>(low, high), high > low), again);
        }
    }
    if (t == 0u) {
        range[0] = edges.x;
        range[1] = edges.y;
    }
}
