//! Implicit surface tension: Jeske, Westhofen, Loeschner, Fernandez-Fernandez, Bender,
//! "Implicit Surface Tension for SPH Fluid Simulation", ACM TOG 43(1), 2023, doi
//! 10.1145/3631936. `[surface_tension] method = "jeske2023"`. A cohesion between neighbours
//! (the kernel capped at one particle diameter), linearised over the step and integrated by
//! backward Euler, so that strong surface tension stays stable at the fluid's step: each step
//! it solves A dv = b (shaders/surface_tension_jeske2023.wgsl) for the velocity change by
//! conjugate gradients on the solver driver with A's diagonal as preconditioner, warm started
//! from last step's dv (sorted with the particles and checkpointed), converged at
//! |r| <= tolerance |dv| as the implicit viscosity (default 1e-5: looser solves leak momentum),
//! and adds dv / dt to the acceleration.
//! The coefficient sigma of the model comes from the material's surface tension gamma (N/m)
//! by the cohesion's surface energy (cpu::jeske2023::coefficient), checked by Young-Laplace.
//! Adhesion to the walls' Akinci particles (`[[boundary]] adhesion`, N/m, its coefficient
//! taken as the cohesion's from gamma): the reference's volume-map term with one term per wall
//! particle, psi_b = rho0 V_b as its mass (docs/design.md).
//! With the implicit viscosity (`[viscosity] method = "weiler2018"`) the two are one system,
//! as the paper solves them: this stage leaves its b and A's diagonal for the viscosity's
//! solve and adds its part of A p to that solve's operator (a `JointTerm`); the viscosity's
//! stage solves, to the tighter tolerance, and reports it (`viscosity_iterations`).
//! gamma(T) with [heat] (a material's `surface_tension` table, or fluids that differ): each
//! particle's s_i = gamma(T_i) / gamma_ref from its enthalpy (the end of the last step), the
//! pair's coefficient sigma (s_i + s_j) / 2 (the arithmetic mean, as the viscosity's: symmetric,
//! so momentum is kept and A stays symmetric); the adhesion does not follow T.
//! CPU twin: src/cpu/jeske2023.rs.

use crate::cpu::{jeske2023::coefficient, kernel::Kernel};
use crate::error::{GpuError, SceneError};
use crate::gpu::{buffers, GpuContext};
use crate::scene::{methods, Check, Property, Setup};
use crate::sim::control::SolveEnd;
use crate::sim::encoding::Encoding;
use crate::sim::fields::{Field, Fields, Per};
use crate::sim::linear::cg::{CgFields, Operator};
use crate::sim::linear::velocity_solve::{self, JointTerm, VelocitySolve};
use crate::sim::linear::Convergence;
use crate::sim::schedule::{Build, Method, Registration, Slot, Stage};
use crate::sim::stats::StepReport;
use crate::sim::thermal::enthalpy;
use crate::sim::viscosity::weiler2018;
use crate::sim::{boundary, grid, state};
use bytemuck::{Pod, Zeroable};

pub const REGISTRATION: Registration = Registration {
    category: Some(("surface_tension", "jeske2023")),
    plan,
};

const NAME: &str = "surface_tension.jeske2023";
/// The solve's solution: the velocity change of the last step (m/s).
pub const DV: &str = "surface_tension.jeske2023.dv";
pub const B: &str = "surface_tension.jeske2023.b";
/// rho'_i (kg/(m^d s)); one unread entry with frozen weights.
pub const RATE: &str = "surface_tension.jeske2023.rate";
/// A's diagonal.
pub const DIAGONAL: &str = "surface_tension.jeske2023.diagonal";
/// Per boundary particle: sigma_b of its body (one unread entry without adhesion).
pub const ADHESION: &str = "surface_tension.jeske2023.adhesion";
/// Per fluid particle: gamma(T_i) / gamma_ref (one unread entry for one gamma).
pub const SCALE: &str = "surface_tension.jeske2023.scale";
/// Per fluid particle: sum_b sigma_b w_ib.
pub const WALL_SUM: &str = "surface_tension.jeske2023.wall_sum";
const CG: CgFields = CgFields {
    x: DV,
    b: B,
    r: "surface_tension.jeske2023.r",
    z: "surface_tension.jeske2023.z",
    p: "surface_tension.jeske2023.p",
    ap: "surface_tension.jeske2023.ap",
    partials: "surface_tension.jeske2023.partials",
    scalars: "surface_tension.jeske2023.scalars",
    control: "surface_tension.jeske2023.control",
};
pub const COLUMNS: [&str; 2] = ["surface_tension_iterations", "surface_tension_residual"];

/// `[surface_tension]` with `method = "jeske2023"`.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Settings {
    #[serde(rename = "method")]
    _method: String,
    /// Converged at |r| <= tolerance |dv|. Default 1e-5: looser solves leak momentum (the
    /// diagonal preconditioner does not keep the sum of the changes), and a resting drop
    /// drifts; at 1e-5 a solve takes about 10 iterations.
    #[serde(default = "default_tolerance")]
    tolerance: f64,
    /// Default 1000.
    #[serde(default = "default_max_iterations")]
    max_iterations: u32,
    /// The step at most this times the capillary bound sqrt(rho0 (2R)^3 / (2 pi gamma))
    /// (Brackbill, Kothe & Zemach 1992); 0: no bound. Default: `capillary_factor`, as measured
    /// (docs/design.md): the cohesion, implicit itself, is split from the pressure solve, and
    /// a drop at rest jitters above it.
    capillary_factor: Option<f64>,
    /// The Marangoni stress from gamma(T) along the free surface (super::marangoni), explicit.
    /// Default false.
    #[serde(default)]
    marangoni: bool,
    /// "frozen" (default): the pair weights at the step's start; "linearised": Taylor-expanded
    /// over the step with the velocities and density rates, as the paper and the reference
    /// do (a drop at rest jitters with it at steps where the frozen weights hold it,
    /// docs/design.md).
    #[serde(default = "default_weights")]
    weights: String,
}

fn default_weights() -> String {
    "frozen".into()
}

/// Whether the scene asks for this surface tension's Marangoni stress.
pub fn marangoni(setup: &Setup) -> Result<bool, SceneError> {
    let settings = methods::settings::<Settings>(setup, "surface_tension", "jeske2023")?;
    Ok(settings.is_some_and(|s| s.marangoni))
}

/// The default step bound's factor, as measured on a 2D drop at rest (`smelt bench stability
/// surface_tension`): 0.5 for frozen weights (the drop jitters above 0.6-1.2 of the bound at
/// any viscosity); for linearised weights, at the particle-scale Ohnesorge number
/// Oh = mu / sqrt(rho0 gamma 2R), 0.15 up to Oh = 0.1, 0.6 from Oh = 1, log-linear between
/// (it jitters above 0.15-0.3 of the bound at Oh <= 0.08, above 0.6-1.2 at Oh >= 0.8).
pub fn capillary_factor(linearised: bool, ohnesorge: f64) -> f64 {
    match linearised {
        true => 0.15 + 0.45 * (ohnesorge / 0.1).log10().clamp(0.0, 1.0),
        false => 0.5,
    }
}

/// The viscosity that damps the surface's waves: the smallest any fluid material has where a
/// viscosity stage runs (Pa s), 0 without one.
fn damping_viscosity(setup: &Setup) -> Result<f64, SceneError> {
    let c = Check { file: &setup.file };
    let method =
        methods::chosen(&setup.scene, "viscosity").map_err(|r| c.error("viscosity.method", r))?;
    if method == "none" {
        return Ok(0.0);
    }
    Ok(setup
        .scene
        .fluids
        .iter()
        .map(|b| match &setup.scene.materials[&b.material].viscosity {
            Property::Constant(mu) => *mu,
            Property::Table(rows) => rows.iter().map(|r| r[1]).fold(f64::INFINITY, f64::min),
        })
        .fold(f64::INFINITY, f64::min))
}

fn default_tolerance() -> f64 {
    1e-5
}

fn default_max_iterations() -> u32 {
    1000
}

/// The solve's settings where a scene asks for this surface tension (the implicit viscosity
/// solves to the tighter of its own and these when the surface tension joins it).
pub fn joint_convergence(setup: &Setup) -> Result<Option<Convergence>, SceneError> {
    let Some(settings) = methods::settings::<Settings>(setup, "surface_tension", "jeske2023")?
    else {
        return Ok(None);
    };
    convergence(setup, &settings).map(Some)
}

fn convergence(setup: &Setup, settings: &Settings) -> Result<Convergence, SceneError> {
    let c = Check { file: &setup.file };
    velocity_solve::convergence(
        &c,
        "surface_tension",
        settings.tolerance,
        settings.max_iterations,
    )
}

fn plan(setup: &Setup) -> Result<Option<Box<dyn Method>>, SceneError> {
    let Some(settings) = methods::settings::<Settings>(setup, "surface_tension", "jeske2023")?
    else {
        return Ok(None);
    };
    let conv = convergence(setup, &settings)?;
    let (gamma, varies) = super::gamma(setup)?;
    let c = Check { file: &setup.file };
    let linearised = c.one_of(
        "surface_tension.weights",
        &settings.weights,
        &[("frozen", false), ("linearised", true)],
    )?;
    let bound = (setup.rest_density * (2.0 * setup.radius).powi(3)
        / (2.0 * std::f64::consts::PI * gamma))
        .sqrt();
    let ohnesorge =
        damping_viscosity(setup)? / (setup.rest_density * gamma * 2.0 * setup.radius).sqrt();
    let factor = settings
        .capillary_factor
        .unwrap_or_else(|| capillary_factor(linearised, ohnesorge));
    if !(factor.is_finite() && factor >= 0.0) {
        return c.fail(
            "surface_tension.capillary_factor",
            format!("must be >= 0 (0: no bound; got {factor})"),
        );
    }
    let dt_limit = match factor > 0.0 {
        true => factor * bound,
        false => f64::INFINITY,
    };
    if dt_limit < setup.scene.time.dt_min {
        return c.fail(
            "time.dt_min",
            format!(
                "{} s is above the surface tension's stable step {dt_limit:.3e} s \
                 (surface_tension.capillary_factor {factor:.3} times the capillary bound \
                 sqrt(rho0 (2R)^3 / (2 pi gamma)) = {bound:.3e} s, particle-scale Ohnesorge \
                 number {ohnesorge:.3}): lower time.dt_min, or coarsen the particles",
                setup.scene.time.dt_min
            ),
        );
    }
    let kernel = Kernel::new(setup.h, setup.dim);
    let volume = setup.mass / setup.rest_density;
    let sigma = coefficient(gamma, &kernel, setup.radius, volume, setup.dim);
    // each wall's adhesion on the cohesion's scale: sigma_b = adhesion sigma / gamma
    let adhesion = super::wall_coefficients(setup, sigma, gamma);
    Ok(Some(Box::new(Jeske2023 {
        gamma,
        sigma,
        adhesion,
        conv,
        joint: weiler2018::solves_implicitly(setup)?,
        dt_limit,
        varies,
        linearised,
    })))
}

/// The surface tension as a scene sets it.
#[derive(Debug)]
pub struct Jeske2023 {
    /// gamma_ref (N/m): the fluid's, or the largest where it varies.
    gamma: f64,
    /// The model's coefficient for gamma_ref at this resolution.
    sigma: f64,
    /// Each particle's gamma(T) from the enthalpy tables (SCALE, `scale_of_temperature`).
    varies: bool,
    /// The pair weights linearised over the step (else frozen at its start).
    linearised: bool,
    /// Per boundary body: sigma_b.
    adhesion: Vec<f64>,
    conv: Convergence,
    /// The implicit viscosity solves the system (this stage's terms join it).
    joint: bool,
    /// The capillary bound on the step (s), infinite without one.
    dt_limit: f64,
}

/// Keep in sync with `JeskeParams` in shaders/surface_tension_jeske2023.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
struct JeskeParams {
    sigma: f32,
    adhesion: u32,
    joint: u32,
    varies: u32,
    gamma_ref: f32,
    linearised: u32,
    _pad: [f32; 2],
}

impl Jeske2023 {
    /// Whether a wall adheres.
    fn adheres(&self) -> bool {
        self.adhesion.iter().any(|&a| a > 0.0)
    }
}

impl Method for Jeske2023 {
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
        let solve = match self.joint {
            true => "solved with the implicit viscosity as one system".to_string(),
            false => format!(
                "conjugate gradients to {:e} of the velocity change, at most {} iterations",
                self.conv.tolerance, self.conv.max_iterations
            ),
        };
        let step = match self.dt_limit.is_finite() {
            true => format!(", dt <= {:.3e} s (capillary bound)", self.dt_limit),
            false => String::new(),
        };
        format!(
            "surface tension: Jeske 2023 (implicit cohesion), gamma = {} N/m (coefficient \
             {:.4e}), {walls}, {solve}{step}",
            self.gamma, self.sigma
        )
    }

    fn dt_limit(&self) -> f64 {
        self.dt_limit
    }

    fn fields(&self, setup: &Setup) -> Vec<Field> {
        let n = setup.fluid_positions.len() as u64;
        let nb = match self.adheres() {
            true => setup.boundary_positions.len() as u64,
            false => 1,
        };
        let mut out = vec![
            Field::new(NAME, B, Per::Fluid, n, 16),
            Field::new(
                NAME,
                RATE,
                Per::Fluid,
                if self.linearised { n } else { 1 },
                4,
            ),
            Field::new(NAME, DIAGONAL, Per::Fluid, n, 4),
            Field::new(NAME, WALL_SUM, Per::Fluid, n, 4),
            Field::new(NAME, ADHESION, Per::Boundary, nb, 4).sorted(),
            Field::new(NAME, SCALE, Per::Fluid, if self.varies { n } else { 1 }, 4),
        ];
        // the solve's own vectors, where it does not join the viscosity's
        if !self.joint {
            out.push(Field::new(NAME, DV, Per::Fluid, n, 16).persistent());
            out.extend(CG.fields(NAME, Per::Fluid, n));
        }
        out
    }

    fn columns(&self, _setup: &Setup) -> Vec<&'static str> {
        match self.joint {
            true => Vec::new(),
            false => COLUMNS.to_vec(),
        }
    }

    fn shaders(&self) -> &'static [&'static str] {
        match self.joint {
            true => &["surface_tension_jeske2023"],
            false => &["surface_tension_jeske2023", "linear_cg", "linear_dot"],
        }
    }

    /// Each boundary particle's sigma_b, before the boundary sort.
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
            "surface_tension.jeske2023.params",
            &JeskeParams {
                sigma: self.sigma as f32,
                adhesion: self.adheres() as u32,
                joint: self.joint as u32,
                varies: self.varies as u32,
                gamma_ref: self.gamma as f32,
                linearised: self.linearised as u32,
                _pad: [0.0; 2],
            },
        );
        // the solve's vectors: its own, or the viscosity's that it joins
        let cg = match self.joint {
            true => weiler2018::CG,
            false => CG,
        };
        let mut all: Vec<(u32, &wgpu::Buffer)> = vec![
            (0, b.params),
            (1, f(state::POS)),
            (2, f(state::VEL)),
            (3, f(state::RHO)),
            (4, f(grid::NBRS)),
            (5, f(grid::NBR_COUNT)),
            (6, f(state::ACCEL)),
            (7, f(RATE)),
            (9, f(cg.p)),
            (10, f(cg.ap)),
            (13, f(DIAGONAL)),
            (15, f(B)),
            (17, &uniform),
            (18, f(cg.control)),
            (14, f(grid::NBRS)),
            (19, f(boundary::akinci2012::POS)),
            (20, f(boundary::akinci2012::VEL)),
            (21, f(ADHESION)),
            (22, f(WALL_SUM)),
            (23, f(SCALE)),
        ];
        if self.varies {
            all.extend([
                (24, f(enthalpy::TABLE)),
                (25, f(enthalpy::SURFACE_TENSION_ROWS)),
                (26, f(enthalpy::ENTHALPY)),
                (27, f(enthalpy::TAG)),
            ]);
        }
        if !self.joint {
            all.extend([(11, f(CG.r)), (12, f(CG.z)), (16, f(DV))]);
        }
        let pass = |entry: &str, bindings: &[u32]| {
            buffers::entry_pass(ctx, "surface_tension_jeske2023", entry, &all, bindings)
        };
        let pairs = [0, 1, 2, 3, 4, 5, 7, 17, 23];
        let with = |extra: &[u32]| [&pairs[..], extra].concat();
        let n = b.fields.field(state::POS).entries as u32;
        let apply = pass("apply", &with(&[9, 10, 18, 22]));
        let own = match self.joint {
            true => {
                b.joint_terms.push(JointTerm {
                    label: "surface_tension.jeske2023.apply",
                    apply,
                    n,
                });
                None
            }
            false => Some(OwnSolve {
                passes: Passes {
                    apply,
                    precondition: pass("precondition", &[0, 11, 12, 13, 18]),
                    n,
                },
                accelerate: pass("accelerate", &[0, 6, 16]),
                solve: VelocitySolve::new(
                    ctx,
                    b.fields,
                    &CG,
                    self.conv,
                    "surface tension",
                    COLUMNS,
                ),
                control: f(CG.control).clone(),
            }),
        };
        Box::new(Jeske2023Stage {
            scale: self
                .varies
                .then(|| pass("scale_of_temperature", &[0, 17, 23, 24, 25, 26, 27])),
            // the density rate only enters linearised weights
            rate: self
                .linearised
                .then(|| pass("density_rate", &[0, 1, 2, 4, 5, 7])),
            rhs: pass("rhs", &with(&[13, 14, 15, 19, 20, 21, 22])),
            own,
            n,
            _uniform: uniform,
        })
    }
}

/// The method's part of its own solve: the operator and the preconditioner.
struct Passes {
    apply: (wgpu::ComputePipeline, wgpu::BindGroup),
    precondition: (wgpu::ComputePipeline, wgpu::BindGroup),
    n: u32,
}

impl Operator for Passes {
    fn encode_apply(&self, e: &mut Encoding) {
        let (pipeline, bind_group) = &self.apply;
        e.dispatch(
            "surface_tension.jeske2023.apply",
            pipeline,
            bind_group,
            self.n,
        );
    }

    fn encode_precondition(&self, e: &mut Encoding) {
        let (pipeline, bind_group) = &self.precondition;
        e.dispatch(
            "surface_tension.jeske2023.precondition",
            pipeline,
            bind_group,
            self.n,
        );
    }
}

/// The solve of the surface tension alone (without the implicit viscosity to join).
struct OwnSolve {
    passes: Passes,
    accelerate: (wgpu::ComputePipeline, wgpu::BindGroup),
    solve: VelocitySolve,
    control: wgpu::Buffer,
}

pub struct Jeske2023Stage {
    /// gamma(T)'s pass, where gamma varies.
    scale: Option<(wgpu::ComputePipeline, wgpu::BindGroup)>,
    rate: Option<(wgpu::ComputePipeline, wgpu::BindGroup)>,
    rhs: (wgpu::ComputePipeline, wgpu::BindGroup),
    /// None where the implicit viscosity's solve takes this stage's terms.
    own: Option<OwnSolve>,
    n: u32,
    _uniform: wgpu::Buffer,
}

impl Stage for Jeske2023Stage {
    /// gamma(T), rho', b and the diagonal; alone, the solve for dv, then a += dv / dt.
    fn encode(&mut self, _slot: Slot, e: &mut Encoding) -> Result<(), GpuError> {
        let n = self.n;
        let run = |e: &mut Encoding, label, pass: &(wgpu::ComputePipeline, wgpu::BindGroup)| {
            e.dispatch(label, &pass.0, &pass.1, n)
        };
        if let Some(own) = &self.own {
            // the operator's passes check the control block: the last solve left it done
            e.encoder().clear_buffer(&own.control, 0, None);
        }
        if let Some(pass) = &self.scale {
            run(e, "surface_tension.jeske2023.scale_of_temperature", pass);
        }
        if let Some(pass) = &self.rate {
            run(e, "surface_tension.jeske2023.rate", pass);
        }
        run(e, "surface_tension.jeske2023.rhs", &self.rhs);
        if let Some(own) = &mut self.own {
            own.solve.solve(e, &own.passes)?;
            run(e, "surface_tension.jeske2023.accelerate", &own.accelerate);
        }
        Ok(())
    }

    fn finish(
        &mut self,
        _read: &crate::gpu::buffers::Readout,
        r: &mut StepReport,
    ) -> Result<(), String> {
        match &self.own {
            Some(own) => own.solve.finish(r),
            None => Ok(()),
        }
    }

    fn solves(&self) -> Vec<SolveEnd> {
        self.own.iter().map(|o| o.solve.end()).collect()
    }

    fn redo(&mut self) {
        if let Some(own) = &mut self.own {
            own.solve.redo();
        }
    }

    fn save(&self) -> serde_json::Value {
        match &self.own {
            Some(own) => own.solve.save(),
            None => serde_json::Value::Null,
        }
    }

    fn restore(&mut self, state: &serde_json::Value) -> Result<(), String> {
        match &mut self.own {
            Some(own) => own.solve.restore(state),
            None => Ok(()),
        }
    }
}
