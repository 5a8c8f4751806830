//! The fluid's own fields: positions, velocities, particle ids (the slot order of the last
//! neighbour sort maps to the particles' initial order), density and the non-pressure
//! acceleration. Every other per-particle array belongs to a stage (sim::fields).

use super::fields::{Field, Fields, Per, View, ViewValue};
use super::params::vec4;
use crate::gpu::GpuContext;
use crate::scene::Setup;

/// xyz position (m); w: the support radius h_i with volume contraction, else unused.
pub const POS: &str = "fluid.pos";
/// xyz velocity (m/s), w unused.
pub const VEL: &str = "fluid.vel";
/// The initial index of the particle in each slot.
pub const IDS: &str = "fluid.ids";
/// Density (kg/m^3) at the start of the step (the pressure solver's factor pass writes it).
pub const RHO: &str = "fluid.rho";
/// xyz: the non-pressure acceleration (m/s^2) of the step, which the force stages add to
/// (cleared before the `Forces` slot); the pressure solver's scratch inside its solves.
pub const ACCEL: &str = "fluid.accel";

/// The fluid's fields for `n` particles.
pub fn fields(n: u64) -> Vec<Field> {
    vec![
        Field::new("fluid", POS, Per::Fluid, n, 16).persistent(),
        Field::new("fluid", VEL, Per::Fluid, n, 16).persistent(),
        Field::new("fluid", IDS, Per::Fluid, n, 4).persistent(),
        Field::new("fluid", RHO, Per::Fluid, n, 4),
        Field::new("fluid", ACCEL, Per::Fluid, n, 16),
    ]
}

/// The fluid's own outputs: velocity (m/s) and density (kg/m^3).
pub fn views() -> Vec<View> {
    vec![
        View {
            name: "velocity",
            value: ViewValue::Vector(VEL),
        },
        View {
            name: "density",
            value: ViewValue::Scalar {
                field: RHO,
                words: 1,
                component: 0,
            },
        },
    ]
}

/// The initial positions and velocities (zero without flow: nothing moves), in id order.
pub fn init(ctx: &GpuContext, setup: &Setup, fields: &Fields) {
    let write = |name: &str, bytes: &[u8]| ctx.queue.write_buffer(fields.buffer(name), 0, bytes);
    let pos: Vec<[f32; 4]> = setup
        .fluid_positions
        .iter()
        .map(|p| vec4(*p, 0.0))
        .collect();
    let vel: Vec<[f32; 4]> = if setup.scene.flow.enabled {
        setup
            .fluid_velocities
            .iter()
            .map(|v| vec4(*v, 0.0))
            .collect()
    } else {
        vec![[0.0; 4]; pos.len()]
    };
    let ids: Vec<u32> = (0..pos.len() as u32).collect();
    write(POS, bytemuck::cast_slice(&pos));
    write(VEL, bytemuck::cast_slice(&vel));
    write(IDS, bytemuck::cast_slice(&ids));
}
