//! The step as a schedule of stages (docs/design.md). A method is a stage: a
//! `Method` (its settings from the scene, checked; the fields, views and stats columns it adds;
//! no GPU) that builds a `Stage` (its buffers, pipelines, passes and readback). The registry
//! lists every method in the order its stages run within a slot; a scene's schedule holds the
//! methods it asks for. The simulation's own passes run at fixed points of the slots: the
//! neighbour grid at the start of `Neighbours`, v* = v + dt (g + a) at the start of `Integrate`,
//! x += dt v with the step's statistics at the end of `Advect` (before `Advanced`).

use super::control::SolveEnd;
use super::fields::{Field, View};
use super::readout::FrameData;
use super::stats::StepReport;
use crate::error::{GpuError, SceneError};
use crate::gpu::buffers::{ReadPlan, Readout};
use crate::gpu::GpuContext;
use crate::scene::Setup;

/// Where in the operator splitting a stage's work goes, in the order of a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Slot {
    /// Before the first step only (`Simulation::prepare`): state that follows from the
    /// initial arrays.
    Initial,
    /// Before the first step only: `pressure.initial_relaxation`'s position-only solves
    /// (each followed by `Advect`).
    Relax,
    /// After the neighbour sort and lists (the start of every step).
    Neighbours,
    /// The pressure solver's per-step factors and the density.
    Factor,
    DivergenceSolve,
    /// Non-pressure accelerations, added to `fluid.accel` (cleared before this slot).
    Forces,
    /// After v* = v + dt (g + a).
    Integrate,
    DensitySolve,
    /// After both solves, with the positions, lists and multipliers they used.
    AfterSolve,
    Heat,
    /// Before x += dt v.
    Advect,
    /// After x += dt v and the step's statistics: what the next step starts from (the volume
    /// contraction's support radii, which the next neighbour lists need).
    Advanced,
}

impl Slot {
    /// The slots of a step, in order; the flow slots only run with `flow.enabled`.
    pub const STEP: [Slot; 10] = [
        Slot::Neighbours,
        Slot::Factor,
        Slot::DivergenceSolve,
        Slot::Forces,
        Slot::Integrate,
        Slot::DensitySolve,
        Slot::AfterSolve,
        Slot::Heat,
        Slot::Advect,
        Slot::Advanced,
    ];

    /// Runs only when particles move.
    pub fn is_flow(self) -> bool {
        matches!(
            self,
            Slot::Relax
                | Slot::DivergenceSolve
                | Slot::Forces
                | Slot::Integrate
                | Slot::DensitySolve
                | Slot::AfterSolve
        )
    }
}

/// A method as a scene configures it: everything about it that needs no GPU.
pub trait Method: std::fmt::Debug + Send + Sync {
    /// The stage's name: pipeline labels start with it; `smelt check` and run.json show it.
    fn name(&self) -> &'static str;
    /// The slots its stage records work in.
    fn slots(&self) -> &'static [Slot];
    /// One line for `smelt check`: the method and its settings as resolved.
    fn describe(&self) -> String;
    /// The GPU arrays it adds.
    fn fields(&self, _setup: &Setup) -> Vec<Field> {
        Vec::new()
    }
    /// The output quantities it offers (frames, probes, pictures), after the simulation's own.
    fn views(&self, _setup: &Setup) -> Vec<View> {
        Vec::new()
    }
    /// The stats.csv columns it appends (after the simulation's own), one value each per step.
    fn columns(&self, _setup: &Setup) -> Vec<&'static str> {
        Vec::new()
    }
    /// The shader stages its passes use (the adapter's binding limits are checked on them).
    fn shaders(&self) -> &'static [&'static str];
    /// Position-only solves before the first step (the `Relax` slot), when it has them.
    fn relaxations(&self) -> u32 {
        0
    }
    /// The largest time step it allows (s); infinite when it sets none.
    fn dt_limit(&self) -> f64 {
        f64::INFINITY
    }
    /// The largest support radius it gives a fluid particle (m), where it sets each particle's
    /// own (volume contraction); the neighbour grid's cells are at least this wide.
    fn support_radius_max(&self) -> Option<f64> {
        None
    }
    /// rho0(t) / rho0_ref of the whole fluid as rows [time (s), factor], where the method sets
    /// the rest density apart from the support radii (params.rest_scale): the baselines whose
    /// radius follows the particle distribution. None: the rest density follows from each
    /// particle's radius, or is the material's.
    fn rest_density_program(&self) -> Option<Vec<[f64; 2]>> {
        None
    }
    /// Writes the initial values of its fields (after allocation, before the boundary sort).
    fn init(&self, _ctx: &GpuContext, _setup: &Setup, _fields: &super::fields::Fields) {}
    /// Its stage: buffers, pipelines and bind groups, built once.
    fn build(&self, b: &mut Build) -> Box<dyn Stage>;
}

/// What a stage is built from.
pub struct Build<'a> {
    pub ctx: &'a GpuContext,
    pub setup: &'a Setup,
    /// The SimParams uniform.
    pub params: &'a wgpu::Buffer,
    pub fields: &'a super::fields::Fields,
    /// What every step reads back: a stage adds the buffers its `finish` reads.
    pub readback: &'a mut ReadPlan,
    /// The terms that join a later stage's solve (sim::linear::velocity_solve): the surface
    /// tension's, built before the implicit viscosity that takes them.
    pub joint_terms: Vec<super::linear::velocity_solve::JointTerm>,
}

/// A stage as `Any`, for the tests and diagnostics that look at one stage's state
/// (`Simulation::stage`); every stage has it.
pub trait AsAny: std::any::Any {
    fn as_any(&self) -> &dyn std::any::Any;
}

impl<T: std::any::Any> AsAny for T {
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

/// A method's GPU part.
pub trait Stage: AsAny {
    /// Records its work for `slot` (one of its method's slots).
    fn encode(&mut self, slot: Slot, e: &mut super::encoding::Encoding) -> Result<(), GpuError>;
    /// After the step's readback: its stats columns (`report.columns`) and report values, and
    /// the diagnosis that stops the run (a sentence naming the quantity and a particle).
    fn finish(&mut self, _read: &Readout, _report: &mut StepReport) -> Result<(), String> {
        Ok(())
    }
    /// How the solves it ran in this attempt of the step, up to the end of `DensitySolve`,
    /// ended: the step controller redoes the step when one did not converge (sim::control).
    fn solves(&self) -> Vec<SolveEnd> {
        Vec::new()
    }
    /// The step is redone from its start at a smaller dt: host state that this attempt
    /// changed goes back to its value at the step's start (the sorted fields are restored).
    fn redo(&mut self) {}
    /// After the last relaxation (the `Relax` slot), before the first step.
    fn relaxed(&mut self, _e: &mut super::encoding::Encoding) {}
    /// Adds what it keeps on the host to a frame read for output (the force probes' means).
    fn frame(&self, _frame: &mut FrameData) {}
    /// An output time has been written: means over the output interval start again.
    fn output(&mut self) {}
    /// Host state that a resumed run needs (for checkpoints).
    fn save(&self) -> serde_json::Value {
        serde_json::Value::Null
    }
    fn restore(&mut self, _state: &serde_json::Value) -> Result<(), String> {
        Ok(())
    }
}

/// One registry entry: the category table and method name that choose the method, where a
/// scene chooses it by name, and the function that reads and checks its settings.
#[derive(Clone, Copy)]
pub struct Registration {
    /// (`viscosity`, `monaghan2005`): the method is `method = "monaghan2005"` of
    /// `[viscosity]` (scene::methods); None for methods a scene's other settings ask for.
    pub category: Option<(&'static str, &'static str)>,
    pub plan: Plan,
}

/// Reads and checks a method's settings: None where the scene does not ask for it.
pub type Plan = fn(&Setup) -> Result<Option<Box<dyn Method>>, SceneError>;

/// Every method, in the order their stages run within a slot.
pub const REGISTRY: &[Registration] = &[
    super::pressure::dfsph::REGISTRATION,
    super::viscosity::monaghan2005::REGISTRATION,
    // before the implicit viscosity, whose solve it joins
    super::surface_tension::jeske2023::REGISTRATION,
    super::surface_tension::akinci2013::REGISTRATION,
    // after the implicit surface tension, whose gamma(T) it reads
    super::surface_tension::marangoni::REGISTRATION,
    super::viscosity::weiler2018::REGISTRATION,
    super::boundary::akinci2012_force::REGISTRATION,
    super::boundary::rigid_motion::REGISTRATION,
    super::thermal::enthalpy::REGISTRATION,
    super::solid::freeze::REGISTRATION,
    // after the heat stage, whose temperatures it reads, in the slot after x += dt v
    super::volume_contraction::geometric::REGISTRATION,
    // the baselines whose radius follows the particle distribution
    super::volume_contraction::distribution::LI_DENSITY,
    super::volume_contraction::distribution::WINCHENBACH2017,
];

/// The methods a scene asks for, in registry order.
#[derive(Debug, Default)]
pub struct Schedule {
    pub methods: Vec<Box<dyn Method>>,
}

impl Schedule {
    /// The scene's methods from the registry.
    pub fn new(setup: &Setup) -> Result<Schedule, SceneError> {
        Schedule::from_registry(setup, REGISTRY)
    }

    /// The scene's methods from another registry (a test's, with a method of its own).
    pub fn from_registry(setup: &Setup, registry: &[Registration]) -> Result<Schedule, SceneError> {
        let c = crate::scene::Check { file: &setup.file };
        for (category, _) in crate::scene::methods::categories(&setup.scene) {
            let chosen = crate::scene::methods::chosen(&setup.scene, category)
                .map_err(|r| c.error(format!("{category}.method"), r))?;
            let known: Vec<&str> = std::iter::once("none")
                .chain(
                    registry
                        .iter()
                        .filter_map(|r| r.category.filter(|(k, _)| *k == category).map(|(_, m)| m)),
                )
                .collect();
            if !known.contains(&chosen) {
                return c.fail(
                    format!("{category}.method"),
                    format!("no method `{chosen}`; known: {}", known.join(", ")),
                );
            }
            // without a method nothing reads the rest of the table: refuse it, not ignore it
            let table = crate::scene::methods::categories(&setup.scene)
                .into_iter()
                .find_map(|(k, t)| (k == category).then_some(t).flatten());
            if let (Some(t), "none") = (table, chosen) {
                if let Some(key) = t.keys().find(|k| *k != "method") {
                    return c.fail(
                        format!("{category}.{key}"),
                        format!(
                            "a setting without a method (`{category}.method` is none): choose one of {}, or remove it",
                            known[1..].join(", ")
                        ),
                    );
                }
            }
        }
        let mut methods = Vec::new();
        for r in registry {
            if let Some(m) = (r.plan)(setup)? {
                methods.push(m);
            }
        }
        Ok(Schedule { methods })
    }

    /// The method of this name, if the scene has it.
    pub fn method(&self, name: &str) -> Option<&dyn Method> {
        self.methods
            .iter()
            .find(|m| m.name() == name)
            .map(|m| m.as_ref())
    }

    /// The largest support radius a method gives a particle (m), None where every particle
    /// keeps the scene's h.
    pub fn support_radius_max(&self) -> Option<f64> {
        self.methods
            .iter()
            .filter_map(|m| m.support_radius_max())
            .reduce(f64::max)
    }

    /// The smallest time-step limit of the methods (s).
    pub fn dt_limit(&self) -> f64 {
        self.methods
            .iter()
            .map(|m| m.dt_limit())
            .fold(f64::INFINITY, f64::min)
    }
}
