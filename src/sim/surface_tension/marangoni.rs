//! Marangoni stress: the tangential stress a gradient of the surface tension gamma(T) puts on
//! a free surface, which drives a weld pool's flow (316L: d gamma / dT about -4e-4 N/(m K)).
//! `[surface_tension] marangoni = true` with `method = "jeske2023"`, `[heat]` and a surface
//! tension table over temperature. Explicit, in the continuum-surface-force form (Brackbill,
//! Kothe & Zemach 1992): a_i = |g_i| (I - n_i n_i) grad gamma_i / rho_i with the colour
//! gradient g_i (the walls counted as fluid) as the surface delta and its direction as the
//! normal, gamma_i = gamma(T_i) from the implicit surface tension's scale field
//! (shaders/surface_tension_marangoni.wgsl, after that stage in the `Forces` slot). The normal
//! part of the surface tension stays the cohesion's.
//! CPU twin: src/cpu/marangoni.rs.

use super::jeske2023;
use crate::error::{GpuError, SceneError};
use crate::gpu::buffers;
use crate::scene::{Check, Setup};
use crate::sim::encoding::Encoding;
use crate::sim::schedule::{Build, Method, Registration, Slot, Stage};
use crate::sim::{boundary, grid, state};
use bytemuck::{Pod, Zeroable};

pub const REGISTRATION: Registration = Registration {
    category: None,
    plan,
};

const NAME: &str = "surface_tension.marangoni";

fn plan(setup: &Setup) -> Result<Option<Box<dyn Method>>, SceneError> {
    if !jeske2023::marangoni(setup)? {
        return Ok(None);
    }
    let (gamma_ref, varies) = super::gamma(setup)?;
    if !varies {
        return Check { file: &setup.file }.fail(
            "surface_tension.marangoni",
            "needs a surface tension that varies with temperature: a material's \
             surface_tension table [[T, gamma], ...] (K, N/m) with [heat]",
        );
    }
    Ok(Some(Box::new(Marangoni { gamma_ref })))
}

/// The Marangoni stress of a scene: gamma_ref (N/m), the scale of the per-particle s_i.
#[derive(Debug)]
pub struct Marangoni {
    gamma_ref: f64,
}

/// Keep in sync with `MarangoniParams` in shaders/surface_tension_marangoni.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
struct MarangoniParams {
    gamma_ref: f32,
    _pad: [f32; 3],
}

impl Method for Marangoni {
    fn name(&self) -> &'static str {
        NAME
    }

    fn slots(&self) -> &'static [Slot] {
        &[Slot::Forces]
    }

    fn describe(&self) -> String {
        "Marangoni stress: explicit, tangential, from gamma(T) along the free surface (colour \
         gradient)"
            .into()
    }

    fn shaders(&self) -> &'static [&'static str] {
        &["surface_tension_marangoni"]
    }

    fn build(&self, b: &mut Build) -> Box<dyn Stage> {
        let ctx = b.ctx;
        let f = |name: &str| b.fields.buffer(name);
        let uniform = buffers::uniform(
            ctx,
            "surface_tension.marangoni.params",
            &MarangoniParams {
                gamma_ref: self.gamma_ref as f32,
                _pad: [0.0; 3],
            },
        );
        let all: Vec<(u32, &wgpu::Buffer)> = vec![
            (0, b.params),
            (1, f(state::POS)),
            (3, f(state::RHO)),
            (4, f(grid::NBRS)),
            (5, f(grid::NBR_COUNT)),
            (6, f(state::ACCEL)),
            (7, f(jeske2023::SCALE)),
            (14, f(grid::NBRS)),
            (17, &uniform),
            (19, f(boundary::akinci2012::POS)),
        ];
        let bindings: Vec<u32> = all.iter().map(|(k, _)| *k).collect();
        Box::new(MarangoniStage {
            pass: buffers::entry_pass(ctx, "surface_tension_marangoni", "main", &all, &bindings),
            n: b.fields.field(state::POS).entries as u32,
            _uniform: uniform,
        })
    }
}

pub struct MarangoniStage {
    pass: (wgpu::ComputePipeline, wgpu::BindGroup),
    n: u32,
    _uniform: wgpu::Buffer,
}

impl Stage for MarangoniStage {
    /// a += the tangential surface stress over the surface delta.
    fn encode(&mut self, _slot: Slot, e: &mut Encoding) -> Result<(), GpuError> {
        let (pipeline, bind_group) = &self.pass;
        e.dispatch("surface_tension.marangoni", pipeline, bind_group, self.n);
        Ok(())
    }
}
