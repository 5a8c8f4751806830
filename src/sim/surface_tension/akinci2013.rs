//! Explicit surface tension and adhesion: Akinci, Akinci, Teschner, "Versatile Surface Tension
//! and Adhesion for SPH Fluids", ACM TOG 32(6), 2013, doi 10.1145/2508363.2508395.
//! `[surface_tension] method = "akinci2013"`: the explicit baseline of the implicit Jeske 2023
//! on the same scenes (`smelt bench stability`). A cohesion kernel between neighbours and a
//! curvature term from the surface normals (shaders/surface_tension_akinci2013.wgsl: `normals`,
//! then `forces`), adhesion to the walls' Akinci particles with the paper's adhesion kernel
//! (`[[boundary]] adhesion`, N/m, its beta taken as the cohesion's from gamma). The model's
//! gamma follows from the material's surface tension by the cohesion's surface energy
//! (cpu::akinci2013::coefficient; the curvature term not counted). One constant surface
//! tension; no step bound of its own.
//! CPU twin: src/cpu/akinci2013.rs.

use crate::cpu::akinci2013::coefficient;
use crate::error::{GpuError, SceneError};
use crate::gpu::{buffers, GpuContext};
use crate::scene::{methods, Check, Setup};
use crate::sim::encoding::Encoding;
use crate::sim::fields::{Field, Fields, Per};
use crate::sim::schedule::{Build, Method, Registration, Slot, Stage};
use crate::sim::{boundary, grid, state};
use bytemuck::{Pod, Zeroable};

pub const REGISTRATION: Registration = Registration {
    category: Some(("surface_tension", "akinci2013")),
    plan,
};

const NAME: &str = "surface_tension.akinci2013";
/// Per fluid particle: the surface normal n_i.
pub const NORMAL: &str = "surface_tension.akinci2013.normal";
/// Per boundary particle: beta of its body (one unread entry without adhesion).
pub const ADHESION: &str = "surface_tension.akinci2013.adhesion";

/// `[surface_tension]` with `method = "akinci2013"`.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Settings {
    #[serde(rename = "method")]
    _method: String,
}

fn plan(setup: &Setup) -> Result<Option<Box<dyn Method>>, SceneError> {
    let Some(Settings { .. }) = methods::settings(setup, "surface_tension", "akinci2013")? else {
        return Ok(None);
    };
    let (gamma, varies) = super::gamma(setup)?;
    if varies {
        let body = &setup.scene.fluids[0];
        return Check { file: &setup.file }.fail(
            format!("materials.{}.surface_tension", body.material),
            "akinci2013 takes one constant surface tension for the fluid; gamma(T) is \
             jeske2023's",
        );
    }
    let model = coefficient(gamma, setup.h, setup.rest_density, setup.dim);
    let adhesion = super::wall_coefficients(setup, model, gamma);
    Ok(Some(Box::new(Akinci2013 {
        gamma,
        model,
        adhesion,
    })))
}

/// The explicit surface tension as a scene sets it.
#[derive(Debug)]
pub struct Akinci2013 {
    /// gamma (N/m).
    gamma: f64,
    /// The model's gamma for it at this resolution.
    model: f64,
    /// Per boundary body: beta.
    adhesion: Vec<f64>,
}

impl Akinci2013 {
    fn adheres(&self) -> bool {
        self.adhesion.iter().any(|&a| a > 0.0)
    }
}

/// Keep in sync with `AkinciParams` in shaders/surface_tension_akinci2013.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
struct AkinciParams {
    gamma: f32,
    adhesion: u32,
    _pad: [f32; 2],
}

impl Method for Akinci2013 {
    fn name(&self) -> &'static str {
        NAME
    }

    fn slots(&self) -> &'static [Slot] {
        &[Slot::Forces]
    }

    fn describe(&self) -> String {
        let walls = match self.adheres() {
            true => "adhesion to the walls with `adhesion`",
            false => "no adhesion",
        };
        format!(
            "surface tension: Akinci 2013 (explicit cohesion and curvature), gamma = {} N/m \
             (model {:.4e}), {walls}",
            self.gamma, self.model
        )
    }

    fn fields(&self, setup: &Setup) -> Vec<Field> {
        let n = setup.fluid_positions.len() as u64;
        let nb = match self.adheres() {
            true => setup.boundary_positions.len() as u64,
            false => 1,
        };
        vec![
            Field::new(NAME, NORMAL, Per::Fluid, n, 16),
            Field::new(NAME, ADHESION, Per::Boundary, nb, 4).sorted(),
        ]
    }

    fn shaders(&self) -> &'static [&'static str] {
        &["surface_tension_akinci2013"]
    }

    /// Each boundary particle's beta, before the boundary sort.
    fn init(&self, ctx: &GpuContext, setup: &Setup, fields: &Fields) {
        if self.adheres() {
            super::write_adhesion(ctx, setup, fields, ADHESION, &self.adhesion);
        }
    }

    fn build(&self, b: &mut Build) -> Box<dyn Stage> {
        let ctx = b.ctx;
        let f = |name: &str| b.fields.buffer(name);
        let uniform = buffers::uniform(
            ctx,
            "surface_tension.akinci2013.params",
            &AkinciParams {
                gamma: self.model as f32,
                adhesion: self.adheres() as u32,
                _pad: [0.0; 2],
            },
        );
        let all: Vec<(u32, &wgpu::Buffer)> = vec![
            (0, b.params),
            (1, f(state::POS)),
            (3, f(state::RHO)),
            (4, f(grid::NBRS)),
            (5, f(grid::NBR_COUNT)),
            (6, f(state::ACCEL)),
            (7, f(NORMAL)),
            (14, f(grid::NBRS)),
            (17, &uniform),
            (19, f(boundary::akinci2012::POS)),
            (21, f(ADHESION)),
        ];
        let pass = |entry: &str, bindings: &[u32]| {
            buffers::entry_pass(ctx, "surface_tension_akinci2013", entry, &all, bindings)
        };
        Box::new(Akinci2013Stage {
            normals: pass("normals", &[0, 1, 3, 4, 5, 7]),
            forces: pass("forces", &[0, 1, 3, 4, 5, 6, 7, 14, 17, 19, 21]),
            n: b.fields.field(state::POS).entries as u32,
            _uniform: uniform,
        })
    }
}

pub struct Akinci2013Stage {
    normals: (wgpu::ComputePipeline, wgpu::BindGroup),
    forces: (wgpu::ComputePipeline, wgpu::BindGroup),
    n: u32,
    _uniform: wgpu::Buffer,
}

impl Stage for Akinci2013Stage {
    /// The normals, then a += the cohesion, curvature and adhesion accelerations.
    fn encode(&mut self, _slot: Slot, e: &mut Encoding) -> Result<(), GpuError> {
        let (normals, forces) = (&self.normals, &self.forces);
        e.dispatch(
            "surface_tension.akinci2013.normals",
            &normals.0,
            &normals.1,
            self.n,
        );
        e.dispatch(
            "surface_tension.akinci2013.forces",
            &forces.0,
            &forces.1,
            self.n,
        );
        Ok(())
    }
}
