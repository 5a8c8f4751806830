//! Heat conduction in specific enthalpy (Jeske et al. 2022, "Quantitative evaluation of SPH in
//! TIG spot welding", Comput. Part. Mech., doi 10.1007/s40571-022-00465-x), with the
//! pairwise-conservative Cleary & Monaghan 1999 Laplacian and the harmonic mean of the
//! conductivities; explicit (forward Euler), its step capped at the stable limit by the host.
//! Per step, after advection: `enthalpy.conduction` updates h from the temperatures at the end
//! of the last step, then `enthalpy.temperature` takes T, lambda and the liquid fraction from
//! the new h by the material's enthalpy table, with the thermal statistics.
//! Shaders: enthalpy_conduction.wgsl, enthalpy_temperature.wgsl; CPU reference:
//! src/cpu/enthalpy.rs.

use crate::gpu::{buffers, groups, shaders, timing::StageTimer, GpuContext};
use crate::scene::EnthalpyTable;
use crate::sim::boundary::akinci2012::Akinci2012Boundary;
use crate::sim::grid::NeighbourLists;
use crate::sim::state::FluidState;
use bytemuck::{Pod, Zeroable};

/// shaders/enthalpy_temperature.wgsl `ThermalCount`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct ThermalCount {
    pub rows: u32,
    pub groups: u32,
    pub pad: [u32; 2],
}

/// The thermal statistics of a step, as the GPU reduces them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ThermalStats {
    pub t_min: f64,
    pub t_max: f64,
    pub t_mean: f64,
    /// Total enthalpy sum m h (J, relative to 293.15 K).
    pub enthalpy: f64,
    /// Mean liquid fraction.
    pub liquid_fraction: f64,
}

pub struct Enthalpy {
    n: u32,
    mass: f64,
    conduction: (wgpu::ComputePipeline, wgpu::BindGroup),
    temperature: (wgpu::ComputePipeline, wgpu::BindGroup),
    reduce: (wgpu::ComputePipeline, wgpu::BindGroup),
    /// The reduced statistics: 32 bytes.
    pub totals: wgpu::Buffer,
    _keep: Vec<wgpu::Buffer>,
}

impl Enthalpy {
    pub fn new(
        ctx: &GpuContext,
        params: &wgpu::Buffer,
        fluid: &FluidState,
        lists: &NeighbourLists,
        boundary: &Akinci2012Boundary,
        table: &EnthalpyTable,
        mass: f64,
    ) -> Enthalpy {
        let t = fluid.thermal.as_ref().expect("a fluid with thermal state");
        let btemp = boundary
            .temperature
            .clone()
            .expect("boundary temperatures with heat");
        let rows: Vec<[f32; 4]> = table.rows.iter().map(|r| r.map(|v| v as f32)).collect();
        let table_buf = buffers::storage(ctx, "enthalpy.table", &rows);
        let wg = groups(fluid.n);
        let count = buffers::uniform(
            ctx,
            "enthalpy.count",
            &ThermalCount {
                rows: rows.len() as u32,
                groups: wg,
                pad: [0; 2],
            },
        );
        let partials = buffers::storage_zeroed(ctx, "enthalpy.partials", wg as u64 * 32);
        let totals = buffers::storage_zeroed(ctx, "enthalpy.totals", 32);
        let conduction = shaders::pipeline(ctx, "enthalpy_conduction", "main");
        let conduction_bg = buffers::bind(
            ctx,
            &conduction,
            "enthalpy.conduction",
            &[
                (0, params),
                (1, &fluid.pos.main),
                (2, &fluid.rho),
                (3, &lists.nbrs),
                (4, &lists.nbr_count),
                (5, &t.state.main),
                (6, &boundary.pos),
                (7, &btemp),
                (8, &t.enthalpy.main),
            ],
        );
        let temperature = shaders::pipeline(ctx, "enthalpy_temperature", "temperature");
        let temperature_bg = buffers::bind(
            ctx,
            &temperature,
            "enthalpy.temperature",
            &[
                (0, params),
                (1, &count),
                (2, &table_buf),
                (3, &t.enthalpy.main),
                (4, &t.held.main),
                (5, &t.state.main),
                (6, &partials),
            ],
        );
        let reduce = shaders::pipeline(ctx, "enthalpy_temperature", "reduce");
        let reduce_bg = buffers::bind(
            ctx,
            &reduce,
            "enthalpy.reduce",
            &[(1, &count), (6, &partials), (7, &totals)],
        );
        Enthalpy {
            n: fluid.n,
            mass,
            conduction: (conduction, conduction_bg),
            temperature: (temperature, temperature_bg),
            reduce: (reduce, reduce_bg),
            totals,
            _keep: vec![table_buf, count, partials, btemp],
        }
    }

    /// h += dt / rho div(lambda grad T), from the temperatures of the last step's end.
    pub fn encode_conduction(&self, encoder: &mut wgpu::CommandEncoder, timer: &mut StageTimer) {
        let mut pass = timer.pass(encoder, "enthalpy.conduction");
        pass.set_pipeline(&self.conduction.0);
        pass.set_bind_group(0, &self.conduction.1, &[]);
        pass.dispatch_workgroups(groups(self.n), 1, 1);
    }

    /// T, lambda, liquid fraction from h, and the reduced statistics in `totals`.
    pub fn encode_temperature(&self, encoder: &mut wgpu::CommandEncoder, timer: &mut StageTimer) {
        let mut pass = timer.pass(encoder, "enthalpy.temperature");
        pass.set_pipeline(&self.temperature.0);
        pass.set_bind_group(0, &self.temperature.1, &[]);
        pass.dispatch_workgroups(groups(self.n), 1, 1);
        pass.set_pipeline(&self.reduce.0);
        pass.set_bind_group(0, &self.reduce.1, &[]);
        pass.dispatch_workgroups(1, 1, 1);
    }

    /// The statistics from the 32 bytes of `totals`.
    pub fn stats(&self, bytes: &[u8]) -> ThermalStats {
        let v: [f32; 8] = bytemuck::pod_read_unaligned(&bytes[..32]);
        let n = self.n.max(1) as f64;
        ThermalStats {
            t_min: v[0] as f64,
            t_max: v[1] as f64,
            t_mean: v[2] as f64 / n,
            enthalpy: v[3] as f64 * self.mass,
            liquid_fraction: v[4] as f64 / n,
        }
    }
}
