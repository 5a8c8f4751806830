//! The seed's volume contraction (section 3.3): with constant particle mass a particle of rest
//! density rho0_i stands for the volume m / rho0_i; taken as a cube (a square in 2D) of edge
//! 2 R_i with h_i = 4 R_i, its support radius is h_i = h (rho0_ref / rho0_i)^(1/d), h = 4R at
//! the rest density rho0_ref the particles are sampled at. Purely geometric: a lone droplet or
//! the free surface needs no special case and no cap on the radius.
//! `[volume_contraction] method = "geometric"`: the rest density follows a program
//! rho0(t) = factor(t) rho0_ref (`rest_density_scale`), or with [heat] the fluid material's
//! density table rho0(T). The stage writes h_i into pos.w after each step
//! (shaders/volume_contraction_geometric.wgsl) for the next one: from the program at that
//! step's end (taken as long as this one), or from each particle's temperature at this step's
//! end; every pair pass then takes the pair's kernel of the mean radius and each particle's own
//! rest density (shaders/shared/particles.wgsl).
//! CPU twin: src/cpu/volume_contraction.rs.

use super::{
    check_program, next_rate, report_support_max, status_field, REST_RATE, STATUS,
    SUPPORT_MAX_COLUMN,
};
use crate::cpu::volume_contraction::geometric_support;
use crate::error::{GpuError, SceneError};
use crate::gpu::buffers::{self, Part, Readout};
use crate::gpu::GpuContext;
use crate::scene::{methods, table_at, Check, HeatSolver, Property, Setup};
use crate::sim::encoding::Encoding;
use crate::sim::fields::{Field, Fields, Per, View, ViewValue};
use crate::sim::params::vec4;
use crate::sim::schedule::{Build, Method, Registration, Slot, Stage};
use crate::sim::state;
use crate::sim::stats::StepReport;
use crate::sim::thermal::enthalpy;
use bytemuck::{Pod, Zeroable};

pub const REGISTRATION: Registration = Registration {
    category: Some(("volume_contraction", "geometric")),
    plan,
};

const NAME: &str = "volume_contraction.geometric";
/// The output of each particle's rest density rho0_i (kg/m^3; frames, probes, pictures).
pub const REST_DENSITY: &str = "rest_density";
/// rho0 (kg/m^3) per row of the heat stage's enthalpy tables (0 on their header rows), for
/// rho0(T).
pub const DENSITY_ROWS: &str = "volume_contraction.density_rows";

/// `[volume_contraction]` with `method = "geometric"`.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Settings {
    #[serde(rename = "method")]
    _method: String,
    /// rho0(t) / rho0_ref as rows [time (s), factor]: times >= 0 and strictly increasing,
    /// factors > 0, 1 at t = 0; linear between rows, held beyond them. Default: none, rho0(T)
    /// from the fluid material's density table (with [heat]).
    rest_density_scale: Option<Vec<[f64; 2]>>,
}

fn plan(setup: &Setup) -> Result<Option<Box<dyn Method>>, SceneError> {
    let Some(settings) = methods::settings::<Settings>(setup, "volume_contraction", "geometric")?
    else {
        return Ok(None);
    };
    let c = Check { file: &setup.file };
    let key = "volume_contraction.rest_density_scale";
    let tables: Vec<&str> = setup
        .scene
        .fluids
        .iter()
        .map(|f| f.material.as_str())
        .filter(|m| matches!(setup.scene.materials[*m].density, Property::Table(_)))
        .collect();
    let source = match (settings.rest_density_scale, tables.first()) {
        (Some(_), Some(m)) => {
            return c.fail(
                key,
                format!(
                    "a program and the density table of `{m}` both set the rest density; \
                     keep one"
                ),
            )
        }
        (None, None) => {
            return c.fail(
                key,
                "missing: the rest density's program rho0(t) as rows [time (s), factor of the \
                 material's density], or with [heat] a density table over temperature in the \
                 fluid's material",
            )
        }
        (Some(rows), None) => {
            check_program(&c, key, &rows)?;
            Source::Program(rows)
        }
        (None, Some(_)) => Source::Temperature,
    };
    // the smallest and largest rest densities the program or the tables give
    let values: Vec<f64> = match &source {
        Source::Program(rows) => rows.iter().map(|r| setup.rest_density * r[1]).collect(),
        Source::Temperature => tables
            .iter()
            .flat_map(|m| match &setup.scene.materials[*m].density {
                Property::Table(rows) => rows.iter().map(|r| r[1]).collect(),
                Property::Constant(v) => vec![*v],
            })
            .collect(),
    };
    let rho_min = values.iter().copied().fold(f64::INFINITY, f64::min);
    let rho_max = values.iter().copied().fold(0.0, f64::max);
    // the explicit heat step shrinks with the square of the smallest radius
    let h_min = geometric_support(setup.h, setup.rest_density, rho_max, setup.dim).min(setup.h);
    let dt_limit = match (&setup.scene.heat, &setup.thermal) {
        (Some(heat), Some(t)) if heat.solver == HeatSolver::Explicit => {
            t.dt_limit * (h_min / setup.h).powi(2)
        }
        _ => f64::INFINITY,
    };
    Ok(Some(Box::new(Geometric {
        h: setup.h,
        dim: setup.dim,
        support_max: geometric_support(setup.h, setup.rest_density, rho_min, setup.dim),
        dt_limit,
        source,
    })))
}

/// Where the rest density comes from.
#[derive(Clone, Debug)]
enum Source {
    /// rho0(t) / rho0_ref as rows [time (s), factor].
    Program(Vec<[f64; 2]>),
    /// rho0(T) of the fluid's material, per particle from its enthalpy.
    Temperature,
}

/// The geometric support radius as a scene sets it.
#[derive(Clone, Debug)]
pub struct Geometric {
    /// h = 4R at rho0_ref (m).
    h: f64,
    dim: u32,
    /// The largest support radius the program or the tables give (m).
    support_max: f64,
    /// With explicit heat: its stable step at the smallest radius (s).
    dt_limit: f64,
    source: Source,
}

impl Geometric {
    /// Every particle's support radius (m) for a step that ends at `t` (s): the program's;
    /// h at the start with rho0(T) (every fluid body starts at rho0_ref).
    fn support_at(&self, t: f64) -> f64 {
        match &self.source {
            Source::Program(rows) => geometric_support(self.h, 1.0, table_at(rows, t), self.dim),
            Source::Temperature => self.h,
        }
    }
}

/// Keep in sync with `Program` in shaders/volume_contraction_geometric.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
struct ProgramParams {
    support: f32,
    rate: f32,
    _pad: [f32; 2],
}

impl Method for Geometric {
    fn name(&self) -> &'static str {
        NAME
    }

    fn slots(&self) -> &'static [Slot] {
        &[Slot::Advanced]
    }

    fn describe(&self) -> String {
        let source = match &self.source {
            Source::Program(rows) => {
                let factors = rows.iter().map(|r| r[1]);
                let (lo, hi) =
                    factors.fold((f64::INFINITY, 0.0f64), |(a, b), f| (a.min(f), b.max(f)));
                format!(
                    "rest density program of {} rows, {lo}-{hi} times the material's",
                    rows.len()
                )
            }
            Source::Temperature => "rest density rho0(T) from the material's table".into(),
        };
        format!(
            "volume contraction: geometric support radius (the seed), {source}; support \
             radius up to {:.4e} m",
            self.support_max
        )
    }

    fn shaders(&self) -> &'static [&'static str] {
        &["volume_contraction_geometric"]
    }

    fn views(&self, setup: &Setup) -> Vec<View> {
        vec![
            super::support_view(),
            View {
                name: REST_DENSITY,
                value: ViewValue::RestDensity {
                    field: state::POS,
                    scale: (setup.rest_density * setup.h.powi(setup.dim as i32)) as f32,
                    dim: setup.dim,
                },
            },
        ]
    }

    fn fields(&self, setup: &Setup) -> Vec<Field> {
        let n = setup.fluid_positions.len() as u64;
        let mut out = vec![
            Field::new(NAME, REST_RATE, Per::Fluid, n, 4).sorted(),
            status_field(NAME),
        ];
        if let (Source::Temperature, Some(t)) = (&self.source, &setup.thermal) {
            let rows = t.tables.len() + t.tables.iter().map(|r| r.rows.len()).sum::<usize>();
            out.push(Field::new(NAME, DENSITY_ROWS, Per::Other, rows as u64, 4));
        }
        out
    }

    fn columns(&self, _setup: &Setup) -> Vec<&'static str> {
        vec![SUPPORT_MAX_COLUMN]
    }

    fn support_radius_max(&self) -> Option<f64> {
        Some(self.support_max)
    }

    fn dt_limit(&self) -> f64 {
        self.dt_limit
    }

    /// The support radius of the first step into pos.w; rho0 per table row.
    fn init(&self, ctx: &GpuContext, setup: &Setup, fields: &Fields) {
        let h = self.support_at(setup.first_dt()) as f32;
        let pos: Vec<[f32; 4]> = setup.fluid_positions.iter().map(|p| vec4(*p, h)).collect();
        ctx.queue
            .write_buffer(fields.buffer(state::POS), 0, bytemuck::cast_slice(&pos));
        if let (Source::Temperature, Some(t)) = (&self.source, &setup.thermal) {
            // the header rows first, as the enthalpy tables (heat.table)
            let mut rho = vec![0f32; t.tables.len()];
            for table in &t.tables {
                rho.extend(table.density.iter().map(|&v| v as f32));
            }
            ctx.queue
                .write_buffer(fields.buffer(DENSITY_ROWS), 0, bytemuck::cast_slice(&rho));
        }
    }

    fn build(&self, b: &mut Build) -> Box<dyn Stage> {
        let uniform = buffers::uniform(
            b.ctx,
            "volume_contraction.geometric.program",
            &ProgramParams {
                support: self.h as f32,
                rate: 0.0,
                _pad: [0.0; 2],
            },
        );
        let f = |name: &str| b.fields.buffer(name);
        let (pipeline, bind_group) = match self.source {
            Source::Program(_) => buffers::entry_pass(
                b.ctx,
                "volume_contraction_geometric",
                "from_program",
                &[
                    (0, b.params),
                    (1, &uniform),
                    (2, f(state::POS)),
                    (7, f(REST_RATE)),
                    (8, f(STATUS)),
                ],
                &[0, 1, 2, 7, 8],
            ),
            Source::Temperature => buffers::entry_pass(
                b.ctx,
                "volume_contraction_geometric",
                "from_temperature",
                &[
                    (0, b.params),
                    (2, f(state::POS)),
                    (3, f(enthalpy::TABLE)),
                    (4, f(DENSITY_ROWS)),
                    (5, f(enthalpy::ENTHALPY)),
                    (6, f(enthalpy::TAG)),
                    (7, f(REST_RATE)),
                    (8, f(STATUS)),
                    (9, f(enthalpy::THERMAL)),
                ],
                &[0, 2, 3, 4, 5, 6, 7, 8, 9],
            ),
        };
        Box::new(GeometricStage {
            status: b.readback.add(f(STATUS), 2),
            status_buffer: f(STATUS).clone(),
            method: self.clone(),
            uniform,
            pipeline,
            bind_group,
            n: b.fields.field(state::POS).entries as u32,
        })
    }
}

pub struct GeometricStage {
    method: Geometric,
    status_buffer: wgpu::Buffer,
    status: Part<u32>,
    uniform: wgpu::Buffer,
    pipeline: wgpu::ComputePipeline,
    bind_group: wgpu::BindGroup,
    n: u32,
}

impl Stage for GeometricStage {
    /// The support radii of the next step: from the program at its end (about one step of
    /// this length later), or from the temperatures at this step's end.
    fn encode(&mut self, _slot: Slot, e: &mut Encoding) -> Result<(), GpuError> {
        if let Source::Program(rows) = &self.method.source {
            // the radius at the next step's end
            e.ctx.queue.write_buffer(
                &self.uniform,
                0,
                bytemuck::bytes_of(&ProgramParams {
                    support: self.method.support_at(e.time + 2.0 * e.dt) as f32,
                    rate: next_rate(rows, e.time, e.dt) as f32,
                    _pad: [0.0; 2],
                }),
            );
        }
        e.encoder().clear_buffer(&self.status_buffer, 0, None);
        e.dispatch(
            "volume_contraction.geometric",
            &self.pipeline,
            &self.bind_group,
            self.n,
        );
        Ok(())
    }

    /// The next step's largest radius as a column.
    fn finish(&mut self, read: &Readout, report: &mut StepReport) -> Result<(), String> {
        report_support_max(&read.get(self.status), report);
        Ok(())
    }
}
