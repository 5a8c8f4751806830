//! include particles
// Moving boundary bodies: each particle of a moving body at the end of the step from where it
// started, x = c(t) + R (x0 - c(0)), wrapped into the domain along its periodic axes, moving at
// v + w x R (x0 - c(0)) (src/sim/boundary/rigid_motion.rs; R and c(t) per body from the host's
// closed form, src/scene/motion.rs). Static particles (group 0) are left as they are. Writes the
// sort's positions (w: the group), the positions with their volumes, and the velocities.
@group(0) @binding(0) var<uniform> params: SimParams;
// Keep in sync with `Transform` in src/sim/boundary/rigid_motion.rs.
struct RigidTransform {
    // the columns of R(w t)
    r0: vec4<f32>,
    r1: vec4<f32>,
    r2: vec4<f32>,
    // c(0), c(t) (m)
    center0: vec4<f32>,
    center: vec4<f32>,
    // v (m/s), w (rad/s)
    velocity: vec4<f32>,
    angular: vec4<f32>,
}
@group(0) @binding(1) var<storage, read> motions: array<RigidTransform>;
// xyz: the position at t = 0 (m), w: the motion group (0 static, k: motions[k - 1])
@group(0) @binding(2) var<storage, read> rest: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read_write> bpos_in: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> bpos: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read_write> bvel: array<vec4<f32>>;

@compute @workgroup_size(WG_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let b = gid.x;
    if (b >= params.n_boundary) {
        return;
    }
    let r = rest[b];
    let group = u32(r.w);
    if (group == 0u) {
        return;
    }
    let m = motions[group - 1u];
    let arm = mat3x3<f32>(m.r0.xyz, m.r1.xyz, m.r2.xyz) * (r.xyz - m.center0.xyz);
    let x = wrap_periodic(m.center.xyz + arm);
    bpos_in[b] = vec4<f32>(x, r.w);
    bpos[b] = vec4<f32>(x, bpos[b].w);
    bvel[b] = vec4<f32>(m.velocity.xyz + cross(m.angular.xyz, arm), 0.0);
}
