//! include params
// The velocity of boundary particle b (m/s): its moving body's (src/sim/boundary/rigid_motion.rs),
// 0 where no boundary body moves (params.moving_boundary = 0; `bvel` then has one unread entry).
// Needs the global `bvel` (the boundary's velocities, sim::boundary::akinci2012::VEL).
fn boundary_velocity(b: u32) -> vec3<f32> {
    if (params.moving_boundary == 0u) {
        return vec3<f32>(0.0);
    }
    return bvel[b].xyz;
}
