// Offscreen particle pictures: one draw of a particle set. Keep in step with RenderUniform in
// src/render/gpu.rs.
struct RenderUniform {
    view_proj: mat4x4<f32>,
    // xyz the eye (perspective), w = 1 for perspective, 0 for orthographic
    eye: vec4<f32>,
    // the viewing direction (orthographic rays), unit length
    forward: vec4<f32>,
    // the picture's right and up directions, unit length
    right: vec4<f32>,
    up: vec4<f32>,
    // direction towards the light
    light: vec4<f32>,
    // a clip plane n.x + w > 0 hides a particle; n = 0 disables it
    clip: vec4<f32>,
    // rgb of a set drawn in one colour, w its opacity; w = 0 colours by the colour map
    solid: vec4<f32>,
    // x = 1 shades spheres, 0 draws flat discs; y, z: culling tiles across and down; w: tile
    // size (pixels)
    flags: vec4<u32>,
    // xy: the view's half width and height, at unit distance (perspective) or in m
    // (orthographic); zw: the picture's width and height (pixels)
    lens: vec4<f32>,
    // x, y: near and far planes (m along `forward`); z, w unused
    depth: vec4<f32>,
};
