//! The freezing surrogate (the seed, section 3.2): particles with liquid fraction 0 are held
//! still (velocity zero before advection), still part of density and pressure as obstacles and
//! still conducting; they move again once they melt. Built with heat when the material has a
//! melting range. Shader: freeze_hold.wgsl.

use crate::gpu::{buffers, groups, shaders, timing::StageTimer, GpuContext};
use crate::sim::state::FluidState;

pub struct Freeze {
    pipeline: wgpu::ComputePipeline,
    bind_group: wgpu::BindGroup,
    n: u32,
}

impl Freeze {
    pub fn new(ctx: &GpuContext, params: &wgpu::Buffer, fluid: &FluidState) -> Freeze {
        let t = fluid.thermal.as_ref().expect("a fluid with thermal state");
        let pipeline = shaders::pipeline(ctx, "freeze_hold", "main");
        let bind_group = buffers::bind(
            ctx,
            &pipeline,
            "freeze.hold",
            &[(0, params), (1, &t.state.main), (2, &fluid.vel.main)],
        );
        Freeze {
            pipeline,
            bind_group,
            n: fluid.n,
        }
    }

    /// Zeroes the velocity of every frozen particle.
    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder, timer: &mut StageTimer) {
        let mut pass = timer.pass(encoder, "freeze.hold");
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.dispatch_workgroups(groups(self.n), 1, 1);
    }
}
