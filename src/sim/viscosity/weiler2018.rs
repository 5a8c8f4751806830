//! Implicit viscosity: Weiler, Koschier, Brand, Bender, "A Physically Consistent Implicit
//! Viscosity Solver for SPH Fluids", Computer Graphics Forum 37(2), 2018, doi
//! 10.1111/cgf.13349: backward Euler of the SPH velocity Laplacian (its Eq. 8, the operator of
//! the explicit Monaghan 2005 stage), so that the step does not depend on mu.
//! `[viscosity] method = "weiler2018"`. Each step it solves A dv = v - A v with
//! A u = u - dt/rho L u (shaders/viscosity_weiler2018.wgsl) for the velocity change dv by
//! conjugate gradients on the solver driver (sim::linear::cg) with the 3x3 block-Jacobi
//! preconditioner, warm started from last step's dv (sorted with the particles and kept in
//! checkpoints), and adds dv / dt to the acceleration. Converged at |r| <= tolerance |dv|: the
//! residual relative to the velocity change (a bound on its relative error, A >= I), not to
//! |v| as in SPlisHSPlasH (there a uniform motion loosens the solve, and a viscous change below
//! the tolerance is not solved; docs/design.md has the measurements).
//! Walls (the reference's boundary term against the Akinci particles, mu_b = mu_i): no-slip,
//! each wall particle moving at minus the fluid's mean velocity around it (Adami, Hu & Adams
//! 2012), at rest (the reference's), or slip. `form = "explicit"` applies the same Laplacian
//! explicitly (a = L v / rho), the baseline of the stability map; `operator = "morris1997"`
//! takes Morris, Fox & Zhu 1997's Laplacian instead (docs/design.md: Weiler's sees a shear on a
//! square lattice at 65 %). mu per particle as super::coefficient says, the pair value the
//! arithmetic mean (as the explicit stage). With `[surface_tension] method = "jeske2023"` the
//! implicit form solves the cohesion in the same system (Jeske 2023's strong coupling):
//! A = A_visc + A_coh - I, b = b_visc + b_coh, the preconditioner the blocks of the sum, to the
//! tighter of the two tolerances.
//! CPU twin: src/cpu/weiler2018.rs.

use super::{NuOfTemperature, NU};
use crate::error::{GpuError, SceneError};
use crate::gpu::{buffers, GpuContext};
use crate::scene::{methods, Check, Setup};
use crate::sim::control::SolveEnd;
use crate::sim::encoding::Encoding;
use crate::sim::fields::{Field, Fields, Per};
use crate::sim::linear::cg::{CgFields, Operator};
use crate::sim::linear::velocity_solve::{self, Joint, JointTerm, VelocitySolve};
use crate::sim::linear::Convergence;
use crate::sim::schedule::{Build, Method, Registration, Slot, Stage};
use crate::sim::stats::StepReport;
use crate::sim::surface_tension::jeske2023;
use crate::sim::{boundary, grid, state};
use bytemuck::{Pod, Zeroable};

pub const REGISTRATION: Registration = Registration {
    category: Some(("viscosity", "weiler2018")),
    plan,
};

const NAME: &str = "viscosity.weiler2018";
/// The solve's fields; `DV` is its solution, the velocity change of the last step (m/s).
pub const DV: &str = "viscosity.weiler2018.dv";
pub const B: &str = "viscosity.weiler2018.b";
pub const PRECONDITIONER: &str = "viscosity.weiler2018.preconditioner";
/// Per boundary particle: the fluid's mean velocity around it (m/s), for no-slip walls.
pub const WALL_MEAN: &str = "viscosity.weiler2018.wall_mean";
/// The solve's vectors (the surface tension's joint term works on them).
pub const CG: CgFields = CgFields {
    x: DV,
    b: B,
    r: "viscosity.weiler2018.r",
    z: "viscosity.weiler2018.z",
    p: "viscosity.weiler2018.p",
    ap: "viscosity.weiler2018.ap",
    partials: "viscosity.weiler2018.partials",
    scalars: "viscosity.weiler2018.scalars",
    control: "viscosity.weiler2018.control",
};
/// The stats.csv columns of the implicit form.
pub const COLUMNS: [&str; 2] = ["viscosity_iterations", "viscosity_residual"];

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Form {
    Implicit,
    Explicit,
}

/// The Laplacian in the solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Laplacian {
    /// Weiler 2018's (Monaghan's projection form): central pair forces, so rigid rotation
    /// has no viscous stress and angular momentum is kept.
    Weiler2018,
    /// Morris, Fox & Zhu 1997's: each velocity component diffused alone; exact for a shear
    /// on a square lattice, but it damps rigid rotation.
    Morris1997,
}

/// What the walls' particles do in the viscous term.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Walls {
    /// No-slip at the wall's surface: each wall particle moves at minus the fluid's mean
    /// velocity around it (Adami, Hu & Adams 2012).
    NoSlip,
    /// At rest (SPlisHSPlasH's boundary viscosity with mu_b = mu_i): the fluid slips by about
    /// two particle radii (Morris' Laplacian) to eleven (Weiler's) behind the wall.
    AtRest,
    /// No viscous term with the walls.
    Slip,
}

/// `[viscosity]` with `method = "weiler2018"`; the coefficient is each material's viscosity.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Settings {
    #[serde(rename = "method")]
    _method: String,
    /// Converged at |r| <= tolerance |dv| (dv: the velocity change). Default 0.01.
    #[serde(default = "default_tolerance")]
    tolerance: f64,
    /// Default 100.
    #[serde(default = "default_max_iterations")]
    max_iterations: u32,
    /// "implicit" (default) or "explicit" (the same Laplacian, a = L v / rho).
    #[serde(default = "default_form")]
    form: String,
    /// "no_slip" (default), "at_rest" or "slip".
    #[serde(default = "default_walls")]
    walls: String,
    /// "weiler2018" (default) or "morris1997".
    #[serde(default = "default_operator")]
    operator: String,
}

fn default_tolerance() -> f64 {
    0.01
}

fn default_max_iterations() -> u32 {
    100
}

fn default_form() -> String {
    "implicit".into()
}

fn default_walls() -> String {
    "no_slip".into()
}

fn default_operator() -> String {
    "weiler2018".into()
}

fn plan(setup: &Setup) -> Result<Option<Box<dyn Method>>, SceneError> {
    let Some(settings) = methods::settings::<Settings>(setup, "viscosity", "weiler2018")? else {
        return Ok(None);
    };
    let c = Check { file: &setup.file };
    let mut conv =
        velocity_solve::convergence(&c, "viscosity", settings.tolerance, settings.max_iterations)?;
    let form = c.one_of(
        "viscosity.form",
        &settings.form,
        &[("implicit", Form::Implicit), ("explicit", Form::Explicit)],
    )?;
    let walls = c.one_of(
        "viscosity.walls",
        &settings.walls,
        &[
            ("no_slip", Walls::NoSlip),
            ("at_rest", Walls::AtRest),
            ("slip", Walls::Slip),
        ],
    )?;
    let laplacian = c.one_of(
        "viscosity.operator",
        &settings.operator,
        &[
            ("weiler2018", Laplacian::Weiler2018),
            ("morris1997", Laplacian::Morris1997),
        ],
    )?;
    // the surface tension joins the implicit solve, which then meets the tighter settings
    let joint = match form {
        Form::Implicit => jeske2023::joint_convergence(setup)?,
        Form::Explicit => None,
    };
    if let Some(other) = joint {
        conv = velocity_solve::tighter(conv, other);
    }
    Ok(Some(Box::new(Weiler2018 {
        nu: super::coefficient(setup)?,
        laplacian,
        conv,
        form,
        walls,
        joint: joint.is_some(),
    })))
}

/// Whether a scene's viscosity is this method's implicit form (the solve the surface tension
/// joins).
pub fn solves_implicitly(setup: &Setup) -> Result<bool, SceneError> {
    let settings = methods::settings::<Settings>(setup, "viscosity", "weiler2018")?;
    Ok(settings.is_some_and(|s| s.form == "implicit"))
}

/// The implicit viscosity as a scene sets it: one nu (m^2/s) or None for each particle's mu(T).
#[derive(Debug)]
pub struct Weiler2018 {
    nu: Option<f64>,
    laplacian: Laplacian,
    conv: Convergence,
    form: Form,
    walls: Walls,
    /// The surface tension (Jeske 2023) is solved in the same system.
    joint: bool,
}

/// Keep in sync with `WeilerParams` in shaders/viscosity_weiler2018.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
struct WeilerParams {
    walls: f32,
    morris: u32,
    mirror: u32,
    joint: u32,
    /// The fluid's one dynamic viscosity (Pa s), nu rho0_ref as f32 (the product the GPU took
    /// before); 0: each particle's nu_i rho0_i.
    mu: f32,
    _pad: [f32; 3],
}

impl Weiler2018 {
    fn implicit(&self) -> bool {
        self.form == Form::Implicit
    }
}

impl Method for Weiler2018 {
    fn name(&self) -> &'static str {
        NAME
    }

    fn slots(&self) -> &'static [Slot] {
        &[Slot::Forces]
    }

    fn describe(&self) -> String {
        let form = match self.form {
            Form::Implicit => format!(
                "implicit, conjugate gradients with block Jacobi to {:e} of the velocity change, \
                 at most {} iterations",
                self.conv.tolerance, self.conv.max_iterations
            ),
            Form::Explicit => "explicit form of the same Laplacian".into(),
        };
        let walls = match self.walls {
            Walls::NoSlip => "no-slip walls (mirrored velocities)",
            Walls::AtRest => "walls at rest",
            Walls::Slip => "slip walls",
        };
        let nu = match self.nu {
            Some(nu) => format!("nu = {nu:.3e} m^2/s"),
            None => "nu = mu(T) / rho0 from the material tables".into(),
        };
        let operator = match self.laplacian {
            Laplacian::Weiler2018 => "",
            Laplacian::Morris1997 => " with the Laplacian of Morris 1997",
        };
        let joint = match self.joint {
            true => ", one system with the surface tension",
            false => "",
        };
        format!("viscosity: Weiler 2018{operator} ({form}{joint}), {walls}, {nu}")
    }

    fn fields(&self, setup: &Setup) -> Vec<Field> {
        let n = setup.fluid_positions.len() as u64;
        let nb = setup.boundary_positions.len() as u64;
        let mut out = vec![
            super::nu_field(NAME, setup),
            Field::new(NAME, B, Per::Fluid, n, 16),
            Field::new(NAME, WALL_MEAN, Per::Boundary, nb, 16),
        ];
        if self.implicit() {
            out.extend([
                Field::new(NAME, DV, Per::Fluid, n, 16).persistent(),
                Field::new(NAME, PRECONDITIONER, Per::Fluid, n, 48),
            ]);
            out.extend(CG.fields(NAME, Per::Fluid, n));
        } else {
            out.extend([
                Field::new(NAME, CG.p, Per::Fluid, n, 16),
                Field::new(NAME, CG.ap, Per::Fluid, n, 16),
                Field::new(NAME, CG.control, Per::Other, 1, 16),
            ]);
        }
        out
    }

    fn columns(&self, _setup: &Setup) -> Vec<&'static str> {
        if self.implicit() {
            COLUMNS.to_vec()
        } else {
            Vec::new()
        }
    }

    fn shaders(&self) -> &'static [&'static str] {
        &[
            "viscosity_weiler2018",
            "viscosity_of_temperature",
            "linear_cg",
            "linear_dot",
        ]
    }

    fn init(&self, ctx: &GpuContext, setup: &Setup, fields: &Fields) {
        if let Some(nu) = self.nu {
            let values = vec![nu as f32; setup.fluid_positions.len()];
            ctx.queue
                .write_buffer(fields.buffer(NU), 0, bytemuck::cast_slice(&values));
        }
    }

    fn build(&self, b: &mut Build) -> Box<dyn Stage> {
        let ctx = b.ctx;
        let f = |name: &str| b.fields.buffer(name);
        let uniform = buffers::uniform(
            ctx,
            "viscosity.weiler2018.params",
            &WeilerParams {
                walls: (self.walls != Walls::Slip) as u32 as f32,
                morris: (self.laplacian == Laplacian::Morris1997) as u32,
                mirror: (self.walls == Walls::NoSlip) as u32,
                joint: self.joint as u32,
                mu: self
                    .nu
                    .map_or(0.0, |nu| nu as f32 * b.setup.rest_density as f32),
                _pad: [0.0; 3],
            },
        );
        let implicit = self.implicit();
        let mut all: Vec<(u32, &wgpu::Buffer)> = vec![
            (0, b.params),
            (1, f(state::POS)),
            (3, f(state::RHO)),
            (4, f(grid::NBRS)),
            (5, f(grid::NBR_COUNT)),
            (6, f(state::ACCEL)),
            (7, f(boundary::akinci2012::POS)),
            (8, f(NU)),
            (9, f(CG.p)),
            (10, f(CG.ap)),
            (14, f(grid::NBRS)),
            (15, f(B)),
            (17, &uniform),
            (18, f(CG.control)),
            (2, f(state::VEL)),
            (19, f(grid::FLUID_GRID.cell_start)),
            (20, f(WALL_MEAN)),
            (21, f(boundary::akinci2012::VEL)),
            // the solution: dv (implicit), or b for the explicit form (a += b / dt)
            (16, f(if implicit { DV } else { B })),
        ];
        if implicit {
            all.extend([(11, f(CG.r)), (12, f(CG.z)), (13, f(PRECONDITIONER))]);
        }
        // the joint term's b and diagonal; without one, unread buffers of their types
        all.extend(match self.joint {
            true => [(22, f(jeske2023::B)), (23, f(jeske2023::DIAGONAL))],
            false => [(22, f(CG.p)), (23, f(state::RHO))],
        });
        let pass = |entry: &str, bindings: &[u32]| {
            buffers::entry_pass(ctx, "viscosity_weiler2018", entry, &all, bindings)
        };
        let pairs = [0, 1, 3, 4, 5, 7, 8, 14, 17];
        let with = |extra: &[u32]| [&pairs[..], extra].concat();
        let passes = Passes {
            apply: pass("apply", &with(&[9, 10, 18])),
            precondition: implicit.then(|| pass("precondition", &[0, 11, 12, 13, 18])),
            n: b.fields.field(state::POS).entries as u32,
        };
        let rhs = pass("rhs", &[0, 1, 3, 5, 7, 8, 9, 10, 14, 15, 17, 20, 21, 22]);
        let mirror = (self.walls == Walls::NoSlip).then(|| pass("mirror", &[0, 1, 2, 7, 19, 20]));
        let block = implicit.then(|| pass("block", &with(&[13, 23])));
        let accelerate = pass("accelerate", &[0, 6, 16]);
        Box::new(Weiler2018Stage {
            nu_pass: self.nu.is_none().then(|| NuOfTemperature::new(b)),
            solve: implicit.then(|| {
                let what = match self.joint {
                    true => "viscosity and surface tension",
                    false => "viscosity",
                };
                VelocitySolve::new(ctx, b.fields, &CG, self.conv, what, COLUMNS)
            }),
            joint_terms: std::mem::take(&mut b.joint_terms),
            passes,
            mirror,
            n_boundary: b.setup.boundary_positions.len() as u32,
            rhs,
            block,
            accelerate,
            vel: f(state::VEL).clone(),
            p: f(CG.p).clone(),
            control: f(CG.control).clone(),
            _uniform: uniform,
        })
    }
}

/// The method's part of the solve: the operator and the preconditioner.
struct Passes {
    apply: (wgpu::ComputePipeline, wgpu::BindGroup),
    /// The implicit form's.
    precondition: Option<(wgpu::ComputePipeline, wgpu::BindGroup)>,
    n: u32,
}

impl Operator for Passes {
    fn encode_apply(&self, e: &mut Encoding) {
        e.dispatch(
            "viscosity.weiler2018.apply",
            &self.apply.0,
            &self.apply.1,
            self.n,
        );
    }

    fn encode_precondition(&self, e: &mut Encoding) {
        if let Some((pipeline, bind_group)) = &self.precondition {
            e.dispatch(
                "viscosity.weiler2018.precondition",
                pipeline,
                bind_group,
                self.n,
            );
        }
    }
}

pub struct Weiler2018Stage {
    nu_pass: Option<NuOfTemperature>,
    /// The implicit form's solve.
    solve: Option<VelocitySolve>,
    passes: Passes,
    /// The surface tension's part of the operator, where it joins the solve.
    joint_terms: Vec<JointTerm>,
    /// No-slip walls: the fluid's mean velocity at each wall particle.
    mirror: Option<(wgpu::ComputePipeline, wgpu::BindGroup)>,
    n_boundary: u32,
    rhs: (wgpu::ComputePipeline, wgpu::BindGroup),
    /// The implicit form's preconditioner.
    block: Option<(wgpu::ComputePipeline, wgpu::BindGroup)>,
    accelerate: (wgpu::ComputePipeline, wgpu::BindGroup),
    vel: wgpu::Buffer,
    p: wgpu::Buffer,
    control: wgpu::Buffer,
    _uniform: wgpu::Buffer,
}

impl Stage for Weiler2018Stage {
    /// b = dt/rho L v and the preconditioner, the solve for dv (implicit form), then a += dv / dt
    /// (or b / dt, explicit form).
    fn encode(&mut self, _slot: Slot, e: &mut Encoding) -> Result<(), GpuError> {
        let n = self.passes.n;
        if let Some(nu) = &self.nu_pass {
            nu.encode(e, n);
        }
        // the operator's passes check the control block: the last solve left it done
        e.encoder().clear_buffer(&self.control, 0, None);
        e.encoder()
            .copy_buffer_to_buffer(&self.vel, 0, &self.p, 0, n as u64 * 16);
        self.passes.encode_apply(e);
        if let Some((pipeline, bind_group)) = &self.mirror {
            e.dispatch(
                "viscosity.weiler2018.mirror",
                pipeline,
                bind_group,
                self.n_boundary,
            );
        }
        e.dispatch("viscosity.weiler2018.rhs", &self.rhs.0, &self.rhs.1, n);
        if let Some((pipeline, bind_group)) = &self.block {
            e.dispatch("viscosity.weiler2018.block", pipeline, bind_group, n);
        }
        if let Some(solve) = &mut self.solve {
            let op = Joint {
                own: &self.passes,
                terms: &self.joint_terms,
            };
            solve.solve(e, &op)?;
        }
        e.dispatch(
            "viscosity.weiler2018.accelerate",
            &self.accelerate.0,
            &self.accelerate.1,
            n,
        );
        Ok(())
    }

    fn finish(
        &mut self,
        _read: &crate::gpu::buffers::Readout,
        r: &mut StepReport,
    ) -> Result<(), String> {
        match &self.solve {
            Some(solve) => solve.finish(r),
            None => Ok(()),
        }
    }

    fn solves(&self) -> Vec<SolveEnd> {
        self.solve.iter().map(|s| s.end()).collect()
    }

    fn redo(&mut self) {
        if let Some(solve) = &mut self.solve {
            solve.redo();
        }
    }

    fn save(&self) -> serde_json::Value {
        match &self.solve {
            Some(solve) => solve.save(),
            None => serde_json::Value::Null,
        }
    }

    fn restore(&mut self, state: &serde_json::Value) -> Result<(), String> {
        match &mut self.solve {
            Some(solve) => solve.restore(state),
            None => Ok(()),
        }
    }
}
