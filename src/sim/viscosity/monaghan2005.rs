//! Explicit SPH viscosity: Monaghan, "Smoothed particle hydrodynamics", Rep. Prog. Phys. 68
//! (2005), doi 10.1088/0034-4885/68/8/R01; the Laplacian
//! (lap v)_i = 2(d+2) sum_j (m_j/rho_j) (v_ij . x_ij) / (|x_ij|^2 + 0.01 h^2) grad W_ij
//! that Weiler et al. 2018 make implicit, here applied explicitly with nu = mu / rho0:
//! `[viscosity] method = "monaghan2005"`. One nu for the fluid (`viscosity.monaghan2005`),
//! or with [heat] each particle's mu(T) (super::coefficient: `viscosity.nu_of_temperature`,
//! then `viscosity.monaghan2005` with the pair mean of nu). The baseline for small
//! viscosities; shader viscosity_monaghan2005.wgsl; CPU reference src/cpu/viscosity.rs.

use super::{NuOfTemperature, NU};
use crate::error::{GpuError, SceneError};
use crate::gpu::{buffers, shaders};
use crate::scene::{methods, Setup};
use crate::sim::encoding::Encoding;
use crate::sim::fields::Field;
use crate::sim::schedule::{Build, Method, Registration, Slot, Stage};
use crate::sim::{grid, state};
use bytemuck::{Pod, Zeroable};

pub const REGISTRATION: Registration = Registration {
    category: Some(("viscosity", "monaghan2005")),
    plan,
};

const NAME: &str = "viscosity.monaghan2005";

/// `[viscosity]` with `method = "monaghan2005"`: the coefficient is each material's viscosity.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Settings {
    #[serde(rename = "method")]
    _method: String,
}

fn plan(setup: &Setup) -> Result<Option<Box<dyn Method>>, SceneError> {
    let Some(Settings { .. }) = methods::settings(setup, "viscosity", "monaghan2005")? else {
        return Ok(None);
    };
    Ok(Some(Box::new(Monaghan2005 {
        nu: super::coefficient(setup)?,
    })))
}

/// The explicit viscosity: one nu (m^2/s), or None for each particle's mu(T).
#[derive(Debug)]
pub struct Monaghan2005 {
    nu: Option<f64>,
}

/// Keep in sync with `ViscosityParams` in shaders/viscosity_monaghan2005.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct ViscosityParams {
    /// Kinematic viscosity nu (m^2/s), with one nu for the fluid.
    pub nu: f32,
    pub _pad: [f32; 3],
}

impl Method for Monaghan2005 {
    fn name(&self) -> &'static str {
        NAME
    }

    fn slots(&self) -> &'static [Slot] {
        &[Slot::Forces]
    }

    fn describe(&self) -> String {
        match self.nu {
            Some(nu) => format!("viscosity: Monaghan 2005 (explicit), nu = {nu:.3e} m^2/s"),
            None => {
                "viscosity: Monaghan 2005 (explicit), nu = mu(T) / rho0 from the material tables"
                    .into()
            }
        }
    }

    fn fields(&self, setup: &Setup) -> Vec<Field> {
        match self.nu {
            Some(_) => Vec::new(),
            None => vec![super::nu_field(NAME, setup)],
        }
    }

    fn shaders(&self) -> &'static [&'static str] {
        &["viscosity_monaghan2005", "viscosity_of_temperature"]
    }

    fn build(&self, b: &mut Build) -> Box<dyn Stage> {
        let ctx = b.ctx;
        let f = |name: &str| b.fields.buffer(name);
        let uniform = buffers::uniform(
            ctx,
            "viscosity.params",
            &ViscosityParams {
                nu: self.nu.unwrap_or(0.0) as f32,
                _pad: [0.0; 3],
            },
        );
        let common = [
            (0, b.params),
            (1, f(state::POS)),
            (2, f(state::VEL)),
            (3, f(state::RHO)),
            (4, f(grid::NBRS)),
            (5, f(grid::NBR_COUNT)),
            (6, f(state::ACCEL)),
        ];
        let n = b.fields.field(state::POS).entries as u32;
        if self.nu.is_some() {
            let pipeline = shaders::pipeline(ctx, "viscosity_monaghan2005", "main");
            let mut entries = common.to_vec();
            entries.push((12, &uniform));
            let bind_group = buffers::bind(ctx, &pipeline, "viscosity_monaghan2005", &entries);
            return Box::new(Monaghan2005Stage {
                pipeline,
                bind_group,
                nu_pass: None,
                n,
                _uniform: uniform,
            });
        }
        let pipeline = shaders::pipeline(ctx, "viscosity_monaghan2005", "main_nu");
        let mut entries = common.to_vec();
        entries.push((11, f(NU)));
        let bind_group = buffers::bind(ctx, &pipeline, "viscosity_monaghan2005.nu", &entries);
        Box::new(Monaghan2005Stage {
            pipeline,
            bind_group,
            nu_pass: Some(NuOfTemperature::new(b)),
            n,
            _uniform: uniform,
        })
    }
}

pub struct Monaghan2005Stage {
    pipeline: wgpu::ComputePipeline,
    bind_group: wgpu::BindGroup,
    /// With mu(T): the pass that takes nu of each particle first.
    nu_pass: Option<NuOfTemperature>,
    n: u32,
    _uniform: wgpu::Buffer,
}

impl Stage for Monaghan2005Stage {
    /// Adds the viscous acceleration to `fluid.accel`.
    fn encode(&mut self, _slot: Slot, e: &mut Encoding) -> Result<(), GpuError> {
        if let Some(nu) = &self.nu_pass {
            nu.encode(e, self.n);
        }
        e.dispatch(
            "viscosity.monaghan2005",
            &self.pipeline,
            &self.bind_group,
            self.n,
        );
        Ok(())
    }
}
