// Offscreen pictures: average each pixel's ss x ss samples of the supersampled target into
// one packed RGBA8 pixel of the picture, rows top to bottom.
struct ResolveParams {
    width: u32,
    height: u32,
    ss: u32,
    _pad: u32,
};

@group(0) @binding(0) var<uniform> rp: ResolveParams;
@group(0) @binding(1) var target_image: texture_2d<f32>;
@group(0) @binding(2) var<storage, read_write> pixels: array<u32>;

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    if (gid.x >= rp.width || gid.y >= rp.height) {
        return;
    }
    var sum = vec4<f32>(0.0);
    for (var dy = 0u; dy < rp.ss; dy++) {
        for (var dx = 0u; dx < rp.ss; dx++) {
            let p = vec2<i32>(vec2<u32>(gid.x * rp.ss + dx, gid.y * rp.ss + dy));
            sum += textureLoad(target_image, p, 0);
        }
    }
    pixels[gid.x + gid.y * rp.width] = pack4x8unorm(sum / f32(rp.ss * rp.ss));
}
