//! Heat sources (a Gaussian arc on the free surface, the Goldak double ellipsoid) and surface
//! losses (convection, radiation), added to the specific enthalpy before conduction
//! (enthalpy_sources.wgsl). Built when a scene has either. CPU reference:
//! src/cpu/enthalpy_sources.rs.

use super::enthalpy::{ENTHALPY, NAME, THERMAL};
use crate::gpu::{buffers, shaders, GpuContext};
use crate::scene::Setup;
use crate::sim::encoding::Encoding;
use crate::sim::fields::{Field, Fields, Per};
use crate::sim::params::vec4;
use crate::sim::{boundary, grid, state};
use bytemuck::{Pod, Zeroable};

/// The sources as the GPU takes them (GpuHeatSource), at least one (a binding holds at least
/// one; HeatParams::sources counts the real ones).
pub const SOURCES: &str = "heat.sources";
/// Per particle: (power taken in W or W/m, 1 on the free surface), of the last step.
pub const POWER: &str = "heat.power";

/// shaders/enthalpy_sources.wgsl `HeatParams`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct HeatParams {
    pub time: f32,
    pub sources: u32,
    pub convection: f32,
    pub emissivity: f32,
    pub ambient: f32,
    pub pad: [f32; 3],
}

/// shaders/enthalpy_sources.wgsl `HeatSource`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct GpuHeatSource {
    pub position: [f32; 4],
    pub velocity: [f32; 4],
    pub direction: [f32; 4],
    pub p0: [f32; 4],
    pub p1: [f32; 4],
}

pub struct HeatSources {
    pipeline: wgpu::ComputePipeline,
    bind_group: wgpu::BindGroup,
    params: HeatParams,
    uniform: wgpu::Buffer,
}

fn gpu_sources(setup: &Setup) -> Vec<GpuHeatSource> {
    let t = setup.thermal.as_ref().expect("a scene with heat");
    let mut list: Vec<GpuHeatSource> = t
        .sources
        .iter()
        .map(|s| {
            let p = s.params.map(|v| v as f32);
            GpuHeatSource {
                position: vec4(s.position, 0.0),
                velocity: vec4(s.velocity, 0.0),
                direction: vec4(s.direction, s.kind as f32),
                p0: [p[0], p[1], p[2], p[3]],
                p1: [p[4], p[5], p[6], 0.0],
            }
        })
        .collect();
    if list.is_empty() {
        list.push(GpuHeatSource::zeroed());
    }
    list
}

impl HeatSources {
    pub fn fields(setup: &Setup) -> Vec<Field> {
        let sources = gpu_sources(setup).len() as u64;
        let n = setup.fluid_positions.len() as u64;
        vec![
            Field::new(NAME, SOURCES, Per::Other, sources, 80),
            Field::new(NAME, POWER, Per::Fluid, n, 8),
        ]
    }

    pub fn init(ctx: &GpuContext, setup: &Setup, fields: &Fields) {
        ctx.queue.write_buffer(
            fields.buffer(SOURCES),
            0,
            bytemuck::cast_slice(&gpu_sources(setup)),
        );
    }

    pub fn new(
        ctx: &GpuContext,
        params: &wgpu::Buffer,
        fields: &Fields,
        setup: &Setup,
    ) -> HeatSources {
        let heat = setup.scene.heat.as_ref().expect("a scene with heat");
        let t = setup.thermal.as_ref().expect("a scene with heat");
        let f = |name: &str| fields.buffer(name);
        let hp = HeatParams {
            time: 0.0,
            sources: t.sources.len() as u32,
            convection: heat.convection as f32,
            emissivity: heat.emissivity as f32,
            ambient: heat.ambient as f32,
            pad: [0.0; 3],
        };
        let uniform = buffers::uniform(ctx, "enthalpy.heat_params", &hp);
        let pipeline = shaders::pipeline(ctx, "enthalpy_sources", "main");
        let bind_group = buffers::bind(
            ctx,
            &pipeline,
            "enthalpy.sources",
            &[
                (0, params),
                (1, &uniform),
                (2, f(SOURCES)),
                (3, f(state::POS)),
                (4, f(state::RHO)),
                (5, f(grid::NBRS)),
                (6, f(grid::NBR_COUNT)),
                (7, f(boundary::akinci2012::POS)),
                (8, f(THERMAL)),
                (9, f(ENTHALPY)),
                (10, f(POWER)),
                (11, f(grid::NBRS)),
            ],
        );
        HeatSources {
            pipeline,
            bind_group,
            params: hp,
            uniform,
        }
    }

    /// h += dt P / m at the sources' places at the step's start (they move).
    pub fn encode(&mut self, e: &mut Encoding, n: u32) {
        self.params.time = e.time as f32;
        e.ctx
            .queue
            .write_buffer(&self.uniform, 0, bytemuck::bytes_of(&self.params));
        e.dispatch("enthalpy.sources", &self.pipeline, &self.bind_group, n);
    }
}
