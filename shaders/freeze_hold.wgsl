//! include params
// The freezing surrogate (the seed, section 3.2): a particle whose liquid fraction is 0 is held
// still. Run after the pressure solves and the heat stage, before advection: its velocity is set to zero, so it
// stays where it is; it still counts in density and pressure as an obstacle and still conducts
// heat, and moves again once it melts.
@group(0) @binding(0) var<uniform> params: SimParams;
// (T, lambda, liquid fraction, held) from this step's heat stage
@group(0) @binding(1) var<storage, read> thermal: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> vel: array<vec4<f32>>;

@compute @workgroup_size(WG_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.n_fluid) {
        return;
    }
    if (thermal[i].z <= 0.0) {
        vel[i] = vec4<f32>(0.0);
    }
}
