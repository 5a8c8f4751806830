//! Explicit SPH viscosity: Monaghan, "Smoothed particle hydrodynamics", Rep. Prog. Phys. 68
//! (2005), doi 10.1088/0034-4885/68/8/R01; the Laplacian
//! (lap v)_i = 2(d+2) sum_j (m_j/rho_j) (v_ij . x_ij) / (|x_ij|^2 + 0.01 h^2) grad W_ij
//! that Weiler et al. 2018 make implicit, here applied explicitly with nu = mu / rho0:
//! `[viscosity] method = "monaghan2005"`. One nu for the fluid (`viscosity.monaghan2005`),
//! or with [heat] each particle's mu(T) from its material's table when a fluid material has a
//! viscosity table or the fluid materials' viscosities differ (`viscosity.nu_of_temperature`,
//! then `viscosity.monaghan2005` with the pair mean of nu). The baseline for small
//! viscosities; shader viscosity_monaghan2005.wgsl; CPU reference src/cpu/viscosity.rs.

use crate::error::{GpuError, SceneError};
use crate::gpu::{buffers, shaders};
use crate::scene::{methods, Check, Property, Setup};
use crate::sim::encoding::Encoding;
use crate::sim::fields::{Field, Per};
use crate::sim::schedule::{Build, Method, Registration, Slot, Stage};
use crate::sim::{grid, state, thermal::enthalpy};
use bytemuck::{Pod, Zeroable};

pub const REGISTRATION: Registration = Registration {
    category: Some(("viscosity", "monaghan2005")),
    plan,
};

const NAME: &str = "viscosity.monaghan2005";
/// With mu(T): nu = mu(T) / rho0 per particle (m^2/s).
const NU: &str = "viscosity.nu";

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
    let scene = &setup.scene;
    let viscosity = |material: &str| &scene.materials[material].viscosity;
    let first = &scene.fluids[0].material;
    let all: Vec<&Property> = scene
        .fluids
        .iter()
        .map(|b| viscosity(&b.material))
        .collect();
    let varies = all
        .iter()
        .any(|v| matches!(v, Property::Table(_)) || *v != all[0]);
    // without heat the fluids share one viscosity (scene::resolve): only a table can vary
    let table = scene
        .fluids
        .iter()
        .find(|b| matches!(viscosity(&b.material), Property::Table(_)));
    if let (Some(body), None) = (table, &scene.heat) {
        return Check { file: &setup.file }.fail(
            format!("materials.{}.viscosity", body.material),
            "a table over temperature needs [heat] (the particles' temperatures); without heat \
             give a constant, e.g. --set materials.<name>.viscosity=2.23e-3",
        );
    }
    let mu = match viscosity(first) {
        Property::Constant(v) => *v,
        Property::Table(rows) => rows[0][1],
    };
    Ok(Some(Box::new(Monaghan2005 {
        nu: (!varies).then_some(mu / setup.rest_density),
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
            None => vec![Field::new(
                NAME,
                NU,
                Per::Fluid,
                setup.fluid_positions.len() as u64,
                4,
            )],
        }
    }

    fn shaders(&self) -> &'static [&'static str] {
        &["viscosity_monaghan2005"]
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
        let nu_p = shaders::pipeline(ctx, "viscosity_monaghan2005", "nu_of_temperature");
        let nu_bg = buffers::bind(
            ctx,
            &nu_p,
            "viscosity.nu_of_temperature",
            &[
                (0, b.params),
                (7, f(enthalpy::TABLE)),
                (8, f(enthalpy::VISCOSITY_ROWS)),
                (9, f(enthalpy::ENTHALPY)),
                (10, f(enthalpy::TAG)),
                (11, f(NU)),
            ],
        );
        let pipeline = shaders::pipeline(ctx, "viscosity_monaghan2005", "main_nu");
        let mut entries = common.to_vec();
        entries.push((11, f(NU)));
        let bind_group = buffers::bind(ctx, &pipeline, "viscosity_monaghan2005.nu", &entries);
        Box::new(Monaghan2005Stage {
            pipeline,
            bind_group,
            nu_pass: Some((nu_p, nu_bg)),
            n,
            _uniform: uniform,
        })
    }
}

pub struct Monaghan2005Stage {
    pipeline: wgpu::ComputePipeline,
    bind_group: wgpu::BindGroup,
    /// With mu(T): the pass that takes nu of each particle first.
    nu_pass: Option<(wgpu::ComputePipeline, wgpu::BindGroup)>,
    n: u32,
    _uniform: wgpu::Buffer,
}

impl Stage for Monaghan2005Stage {
    /// Adds the viscous acceleration to `fluid.accel`.
    fn encode(&mut self, _slot: Slot, e: &mut Encoding) -> Result<(), GpuError> {
        if let Some((p, bg)) = &self.nu_pass {
            e.dispatch("viscosity.nu_of_temperature", p, bg, self.n);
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
