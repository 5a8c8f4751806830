//! Symplectic Euler, the simulation's own passes: v* = v + dt (g + a) with the non-pressure
//! accelerations (integrate_velocity.wgsl, the start of the `Integrate` slot), and x += dt v
//! with the step's statistics per workgroup and their reduction (advect.wgsl,
//! stats_reduce.wgsl, the end of the `Advect` slot). CPU reference: src/cpu/advect.rs.

use super::fields::{Field, Fields, Per};
use super::state;
use super::stats::GpuStats;
use crate::gpu::{buffers, groups, shaders, GpuContext};

/// Per workgroup of the advection: its statistics.
pub const PARTIALS: &str = "step.stats_partials";
/// The step's statistics (GpuStats).
pub const STATS: &str = "step.stats";

const STATS_BYTES: u64 = std::mem::size_of::<GpuStats>() as u64;

pub fn fields(n: u64) -> Vec<Field> {
    vec![
        Field::new(
            "integrate",
            PARTIALS,
            Per::Other,
            groups(n as u32) as u64,
            STATS_BYTES,
        ),
        Field::new("integrate", STATS, Per::Other, 1, STATS_BYTES),
    ]
}

pub struct Integrator {
    integrate: (wgpu::ComputePipeline, wgpu::BindGroup),
    advect: (wgpu::ComputePipeline, wgpu::BindGroup),
    reduce: (wgpu::ComputePipeline, wgpu::BindGroup),
    accel: wgpu::Buffer,
    n: u32,
}

impl Integrator {
    pub fn new(ctx: &GpuContext, params: &wgpu::Buffer, fields: &Fields) -> Integrator {
        let f = |name: &str| fields.buffer(name);
        let integrate_p = shaders::pipeline(ctx, "integrate_velocity", "main");
        let integrate_bg = buffers::bind(
            ctx,
            &integrate_p,
            "integrate_velocity",
            &[(0, params), (1, f(state::ACCEL)), (2, f(state::VEL))],
        );
        let advect_p = shaders::pipeline(ctx, "advect", "main");
        let advect_bg = buffers::bind(
            ctx,
            &advect_p,
            "advect",
            &[
                (0, params),
                (1, f(state::VEL)),
                (2, f(state::RHO)),
                (3, f(state::IDS)),
                (4, f(state::POS)),
                (5, f(PARTIALS)),
            ],
        );
        let reduce_p = shaders::pipeline(ctx, "stats_reduce", "main");
        let reduce_bg = buffers::bind(
            ctx,
            &reduce_p,
            "stats_reduce",
            &[(0, params), (1, f(PARTIALS)), (2, f(STATS))],
        );
        Integrator {
            integrate: (integrate_p, integrate_bg),
            advect: (advect_p, advect_bg),
            reduce: (reduce_p, reduce_bg),
            accel: f(state::ACCEL).clone(),
            n: fields.field(state::POS).entries as u32,
        }
    }

    /// Before the `Forces` slot: no non-pressure acceleration yet.
    pub fn clear_accel(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.clear_buffer(&self.accel, 0, None);
    }

    /// v* = v + dt (g + a).
    pub fn encode_integrate(&self, e: &mut super::encoding::Encoding) {
        e.dispatch("integrate", &self.integrate.0, &self.integrate.1, self.n);
    }

    /// x += dt v with the per-workgroup statistics, then their one-workgroup reduction.
    pub fn encode_advect(&self, e: &mut super::encoding::Encoding) {
        let mut pass = e.pass("advect");
        pass.set_pipeline(&self.advect.0);
        pass.set_bind_group(0, &self.advect.1, &[]);
        pass.dispatch_workgroups(groups(self.n), 1, 1);
        pass.set_pipeline(&self.reduce.0);
        pass.set_bind_group(0, &self.reduce.1, &[]);
        pass.dispatch_workgroups(1, 1, 1);
    }
}
