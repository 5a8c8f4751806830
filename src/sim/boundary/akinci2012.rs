//! Boundary particles after Akinci, Ihmsen, Akinci, Solenthaler, Teschner, "Versatile
//! rigid-fluid coupling for incompressible SPH", ACM TOG 31(4), 2012, doi 10.1145/2185520.2185558.
//! Static walls sampled with one layer of particles; each carries the volume
//! V_b = 1 / sum_k W_bk (eq. 4), so that psi_b = rho0 V_b stands in for the missing fluid.
//! Sorted once into its own cell grid at setup. Shader: akinci2012_volume.wgsl;
//! CPU reference: src/cpu/akinci2012.rs.

use crate::gpu::{buffers, groups, shaders, timing::StageTimer, GpuContext};
use crate::sim::grid::{CellGrid, GridPipelines};
use crate::sim::state::Persistent;

/// Static boundary particles in cell order: xyz position (m), w = V_b (m^3).
pub struct Akinci2012Boundary {
    pub n: u32,
    pub pos: wgpu::Buffer,
    pub cell_start: wgpu::Buffer,
    /// With heat: the wall temperature per particle (K), <= 0 for an insulated wall.
    pub temperature: Option<wgpu::Buffer>,
}

impl Akinci2012Boundary {
    /// Sorts the boundary particles (and their wall temperatures, with heat) into the grid and
    /// computes their volumes (one submission).
    pub fn new(
        ctx: &GpuContext,
        grid: &GridPipelines,
        params: &wgpu::Buffer,
        cells: u32,
        positions: &[[f32; 4]],
        temperature: Option<&[f32]>,
    ) -> Akinci2012Boundary {
        let n = positions.len() as u32;
        let raw = Persistent {
            name: "boundary.pos",
            main: buffers::storage(ctx, "boundary.pos (unsorted)", positions),
            sorted: buffers::storage_zeroed(ctx, "boundary.pos (sorted)", n as u64 * 16),
            stride: 16,
        };
        let pos = buffers::storage_zeroed(ctx, "boundary.pos", n as u64 * 16);
        let temperature = temperature
            .map(|t| Persistent::new(ctx, "boundary.temperature", bytemuck::cast_slice(t), 4));
        let mut fields = vec![&raw];
        fields.extend(temperature.as_ref());
        let cells_grid = CellGrid::new(ctx, grid, params, cells, n, &raw.main, &fields);
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        let mut timer = StageTimer::disabled(ctx);
        cells_grid.encode_sort(&mut encoder, grid, &mut timer);
        if n > 0 {
            let pipeline = shaders::pipeline(ctx, "akinci2012_volume", "main");
            let bg = buffers::bind(
                ctx,
                &pipeline,
                "akinci2012_volume",
                &[
                    (0, params),
                    (1, &raw.main),
                    (2, &cells_grid.cell_start),
                    (3, &pos),
                ],
            );
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &bg, &[]);
            pass.dispatch_workgroups(groups(n), 1, 1);
        }
        ctx.queue.submit([encoder.finish()]);
        Akinci2012Boundary {
            n,
            pos,
            cell_start: cells_grid.cell_start.clone(),
            temperature: temperature.map(|t| t.main),
        }
    }
}
