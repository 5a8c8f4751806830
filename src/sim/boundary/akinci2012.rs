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
    /// With heat: the walls' thermal state.
    pub thermal: Option<WallThermal>,
}

/// The thermal state of the wall particles, in cell order (shaders/shared/thermal.wgsl).
pub struct WallThermal {
    /// (T in K, lambda in W/(m K), liquid fraction, tag) per particle; tag 0 and T = -1:
    /// insulated.
    pub state: wgpu::Buffer,
    /// Specific enthalpy (J/kg) of a conducting wall's particle; 0 for the others.
    pub enthalpy: wgpu::Buffer,
    /// Particles of conducting walls (0: every wall is held or insulated).
    pub conducting: u32,
}

/// The walls' initial thermal state, per particle in scene order: (T, lambda, liquid fraction,
/// tag) and specific enthalpy.
pub struct WallThermalInit {
    pub state: Vec<[f32; 4]>,
    pub enthalpy: Vec<f32>,
}

impl Akinci2012Boundary {
    /// Sorts the boundary particles (and their thermal state, with heat) into the grid and
    /// computes their volumes (one submission).
    pub fn new(
        ctx: &GpuContext,
        grid: &GridPipelines,
        params: &wgpu::Buffer,
        cells: u32,
        positions: &[[f32; 4]],
        thermal: Option<&WallThermalInit>,
    ) -> Akinci2012Boundary {
        let n = positions.len() as u32;
        let raw = Persistent {
            name: "boundary.pos",
            main: buffers::storage(ctx, "boundary.pos (unsorted)", positions),
            sorted: buffers::storage_zeroed(ctx, "boundary.pos (sorted)", n as u64 * 16),
            stride: 16,
        };
        let pos = buffers::storage_zeroed(ctx, "boundary.pos", n as u64 * 16);
        let thermal_fields = thermal.map(|t| {
            [
                Persistent::new(ctx, "boundary.thermal", bytemuck::cast_slice(&t.state), 16),
                Persistent::new(
                    ctx,
                    "boundary.enthalpy",
                    bytemuck::cast_slice(&t.enthalpy),
                    4,
                ),
            ]
        });
        let mut fields = vec![&raw];
        fields.extend(thermal_fields.iter().flatten());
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
            thermal: thermal
                .zip(thermal_fields)
                .map(|(t, [state, enthalpy])| WallThermal {
                    state: state.main,
                    enthalpy: enthalpy.main,
                    conducting: t.state.iter().filter(|s| s[3] as u32 & 1 == 1).count() as u32,
                }),
        }
    }

    /// The conducting walls' enthalpy buffer (wall order), None without conducting walls.
    pub fn conducting_enthalpy(&self) -> Option<&wgpu::Buffer> {
        self.thermal
            .as_ref()
            .filter(|w| w.conducting > 0)
            .map(|w| &w.enthalpy)
    }
}
