//! include params
// Symplectic Euler, velocity half: v* = v + dt (g + a), a = the non-pressure accelerations.
@group(0) @binding(0) var<uniform> params: SimParams;
@group(0) @binding(1) var<storage, read> accel: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> vel: array<vec4<f32>>;

@compute @workgroup_size(WG_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_fluid) {
        return;
    }
    let a = params.gravity.xyz + accel[i].xyz;
    vel[i] = vec4<f32>(vel[i].xyz + params.dt * a, 0.0);
}
