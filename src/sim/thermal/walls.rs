//! Conducting walls (enthalpy_wall.wgsl): boundary particles with a material of their own store
//! heat in their Akinci volume and conduct it with the fluid and among themselves; a wall
//! particle finds its neighbours through the cells of the fluid grid (sorted this step) and of
//! the boundary grid. Built when a scene has a conducting wall.

use super::enthalpy::{ThermalCount, NAME, TABLE, THERMAL, WALL_ENTHALPY, WALL_THERMAL};
use crate::gpu::{buffers, groups, shaders, GpuContext};
use crate::scene::Setup;
use crate::sim::fields::{Field, Fields, Per};
use crate::sim::{boundary, grid, state};

/// Per workgroup of the walls' temperature pass: (T min, T max, 0, sum rho_b V_b h_b), 0.
const PARTIALS: &str = "heat.wall_partials";
/// The same reduced over the walls.
const TOTALS: &str = "heat.wall_totals";

pub struct Walls {
    n: u32,
    conduction: wgpu::ComputePipeline,
    /// Conduction with the start-of-step temperatures (explicit solver).
    conduction_bg: wgpu::BindGroup,
    temperature: (wgpu::ComputePipeline, wgpu::BindGroup),
    /// The statistics' reduction (enthalpy_temperature.wgsl `reduce` over the walls' partials).
    reduce_bg: wgpu::BindGroup,
    totals: wgpu::Buffer,
    /// The bindings every wall pass but the temperature pass shares.
    common: Vec<(u32, wgpu::Buffer)>,
    _count: wgpu::Buffer,
}

impl Walls {
    pub fn fields(setup: &Setup) -> Vec<Field> {
        let wg = groups(setup.boundary_positions.len() as u32) as u64;
        vec![
            Field::new(NAME, PARTIALS, Per::Other, 2 * wg, 16),
            Field::new(NAME, TOTALS, Per::Other, 2, 16),
        ]
    }

    /// `reduce`: the fluid's statistics reduction, which the walls' partials go through too.
    pub fn new(
        ctx: &GpuContext,
        params: &wgpu::Buffer,
        fields: &Fields,
        reduce: &wgpu::ComputePipeline,
    ) -> Walls {
        let f = |name: &str| fields.buffer(name).clone();
        let n = fields.field(WALL_THERMAL).entries as u32;
        let common = vec![
            (0, params.clone()),
            (2, f(TABLE)),
            (3, f(state::POS)),
            (4, f(state::RHO)),
            (5, f(grid::FLUID_GRID.cell_start)),
            (7, f(boundary::akinci2012::POS)),
            (8, f(grid::BOUNDARY_GRID.cell_start)),
        ];
        let conduction = shaders::pipeline(ctx, "enthalpy_wall", "conduction");
        let temperature = shaders::pipeline(ctx, "enthalpy_wall", "temperature");
        let count = buffers::uniform(
            ctx,
            "enthalpy.wall_count",
            &ThermalCount {
                groups: groups(n),
                pad: [0; 3],
            },
        );
        let temperature_bg = buffers::bind(
            ctx,
            &temperature,
            "enthalpy.wall_temperature",
            &[
                (0, params),
                (2, &f(TABLE)),
                (7, &f(boundary::akinci2012::POS)),
                (10, &f(WALL_ENTHALPY)),
                (11, &f(WALL_THERMAL)),
                (14, &f(PARTIALS)),
            ],
        );
        let reduce_bg = buffers::bind(
            ctx,
            reduce,
            "enthalpy.wall_reduce",
            &[(1, &count), (6, &f(PARTIALS)), (7, &f(TOTALS))],
        );
        let conduction_bg = bind(
            ctx,
            &common,
            &conduction,
            "enthalpy.wall_conduction",
            &[
                (6, &f(THERMAL)),
                (9, &f(WALL_THERMAL)),
                (10, &f(WALL_ENTHALPY)),
            ],
        );
        Walls {
            n,
            conduction,
            conduction_bg,
            temperature: (temperature, temperature_bg),
            reduce_bg,
            totals: f(TOTALS),
            common,
            _count: count,
        }
    }

    /// A bind group of a wall pass: the shared bindings and `extra`.
    pub fn bind(
        &self,
        ctx: &GpuContext,
        pipeline: &wgpu::ComputePipeline,
        label: &str,
        extra: &[(u32, &wgpu::Buffer)],
    ) -> wgpu::BindGroup {
        bind(ctx, &self.common, pipeline, label, extra)
    }

    /// Conduction with the fluid's temperatures in `temps` and the walls' in `wall_temps`.
    pub fn conduction_at(
        &self,
        ctx: &GpuContext,
        temps: &wgpu::Buffer,
        wall_temps: &wgpu::Buffer,
        fields: &Fields,
    ) -> wgpu::BindGroup {
        let h = fields.buffer(WALL_ENTHALPY);
        self.bind(
            ctx,
            &self.conduction,
            "enthalpy.wall_conduction",
            &[(6, temps), (9, wall_temps), (10, h)],
        )
    }

    /// The explicit solver's conduction, with the start-of-step temperatures.
    pub fn conduction_bind(&self) -> &wgpu::BindGroup {
        &self.conduction_bg
    }

    /// h_b += dt / rho_b (...) with the temperatures bound in `bg`.
    pub fn encode_conduction(&self, pass: &mut wgpu::ComputePass, bg: &wgpu::BindGroup) {
        pass.set_pipeline(&self.conduction);
        pass.set_bind_group(0, bg, &[]);
        pass.dispatch_workgroups(groups(self.n), 1, 1);
    }

    /// The walls' T, lambda, f from h_b and their statistics.
    pub fn encode_temperature(&self, pass: &mut wgpu::ComputePass, reduce: &wgpu::ComputePipeline) {
        pass.set_pipeline(&self.temperature.0);
        pass.set_bind_group(0, &self.temperature.1, &[]);
        pass.dispatch_workgroups(groups(self.n), 1, 1);
        pass.set_pipeline(reduce);
        pass.set_bind_group(0, &self.reduce_bg, &[]);
        pass.dispatch_workgroups(1, 1, 1);
    }

    /// The reduced statistics: 2 x vec4.
    pub fn totals(&self) -> &wgpu::Buffer {
        &self.totals
    }

    /// Wall particles.
    pub fn n(&self) -> u32 {
        self.n
    }
}

fn bind(
    ctx: &GpuContext,
    common: &[(u32, wgpu::Buffer)],
    pipeline: &wgpu::ComputePipeline,
    label: &str,
    extra: &[(u32, &wgpu::Buffer)],
) -> wgpu::BindGroup {
    let mut entries: Vec<(u32, &wgpu::Buffer)> = common.iter().map(|(k, b)| (*k, b)).collect();
    entries.extend_from_slice(extra);
    buffers::bind(ctx, pipeline, label, &entries)
}
