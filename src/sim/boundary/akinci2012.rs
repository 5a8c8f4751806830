//! Boundary particles after Akinci, Ihmsen, Akinci, Solenthaler, Teschner, "Versatile
//! rigid-fluid coupling for incompressible SPH", ACM TOG 31(4), 2012, doi 10.1145/2185520.2185558.
//! Walls sampled with layers of particles; each carries the volume V_b = 1 / sum_k W_bk
//! (eq. 4) over the particles of its motion group (every static body together, each moving
//! body alone, so that a rigid body keeps its volumes as it moves), so that psi_b = rho0 V_b
//! stands in for the missing fluid. Sorted into their own cell grid at setup (with every sorted
//! boundary field), then the volumes; with a moving body (rigid_motion.rs) sorted again at the
//! start of every step. Shader: akinci2012_volume.wgsl; CPU reference: src/cpu/akinci2012.rs.
//! The force on a body (probes of type `force`): akinci2012_force.rs.

use crate::gpu::{buffers, shaders, GpuContext};
use crate::scene::Setup;
use crate::sim::fields::{Field, Fields, Per};
use crate::sim::params::vec4;

/// What the boundary grid sorts by: xyz position (m), w = the particle's motion group
/// (Setup::boundary_group, as f32).
pub const POS_IN: &str = "boundary.pos_in";
/// In grid order: xyz position (m), w = V_b (m^3).
pub const POS: &str = "boundary.pos";
/// In grid order: xyz velocity (m/s), with a moving body; one unread entry without.
pub const VEL: &str = "boundary.vel";

/// The boundary's fields (its grid's are in sim::grid); with a moving body the positions and
/// velocities are sorted every step.
pub fn fields(n: u64, moving: bool) -> Vec<Field> {
    let pos = Field::new("boundary", POS, Per::Boundary, n, 16);
    let vel = Field::new(
        "boundary",
        VEL,
        Per::Boundary,
        if moving { n } else { 1 },
        16,
    );
    let (pos, vel) = if moving {
        (pos.sorted(), vel.sorted())
    } else {
        (pos, vel)
    };
    vec![
        Field::new("boundary", POS_IN, Per::Boundary, n, 16).sorted(),
        pos,
        vel,
    ]
}

/// The sampled positions with their motion groups, before the boundary sort.
pub fn init(ctx: &GpuContext, setup: &Setup, fields: &Fields) {
    let pos: Vec<[f32; 4]> = setup
        .boundary_positions
        .iter()
        .zip(&setup.boundary_group)
        .map(|(p, &g)| vec4(*p, g as f32))
        .collect();
    ctx.queue
        .write_buffer(fields.buffer(POS_IN), 0, bytemuck::cast_slice(&pos));
}

/// The Akinci volumes of the sorted boundary into `POS` (one submission).
pub fn compute_volumes(ctx: &GpuContext, params: &wgpu::Buffer, fields: &Fields) {
    let n = fields.field(POS).entries as u32;
    if n == 0 {
        return;
    }
    let pipeline = shaders::pipeline(ctx, "akinci2012_volume", "main");
    let bg = buffers::bind(
        ctx,
        &pipeline,
        "akinci2012_volume",
        &[
            (0, params),
            (1, fields.buffer(POS_IN)),
            (2, fields.buffer(crate::sim::grid::BOUNDARY_GRID.cell_start)),
            (3, fields.buffer(POS)),
        ],
    );
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bg, &[]);
        pass.dispatch_workgroups(crate::gpu::groups(n), 1, 1);
    }
    ctx.queue.submit([encoder.finish()]);
}
