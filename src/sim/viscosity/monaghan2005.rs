//! Explicit SPH viscosity: Monaghan, "Smoothed particle hydrodynamics", Rep. Prog. Phys. 68
//! (2005), doi 10.1088/0034-4885/68/8/R01; the Laplacian
//! (lap v)_i = 2(d+2) sum_j (m_j/rho_j) (v_ij . x_ij) / (|x_ij|^2 + 0.01 h^2) grad W_ij
//! that Weiler et al. 2018 make implicit, here applied explicitly with nu = mu / rho0.
//! The baseline for small viscosities; shader viscosity_monaghan2005.wgsl.

use crate::gpu::{buffers, groups, shaders, timing::StageTimer, GpuContext};
use crate::sim::grid::NeighbourLists;
use crate::sim::state::FluidState;

pub struct Monaghan2005Viscosity {
    pipeline: wgpu::ComputePipeline,
    bind_group: wgpu::BindGroup,
    n: u32,
}

impl Monaghan2005Viscosity {
    pub fn new(
        ctx: &GpuContext,
        params: &wgpu::Buffer,
        fluid: &FluidState,
        lists: &NeighbourLists,
    ) -> Self {
        let pipeline = shaders::pipeline(ctx, "viscosity_monaghan2005", "main");
        let bind_group = buffers::bind(
            ctx,
            &pipeline,
            "viscosity_monaghan2005",
            &[
                (0, params),
                (1, &fluid.pos.main),
                (2, &fluid.vel.main),
                (3, &fluid.rho),
                (4, &lists.nbrs),
                (5, &lists.nbr_count),
                (6, &fluid.accel),
            ],
        );
        Monaghan2005Viscosity {
            pipeline,
            bind_group,
            n: fluid.n,
        }
    }

    /// Adds the viscous acceleration to `accel`.
    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder, timer: &mut StageTimer) {
        let mut pass = timer.pass(encoder, "viscosity.monaghan2005");
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.dispatch_workgroups(groups(self.n), 1, 1);
    }
}
