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
//! Not yet: the joint solve with the implicit viscosity (the two solves run one after the
//! other from the same velocities, each backward Euler), sigma(T).
//! CPU twin: src/cpu/jeske2023.rs.

use crate::cpu::{jeske2023::coefficient, kernel::Kernel};
use crate::error::{GpuError, SceneError};
use crate::gpu::{buffers, GpuContext};
use crate::scene::{methods, Check, Property, Setup};
use crate::sim::control::SolveEnd;
use crate::sim::encoding::Encoding;
use crate::sim::fields::{Field, Fields, Per};
use crate::sim::linear::cg::{CgFields, Operator};
use crate::sim::linear::velocity_solve::{self, VelocitySolve};
use crate::sim::linear::Convergence;
use crate::sim::schedule::{Build, Method, Registration, Slot, Stage};
use crate::sim::stats::StepReport;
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
/// rho'_i (kg/(m^d s)).
pub const RATE: &str = "surface_tension.jeske2023.rate";
/// A's diagonal.
pub const DIAGONAL: &str = "surface_tension.jeske2023.diagonal";
/// Per boundary particle: sigma_b of its body (one unread entry without adhesion).
pub const ADHESION: &str = "surface_tension.jeske2023.adhesion";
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
}

fn default_tolerance() -> f64 {
    1e-5
}

fn default_max_iterations() -> u32 {
    1000
}

fn plan(setup: &Setup) -> Result<Option<Box<dyn Method>>, SceneError> {
    let Some(settings) = methods::settings::<Settings>(setup, "surface_tension", "jeske2023")?
    else {
        return Ok(None);
    };
    let c = Check { file: &setup.file };
    let conv = velocity_solve::convergence(
        &c,
        "surface_tension",
        settings.tolerance,
        settings.max_iterations,
    )?;
    let gamma = surface_tension(setup)?;
    let kernel = Kernel::new(setup.h, setup.dim);
    let volume = setup.mass / setup.rest_density;
    let sigma = coefficient(gamma, &kernel, setup.radius, volume, setup.dim);
    // each wall's adhesion on the cohesion's scale: sigma_b = adhesion sigma / gamma
    let adhesion: Vec<f64> = setup
        .scene
        .boundaries
        .iter()
        .map(|b| b.adhesion * sigma / gamma)
        .collect();
    Ok(Some(Box::new(Jeske2023 {
        gamma,
        sigma,
        adhesion,
        conv,
    })))
}

/// The fluid's one surface tension gamma (N/m): every fluid material's `surface_tension`, a
/// constant, the same for all.
fn surface_tension(setup: &Setup) -> Result<f64, SceneError> {
    let c = Check { file: &setup.file };
    let mut gamma: Option<f64> = None;
    for body in &setup.scene.fluids {
        let key = format!("materials.{}.surface_tension", body.material);
        let value = match &setup.scene.materials[&body.material].surface_tension {
            None => {
                return c.fail(
                    key,
                    "needed by [surface_tension]: the material's surface tension in N/m \
                     (water: 0.0728)",
                )
            }
            Some(Property::Table(_)) => {
                return c.fail(
                    key,
                    "a table over temperature (sigma(T)) is not modelled yet: give a constant",
                )
            }
            Some(Property::Constant(g)) => *g,
        };
        if !(value.is_finite() && value > 0.0) {
            return c.fail(key, format!("must be > 0 (got {value})"));
        }
        match gamma {
            Some(g) if g != value => {
                return c.fail(
                    key,
                    format!(
                        "{value} N/m where another fluid has {g}: one surface tension for the \
                         fluid (between two liquids it is not modelled)"
                    ),
                )
            }
            _ => gamma = Some(value),
        }
    }
    Ok(gamma.expect("a scene has fluid"))
}

/// The surface tension as a scene sets it.
#[derive(Debug)]
pub struct Jeske2023 {
    /// gamma (N/m).
    gamma: f64,
    /// The model's coefficient for gamma at this resolution.
    sigma: f64,
    /// Per boundary body: sigma_b.
    adhesion: Vec<f64>,
    conv: Convergence,
}

/// Keep in sync with `JeskeParams` in shaders/surface_tension_jeske2023.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
struct JeskeParams {
    sigma: f32,
    adhesion: u32,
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
        format!(
            "surface tension: Jeske 2023 (implicit cohesion), gamma = {} N/m (coefficient \
             {:.4e}), {walls}, conjugate gradients to {:e} of the velocity change, at most {} \
             iterations",
            self.gamma, self.sigma, self.conv.tolerance, self.conv.max_iterations
        )
    }

    fn fields(&self, setup: &Setup) -> Vec<Field> {
        let n = setup.fluid_positions.len() as u64;
        let nb = match self.adheres() {
            true => setup.boundary_positions.len() as u64,
            false => 1,
        };
        let mut out = vec![
            Field::new(NAME, DV, Per::Fluid, n, 16).persistent(),
            Field::new(NAME, B, Per::Fluid, n, 16),
            Field::new(NAME, RATE, Per::Fluid, n, 4),
            Field::new(NAME, DIAGONAL, Per::Fluid, n, 4),
            Field::new(NAME, WALL_SUM, Per::Fluid, n, 4),
            Field::new(NAME, ADHESION, Per::Boundary, nb, 4).sorted(),
        ];
        out.extend(CG.fields(NAME, Per::Fluid, n));
        out
    }

    fn columns(&self, _setup: &Setup) -> Vec<&'static str> {
        COLUMNS.to_vec()
    }

    fn shaders(&self) -> &'static [&'static str] {
        &["surface_tension_jeske2023", "linear_cg", "linear_dot"]
    }

    /// Each boundary particle's sigma_b, before the boundary sort.
    fn init(&self, ctx: &GpuContext, setup: &Setup, fields: &Fields) {
        if self.adheres() {
            let values: Vec<f32> = setup
                .boundary_body
                .iter()
                .map(|&b| self.adhesion[b as usize] as f32)
                .collect();
            ctx.queue
                .write_buffer(fields.buffer(ADHESION), 0, bytemuck::cast_slice(&values));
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
                _pad: [0.0; 2],
            },
        );
        let all: Vec<(u32, &wgpu::Buffer)> = vec![
            (0, b.params),
            (1, f(state::POS)),
            (2, f(state::VEL)),
            (3, f(state::RHO)),
            (4, f(grid::NBRS)),
            (5, f(grid::NBR_COUNT)),
            (6, f(state::ACCEL)),
            (7, f(RATE)),
            (9, f(CG.p)),
            (10, f(CG.ap)),
            (11, f(CG.r)),
            (12, f(CG.z)),
            (13, f(DIAGONAL)),
            (15, f(B)),
            (16, f(DV)),
            (17, &uniform),
            (18, f(CG.control)),
            (14, f(grid::NBRS)),
            (19, f(boundary::akinci2012::POS)),
            (20, f(boundary::akinci2012::VEL)),
            (21, f(ADHESION)),
            (22, f(WALL_SUM)),
        ];
        let pass = |entry: &str, bindings: &[u32]| {
            buffers::entry_pass(ctx, "surface_tension_jeske2023", entry, &all, bindings)
        };
        let pairs = [0, 1, 2, 3, 4, 5, 7, 17];
        let with = |extra: &[u32]| [&pairs[..], extra].concat();
        let n = b.fields.field(state::POS).entries as u32;
        Box::new(Jeske2023Stage {
            rate: pass("density_rate", &[0, 1, 2, 4, 5, 7]),
            rhs: pass("rhs", &with(&[13, 14, 15, 19, 20, 21, 22])),
            passes: Passes {
                apply: pass("apply", &with(&[9, 10, 18, 22])),
                precondition: pass("precondition", &[0, 11, 12, 13, 18]),
                n,
            },
            accelerate: pass("accelerate", &[0, 6, 16]),
            solve: VelocitySolve::new(ctx, b.fields, &CG, self.conv, "surface tension", COLUMNS),
            control: f(CG.control).clone(),
            _uniform: uniform,
        })
    }
}

/// The method's part of the solve: the operator and the preconditioner.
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

pub struct Jeske2023Stage {
    rate: (wgpu::ComputePipeline, wgpu::BindGroup),
    rhs: (wgpu::ComputePipeline, wgpu::BindGroup),
    passes: Passes,
    accelerate: (wgpu::ComputePipeline, wgpu::BindGroup),
    solve: VelocitySolve,
    control: wgpu::Buffer,
    _uniform: wgpu::Buffer,
}

impl Stage for Jeske2023Stage {
    /// rho', b and the diagonal, the solve for dv, then a += dv / dt.
    fn encode(&mut self, _slot: Slot, e: &mut Encoding) -> Result<(), GpuError> {
        let n = self.passes.n;
        let run = |e: &mut Encoding, label, pass: &(wgpu::ComputePipeline, wgpu::BindGroup)| {
            e.dispatch(label, &pass.0, &pass.1, n)
        };
        // the operator's passes check the control block: the last solve left it done
        e.encoder().clear_buffer(&self.control, 0, None);
        run(e, "surface_tension.jeske2023.rate", &self.rate);
        run(e, "surface_tension.jeske2023.rhs", &self.rhs);
        self.solve.solve(e, &self.passes)?;
        run(e, "surface_tension.jeske2023.accelerate", &self.accelerate);
        Ok(())
    }

    fn finish(
        &mut self,
        _read: &crate::gpu::buffers::Readout,
        r: &mut StepReport,
    ) -> Result<(), String> {
        self.solve.finish(r)
    }

    fn solves(&self) -> Vec<SolveEnd> {
        vec![self.solve.end()]
    }

    fn redo(&mut self) {
        self.solve.redo();
    }

    fn save(&self) -> serde_json::Value {
        self.solve.save()
    }

    fn restore(&mut self, state: &serde_json::Value) -> Result<(), String> {
        self.solve.restore(state)
    }
}
