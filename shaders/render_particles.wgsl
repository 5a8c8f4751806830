//! include render
// Particles as sphere impostors: a camera-facing quad per particle that covers the sphere's
// silhouette exactly, and a ray-sphere intersection per fragment for the true surface point,
// its normal and its depth. Perspective and orthographic cameras.
@group(0) @binding(0) var<uniform> u: RenderUniform;
@group(0) @binding(1) var<storage, read> positions: array<vec4<f32>>;
// (value of the field, radius in m) per particle
@group(0) @binding(2) var<storage, read> values: array<vec2<f32>>;
@group(0) @binding(3) var<storage, read> colormap_table: array<vec4<f32>, 256>;
// [min, max] of the colour range
@group(0) @binding(4) var<storage, read> range: array<f32, 2>;
// 1 drawn, 0 left out (clipped, off screen, or hidden: render_cull.wgsl)
@group(0) @binding(5) var<storage, read> visible: array<u32>;

struct VsOut {
    @builtin(position) clip_pos: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) @interpolate(flat) centre: vec3<f32>,
    @location(2) @interpolate(flat) radius: f32,
    @location(3) @interpolate(flat) value: f32,
};

const CORNERS = array<vec2<f32>, 6>(
    vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
    vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
);

// The direction of the view ray through a point of the quad.
fn ray_dir(p: vec3<f32>) -> vec3<f32> {
    if (u.eye.w > 0.5) {
        return normalize(p - u.eye.xyz);
    }
    return u.forward.xyz;
}

@vertex
fn vs(@builtin(vertex_index) v: u32, @builtin(instance_index) i: u32) -> VsOut {
    var out: VsOut;
    let c = positions[i].xyz;
    let r = values[i].y;
    out.centre = c;
    out.radius = r;
    out.value = values[i].x;
    out.world = c;
    if (visible[i] == 0u) {
        out.clip_pos = vec4<f32>(2.0, 2.0, 2.0, 1.0);
        return out;
    }
    // a quad perpendicular to the ray to the centre, in front of the sphere (so that every
    // surface point lies behind it: the depth can only grow, which lets the depth test run
    // before the fragment shader where the adapter allows); in perspective its half size
    // (d - r) r / sqrt(d^2 - r^2) is the silhouette's radius in that plane
    var dir = u.forward.xyz;
    var half = r;
    if (u.eye.w > 0.5) {
        let d = c - u.eye.xyz;
        let dist = length(d);
        dir = d / dist;
        half = (dist - r) * r / sqrt(max(dist * dist - r * r, 1e-12));
    }
    var side = cross(dir, u.up.xyz);
    if (dot(side, side) < 1e-8) {
        side = u.right.xyz;
    }
    side = normalize(side);
    let up = cross(side, dir);
    let k = CORNERS[v] * half * 1.01;
    let p = c - dir * r + side * k.x + up * k.y;
    out.world = p;
    out.clip_pos = u.view_proj * vec4<f32>(p, 1.0);
    return out;
}

// Keep in step with lookup() in src/render/colormap.rs.
fn colormap(t: f32) -> vec4<f32> {
    let x = clamp(t, 0.0, 1.0) * 255.0;
    let i = min(u32(floor(x)), 254u);
    let f = x - f32(i);
    return mix(colormap_table[i], colormap_table[i + 1u], f);
}

struct FsOut {
    @location(0) colour: vec4<f32>,
    @builtin(frag_depth) depth: f32,
};

// EARLY_DEPTH_TEST (replaced by `@early_depth_test(greater_equal)` where the adapter has it)
@fragment
fn fs(in: VsOut) -> FsOut {
    // ray from the quad point (close to the sphere, for precision) along the view ray
    let d = ray_dir(in.world);
    let oc = in.world - in.centre;
    let b = dot(oc, d);
    let disc = b * b - (dot(oc, oc) - in.radius * in.radius);
    if (disc < 0.0) {
        discard;
    }
    let hit = in.world + d * (-b - sqrt(disc));
    let n = (hit - in.centre) / in.radius;
    var base: vec3<f32>;
    if (u.solid.w > 0.0) {
        base = u.solid.rgb;
    } else {
        let lo = range[0];
        let hi = range[1];
        base = colormap((in.value - lo) / max(hi - lo, 1e-30)).rgb;
    }
    var colour = base;
    if (u.flags.x == 1u) {
        let l = u.light.xyz;
        let diffuse = max(dot(n, l), 0.0);
        let spec = pow(max(dot(reflect(-l, n), -d), 0.0), 40.0);
        colour = base * (0.35 + 0.65 * diffuse) + vec3<f32>(0.25 * spec);
    }
    var out: FsOut;
    let alpha = select(1.0, u.solid.w, u.solid.w > 0.0);
    out.colour = vec4<f32>(clamp(colour, vec3<f32>(0.0), vec3<f32>(1.0)), alpha);
    let cp = u.view_proj * vec4<f32>(hit, 1.0);
    out.depth = clamp(cp.z / cp.w, 0.0, 1.0);
    return out;
}
