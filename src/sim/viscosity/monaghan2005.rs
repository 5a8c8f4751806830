//! Explicit SPH viscosity: Monaghan, "Smoothed particle hydrodynamics", Rep. Prog. Phys. 68
//! (2005), doi 10.1088/0034-4885/68/8/R01; the Laplacian
//! (lap v)_i = 2(d+2) sum_j (m_j/rho_j) (v_ij . x_ij) / (|x_ij|^2 + 0.01 h^2) grad W_ij
//! that Weiler et al. 2018 make implicit, here applied explicitly with nu = mu / rho0: one nu
//! (`viscosity.monaghan2005`), or with [heat] each particle's mu(T) from its material's table
//! (`viscosity.nu_of_temperature`, then `viscosity.monaghan2005` with the pair mean of nu).
//! The baseline for small viscosities; shader viscosity_monaghan2005.wgsl; CPU reference
//! src/cpu/viscosity.rs.

use crate::gpu::{buffers, groups, shaders, timing::StageTimer, GpuContext};
use crate::sim::grid::NeighbourLists;
use crate::sim::state::FluidState;

/// mu(T): the tables and the per-particle nu.
pub struct ViscosityTables<'a> {
    /// The enthalpy tables (shaders/shared/enthalpy.wgsl).
    pub table: &'a wgpu::Buffer,
    /// The dynamic viscosity per table row.
    pub viscosity_rows: &'a wgpu::Buffer,
}

pub struct Monaghan2005Viscosity {
    pipeline: wgpu::ComputePipeline,
    bind_group: wgpu::BindGroup,
    /// With mu(T): the pass that takes nu of each particle first.
    nu_pass: Option<(wgpu::ComputePipeline, wgpu::BindGroup)>,
    n: u32,
    _keep: Option<wgpu::Buffer>,
}

impl Monaghan2005Viscosity {
    pub fn new(
        ctx: &GpuContext,
        params: &wgpu::Buffer,
        fluid: &FluidState,
        lists: &NeighbourLists,
        tables: Option<ViscosityTables>,
    ) -> Self {
        let common = [
            (0, params),
            (1, &fluid.pos.main),
            (2, &fluid.vel.main),
            (3, &fluid.rho),
            (4, &lists.nbrs),
            (5, &lists.nbr_count),
            (6, &fluid.accel),
        ];
        let Some(tables) = tables else {
            let pipeline = shaders::pipeline(ctx, "viscosity_monaghan2005", "main");
            let bind_group = buffers::bind(ctx, &pipeline, "viscosity_monaghan2005", &common);
            return Monaghan2005Viscosity {
                pipeline,
                bind_group,
                nu_pass: None,
                n: fluid.n,
                _keep: None,
            };
        };
        let t = fluid
            .thermal
            .as_ref()
            .expect("mu(T) needs the thermal state");
        let nu = buffers::storage_zeroed(ctx, "viscosity.nu", fluid.n as u64 * 4);
        let nu_p = shaders::pipeline(ctx, "viscosity_monaghan2005", "nu_of_temperature");
        let nu_bg = buffers::bind(
            ctx,
            &nu_p,
            "viscosity.nu_of_temperature",
            &[
                (0, params),
                (7, tables.table),
                (8, tables.viscosity_rows),
                (9, &t.enthalpy.main),
                (10, &t.tag.main),
                (11, &nu),
            ],
        );
        let pipeline = shaders::pipeline(ctx, "viscosity_monaghan2005", "main_nu");
        let mut entries = common.to_vec();
        entries.push((11, &nu));
        let bind_group = buffers::bind(ctx, &pipeline, "viscosity_monaghan2005.nu", &entries);
        Monaghan2005Viscosity {
            pipeline,
            bind_group,
            nu_pass: Some((nu_p, nu_bg)),
            n: fluid.n,
            _keep: Some(nu),
        }
    }

    /// Adds the viscous acceleration to `accel`.
    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder, timer: &mut StageTimer) {
        if let Some((p, bg)) = &self.nu_pass {
            let mut pass = timer.pass(encoder, "viscosity.nu_of_temperature");
            pass.set_pipeline(p);
            pass.set_bind_group(0, bg, &[]);
            pass.dispatch_workgroups(groups(self.n), 1, 1);
        }
        let mut pass = timer.pass(encoder, "viscosity.monaghan2005");
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.dispatch_workgroups(groups(self.n), 1, 1);
    }
}
