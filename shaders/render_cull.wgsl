//! include params render
// Occlusion culling for offscreen pictures. It is exact: a particle is left out of the draw
// only where it would fail the depth test on every pixel it covers, so the picture is the same
// with and without it; only hidden fragments go unshaded. The picture is cut into square tiles
// of u.flags.w pixels.
// - `occlude`: per tile, the smallest distance from the eye to the centre of an opaque sphere
//   whose silhouette covers the whole tile. Every pixel of the tile then shows a surface point
//   at most that far (the front hit of a ray lies before the centre's distance).
// - `cull`: a particle is drawn if, on some tile its silhouette may reach into, no occluder is
//   nearer than its own nearest point (its centre's distance less its radius).
// Distances are along the view ray in perspective and along `forward` in orthographic views;
// along one pixel's ray either order is the depth buffer's order.
struct CullParams {
    n: u32,
    // 1: an opaque set that hides what lies behind it; 0: a faint set, which hides nothing
    occludes: u32,
    _pad0: u32,
    _pad1: u32,
};

@group(0) @binding(0) var<uniform> u: RenderUniform;
@group(0) @binding(1) var<storage, read> positions: array<vec4<f32>>;
// (value of the field, radius in m) per particle
@group(0) @binding(2) var<storage, read> values: array<vec2<f32>>;
// per tile: the bitwise complement of the nearest occluder's distance (f32 bits); 0 = none
@group(0) @binding(3) var<storage, read_write> occluders: array<atomic<u32>>;
// per particle: 1 drawn, 0 left out
@group(0) @binding(4) var<storage, read_write> visible: array<u32>;
@group(0) @binding(5) var<uniform> cp: CullParams;

// a particle whose silhouette spans more tiles is drawn, and hides nothing
const MAX_TILES: i32 = 4096;
// only this share of the radius counts as covering a tile, for round-off at the silhouette
const COVER_SHARE: f32 = 0.98;

const OFF_SCREEN: u32 = 0u;
const ON_SCREEN: u32 = 1u;
// reaches the eye plane, or spans more than MAX_TILES tiles
const UNBOUNDED: u32 = 2u;

struct Footprint {
    kind: u32,
    // the centre in view coordinates (right, up, forward; m)
    v: vec3<f32>,
    // the tiles that the silhouette's bounding box touches, inclusive
    lo: vec2<i32>,
    hi: vec2<i32>,
};

fn is_clipped(c: vec3<f32>) -> bool {
    return dot(u.clip.xyz, c) + u.clip.w > 0.0;
}

// The eye's distance to the centre, in the sense the depth order follows.
fn distance_of(v: vec3<f32>) -> f32 {
    return select(v.z, length(v), u.eye.w > 0.5);
}

fn footprint(c: vec3<f32>, r: f32) -> Footprint {
    var f: Footprint;
    let d = c - u.eye.xyz;
    f.v = vec3<f32>(dot(d, u.right.xyz), dot(d, u.up.xyz), dot(d, u.forward.xyz));
    f.kind = UNBOUNDED;
    // the silhouette's extent in normalised device coordinates
    var ex: vec2<f32>;
    var ey: vec2<f32>;
    if (u.eye.w > 0.5) {
        if (f.v.z <= r * 1.01) {
            return f;
        }
        // the planes through the eye tangent to the sphere: slopes m = a/z with
        // (a - m z)^2 = r^2 (1 + m^2) for view coordinate a
        let den = f.v.z * f.v.z - r * r;
        let tx = r * sqrt(f.v.x * f.v.x + den);
        let ty = r * sqrt(f.v.y * f.v.y + den);
        ex = (f.v.x * f.v.z + vec2<f32>(-tx, tx)) / (den * u.lens.x);
        ey = (f.v.y * f.v.z + vec2<f32>(-ty, ty)) / (den * u.lens.y);
    } else {
        ex = (f.v.x + vec2<f32>(-r, r)) / u.lens.x;
        ey = (f.v.y + vec2<f32>(-r, r)) / u.lens.y;
    }
    // pixels: x to the right, y down
    let size = u.lens.zw;
    let p0 = vec2<f32>((ex.x + 1.0) * 0.5 * size.x, (1.0 - ey.y) * 0.5 * size.y);
    let p1 = vec2<f32>((ex.y + 1.0) * 0.5 * size.x, (1.0 - ey.x) * 0.5 * size.y);
    if (p1.x < 0.0 || p1.y < 0.0 || p0.x > size.x || p0.y > size.y) {
        f.kind = OFF_SCREEN;
        return f;
    }
    let tile = f32(u.flags.w);
    let last = vec2<i32>(i32(u.flags.y), i32(u.flags.z)) - 1;
    f.lo = clamp(vec2<i32>(floor(max(p0, vec2<f32>(0.0)) / tile)), vec2<i32>(0), last);
    f.hi = clamp(vec2<i32>(floor(min(p1, size) / tile)), vec2<i32>(0), last);
    let count = f.hi - f.lo + 1;
    if (count.x * count.y <= MAX_TILES) {
        f.kind = ON_SCREEN;
    }
    return f;
}

// Whether the ray through pixel point (x, y) hits the sphere of radius r at view point v.
fn hits(v: vec3<f32>, r: f32, x: f32, y: f32) -> bool {
    let ndc = ray_at(x, y);
    if (u.eye.w > 0.5) {
        let dir = vec3<f32>(ndc, 1.0);
        let b = dot(dir, v);
        return b > 0.0 && b * b >= dot(dir, dir) * (dot(v, v) - r * r);
    }
    let q = v.xy - ndc;
    return dot(q, q) < r * r;
}

// The view-space direction of the ray through pixel point (x, y) (perspective), or the ray's
// offset from the eye across the view (orthographic).
fn ray_at(x: f32, y: f32) -> vec2<f32> {
    return vec2<f32>(2.0 * x / u.lens.z - 1.0, 1.0 - 2.0 * y / u.lens.w) * u.lens.xy;
}

// Whether the silhouette of the sphere (radius r at view point v) may reach into tile t: exact
// in orthographic views; in perspective, the ray through the tile's centre is within the
// silhouette's cone widened by the largest angle from it to the tile's corners.
fn touches(v: vec3<f32>, r: f32, t: vec2<i32>) -> bool {
    let tile = f32(u.flags.w);
    let lo = vec2<f32>(t) * tile;
    if (u.eye.w > 0.5) {
        let dir = vec3<f32>(ray_at(lo.x + 0.5 * tile, lo.y + 0.5 * tile), 1.0);
        let l = length(v);
        let cos_a = dot(dir, v) / (length(dir) * l);
        // per pixel, the ray turns by at most the image plane's step at unit distance
        let step = max(2.0 * u.lens.x / u.lens.z, 2.0 * u.lens.y / u.lens.w);
        let delta = 0.7072 * tile * step;
        let sin_b = r / l;
        let cos_b = sqrt(max(1.0 - sin_b * sin_b, 0.0));
        return cos_a >= cos_b * cos(delta) - sin_b * sin(delta);
    }
    // the nearest point of the tile's rectangle (view offsets; y runs up, pixels run down)
    let a = ray_at(lo.x, lo.y + tile);
    let b = ray_at(lo.x + tile, lo.y);
    let q = v.xy - clamp(v.xy, a, b);
    return dot(q, q) <= r * r * 1.0001;
}

fn tile_index(t: vec2<i32>) -> u32 {
    return u32(t.y) * u.flags.y + u32(t.x);
}

@compute @workgroup_size(WG_SIZE)
fn occlude(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= cp.n || cp.occludes == 0u) {
        return;
    }
    let c = positions[i].xyz;
    let r = values[i].y;
    if (is_clipped(c)) {
        return;
    }
    let f = footprint(c, r);
    // the sphere's quad must lie wholly between the near and far planes to be drawn whole
    if (f.kind != ON_SCREEN || f.v.z - 2.0 * r <= u.depth.x || f.v.z + r >= u.depth.y) {
        return;
    }
    let key = ~bitcast<u32>(distance_of(f.v));
    let rc = COVER_SHARE * r;
    let tile = f32(u.flags.w);
    // the silhouette is convex: a tile whose four corners it holds is covered; along a row of
    // tiles each tile's right edge is the next one's left edge
    for (var ty = f.lo.y; ty <= f.hi.y; ty++) {
        let y0 = f32(ty) * tile;
        let y1 = y0 + tile;
        let x = f32(f.lo.x) * tile;
        var left = hits(f.v, rc, x, y0) && hits(f.v, rc, x, y1);
        for (var tx = f.lo.x; tx <= f.hi.x; tx++) {
            let x1 = f32(tx + 1) * tile;
            let right = hits(f.v, rc, x1, y0) && hits(f.v, rc, x1, y1);
            if (left && right) {
                atomicMax(&occluders[tile_index(vec2<i32>(tx, ty))], key);
            }
            left = right;
        }
    }
}

fn is_drawn(i: u32) -> bool {
    let c = positions[i].xyz;
    let r = values[i].y;
    if (is_clipped(c)) {
        return false;
    }
    let f = footprint(c, r);
    if (f.kind != ON_SCREEN) {
        return f.kind == UNBOUNDED;
    }
    let dist = distance_of(f.v);
    // a margin for the depth buffer's round-off
    let nearest = dist - r - (1e-3 * r + 1e-6 * dist);
    for (var ty = f.lo.y; ty <= f.hi.y; ty++) {
        for (var tx = f.lo.x; tx <= f.hi.x; tx++) {
            let t = vec2<i32>(tx, ty);
            if (!touches(f.v, r, t)) {
                continue;
            }
            let o = atomicLoad(&occluders[tile_index(t)]);
            if (o == 0u || bitcast<f32>(~o) >= nearest) {
                return true;
            }
        }
    }
    return false;
}

@compute @workgroup_size(WG_SIZE)
fn cull(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= cp.n) {
        return;
    }
    visible[i] = u32(is_drawn(i));
}
