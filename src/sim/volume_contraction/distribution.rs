//! The baselines the seed reports as failing its Figure 4 column (section 3.3): support radii
//! that follow the particle distribution instead of the rest density. The rest density still
//! follows the program rho0(t) = factor(t) rho0_ref (`rest_density_scale`, the same for every
//! particle: params.rest_scale, shaders/shared/particles.wgsl); after each step the stage
//! writes each particle's radius for the next one into pos.w
//! (shaders/volume_contraction_distribution.wgsl):
//! - `method = "li_density"`, after Li et al. (the seed's ref. [22]): from the SPH-estimated
//!   density rho_i of the step, h_i = h (rho0_ref / rho_i)^(1/d), the geometric rule with rho_i
//!   in place of rho0_i (the h(rho) relation of variable-h SPH, Price 2012). Where rho_i falls
//!   short of rho0 (a free surface, a lone particle) the radius grows; a lone particle's by
//!   about 1.5 times per step.
//! - `method = "winchenbach2017"`, after Winchenbach, Hochstetter & Kolb 2017: the radius
//!   scaled towards a target neighbour count, h_i (N_target / N_i)^(1/d), N_i the particle and
//!   its fluid and boundary neighbours within reach in the step's lists. At a free surface a
//!   particle has about half the target at any radius, so its radius grows every step.
//!
//! With `support_cap` no radius passes the cap (the "maximum neighbourhood search radius" the
//! seed says both need); without, the neighbour grid reaches twice the largest geometric
//! radius of the program, and a radius beyond that stops the run with a diagnosis.
//! CPU twin: src/cpu/volume_contraction.rs (`li_density_support`, `winchenbach_support`).

use super::{
    check_program, next_rate, report_support_max, status_field, support_view, REST_RATE, STATUS,
    SUPPORT_MAX_COLUMN,
};
use crate::cpu::volume_contraction::geometric_support;
use crate::error::{GpuError, SceneError};
use crate::gpu::buffers::{self, Part, Readout};
use crate::gpu::GpuContext;
use crate::scene::{methods, Check, Setup};
use crate::sim::encoding::Encoding;
use crate::sim::fields::{Field, Fields, Per, View};
use crate::sim::grid;
use crate::sim::params::vec4;
use crate::sim::schedule::{Build, Method, Registration, Slot, Stage};
use crate::sim::state;
use crate::sim::stats::StepReport;
use bytemuck::{Pod, Zeroable};

pub const LI_DENSITY: Registration = Registration {
    category: Some(("volume_contraction", "li_density")),
    plan: plan_li,
};

pub const WINCHENBACH2017: Registration = Registration {
    category: Some(("volume_contraction", "winchenbach2017")),
    plan: plan_winchenbach,
};

/// Without a cap the neighbour grid reaches this many times the program's largest geometric
/// radius.
const UNCAPPED_REACH: f64 = 2.0;

/// Which distribution rule.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Rule {
    LiDensity,
    Winchenbach2017,
}

impl Rule {
    fn method(self) -> &'static str {
        match self {
            Rule::LiDensity => "li_density",
            Rule::Winchenbach2017 => "winchenbach2017",
        }
    }
}

/// `[volume_contraction]` with `method = "li_density"` or `"winchenbach2017"`.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Settings {
    #[serde(rename = "method")]
    _method: String,
    /// rho0(t) / rho0_ref as rows [time (s), factor]: as for `geometric`; required (a density
    /// table over temperature is the geometric method's only).
    rest_density_scale: Option<Vec<[f64; 2]>>,
    /// The largest support radius (m), at least the sampled one (4 R). Default: none, the
    /// radius is not bounded (the run stops once it passes the neighbour grid's reach).
    support_cap: Option<f64>,
    /// `winchenbach2017` only: the neighbour count N_target, the particle itself included,
    /// more than 1. Default: the sampled lattice's count within h = 4 R, the points at
    /// exactly h counted half: 11 in 2D, 30 in 3D.
    target_neighbours: Option<f64>,
}

fn plan_li(setup: &Setup) -> Result<Option<Box<dyn Method>>, SceneError> {
    plan(setup, Rule::LiDensity)
}

fn plan_winchenbach(setup: &Setup) -> Result<Option<Box<dyn Method>>, SceneError> {
    plan(setup, Rule::Winchenbach2017)
}

fn plan(setup: &Setup, rule: Rule) -> Result<Option<Box<dyn Method>>, SceneError> {
    let Some(settings) = methods::settings::<Settings>(setup, "volume_contraction", rule.method())?
    else {
        return Ok(None);
    };
    let c = Check { file: &setup.file };
    let key = "volume_contraction.rest_density_scale";
    let Some(program) = settings.rest_density_scale else {
        return c.fail(
            key,
            format!(
                "missing: `{}` takes the rest density from a program rho0(t), rows [time (s), \
                 factor of the material's density]",
                rule.method()
            ),
        );
    };
    check_program(&c, key, &program)?;
    if setup.scene.heat.is_some() {
        return c.fail(
            "volume_contraction.method",
            format!(
                "`{}` is a baseline for the rest-density program without [heat]; rho0(T) takes \
                 method = \"geometric\"",
                rule.method()
            ),
        );
    }
    refuse_unsupported(&c, setup)?;
    if let Some(cap) = settings.support_cap {
        if !(cap.is_finite() && cap >= setup.h) {
            return c.fail(
                "volume_contraction.support_cap",
                format!(
                    "{cap} m must be at least the sampled support radius {:.4e} m",
                    setup.h
                ),
            );
        }
    }
    let target = match (rule, settings.target_neighbours) {
        (Rule::LiDensity, Some(_)) => {
            return c.fail(
                "volume_contraction.target_neighbours",
                "only `winchenbach2017` takes a neighbour count",
            )
        }
        (Rule::Winchenbach2017, Some(n)) if !(n.is_finite() && n > 1.0) => {
            return c.fail(
                "volume_contraction.target_neighbours",
                format!("{n} must be more than 1 (the particle itself counts)"),
            )
        }
        (_, Some(n)) => n,
        (_, None) => lattice_count(setup.dim),
    };
    let rho_min = program.iter().map(|r| r[1]).fold(f64::INFINITY, f64::min);
    let geometric_max = geometric_support(setup.h, 1.0, rho_min, setup.dim).max(setup.h);
    Ok(Some(Box::new(Distribution {
        rule,
        program,
        cap: settings.support_cap,
        target,
        support_max: settings
            .support_cap
            .unwrap_or(UNCAPPED_REACH * geometric_max),
    })))
}

/// The sampled lattice's neighbour count within h = 2 spacings, the particle itself included
/// and the points at exactly h counted half: 2D 9 + 4 / 2, 3D 27 + 6 / 2. The lists hold pairs
/// strictly within reach, so the sampled interior counts 9 (27) and its radii grow by (11 /
/// 9)^(1/2) (3D (30 / 27)^(1/3)) in the first step, then hunt between the lattice's shells:
/// a count rule on a lattice has no radius at its target.
fn lattice_count(dim: u32) -> f64 {
    if dim == 3 {
        30.0
    } else {
        11.0
    }
}

/// A distribution rule as a scene sets it.
#[derive(Clone, Debug)]
pub struct Distribution {
    rule: Rule,
    /// rho0(t) / rho0_ref as rows [time (s), factor].
    program: Vec<[f64; 2]>,
    /// The largest radius (m), if capped.
    cap: Option<f64>,
    /// winchenbach2017's N_target.
    target: f64,
    /// The neighbour grid's reach (m): the cap, or twice the largest geometric radius.
    support_max: f64,
}

/// Keep in sync with `Rule` in shaders/volume_contraction_distribution.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
struct RuleParams {
    /// The largest radius (m); 0: none.
    cap: f32,
    /// winchenbach2017's N_target.
    neighbours: f32,
    /// The rest density's rate over the next step (1/s).
    rate: f32,
    _pad: f32,
}

impl Method for Distribution {
    fn name(&self) -> &'static str {
        match self.rule {
            Rule::LiDensity => "volume_contraction.li_density",
            Rule::Winchenbach2017 => "volume_contraction.winchenbach2017",
        }
    }

    fn slots(&self) -> &'static [Slot] {
        &[Slot::Advanced]
    }

    fn describe(&self) -> String {
        let rule = match self.rule {
            Rule::LiDensity => "from the SPH density (after Li et al.)".to_string(),
            Rule::Winchenbach2017 => format!(
                "from a target of {} neighbours (after Winchenbach et al. 2017)",
                self.target
            ),
        };
        let cap = match self.cap {
            Some(c) => format!("capped at {c:.4e} m"),
            None => format!(
                "uncapped (the run stops past the grid's reach {:.4e} m)",
                self.support_max
            ),
        };
        format!(
            "volume contraction baseline: support radius {rule}, {cap}; rest density program \
             of {} rows",
            self.program.len()
        )
    }

    fn shaders(&self) -> &'static [&'static str] {
        &["volume_contraction_distribution"]
    }

    fn views(&self, _setup: &Setup) -> Vec<View> {
        vec![support_view()]
    }

    fn columns(&self, _setup: &Setup) -> Vec<&'static str> {
        vec![SUPPORT_MAX_COLUMN]
    }

    fn fields(&self, setup: &Setup) -> Vec<Field> {
        let n = setup.fluid_positions.len() as u64;
        vec![
            Field::new(self.name(), REST_RATE, Per::Fluid, n, 4).sorted(),
            status_field(self.name()),
        ]
    }

    fn support_radius_max(&self) -> Option<f64> {
        Some(self.support_max)
    }

    fn rest_density_program(&self) -> Option<Vec<[f64; 2]>> {
        Some(self.program.clone())
    }

    /// The sampled radius into pos.w.
    fn init(&self, ctx: &GpuContext, setup: &Setup, fields: &Fields) {
        let h = setup.h as f32;
        let pos: Vec<[f32; 4]> = setup.fluid_positions.iter().map(|p| vec4(*p, h)).collect();
        ctx.queue
            .write_buffer(fields.buffer(state::POS), 0, bytemuck::cast_slice(&pos));
    }

    fn build(&self, b: &mut Build) -> Box<dyn Stage> {
        let uniform = buffers::uniform(
            b.ctx,
            "volume_contraction.distribution.rule",
            &RuleParams {
                cap: 0.0,
                neighbours: 0.0,
                rate: 0.0,
                _pad: 0.0,
            },
        );
        let f = |name: &str| b.fields.buffer(name);
        // the density rule reads the density, the count rule the lists' counts
        let (entry, input) = match self.rule {
            Rule::LiDensity => ("li_density", 3),
            Rule::Winchenbach2017 => ("winchenbach2017", 4),
        };
        let (pipeline, bind_group) = buffers::entry_pass(
            b.ctx,
            "volume_contraction_distribution",
            entry,
            &[
                (0, b.params),
                (1, &uniform),
                (2, f(state::POS)),
                (3, f(state::RHO)),
                (4, f(grid::NBR_COUNT)),
                (5, f(REST_RATE)),
                (6, f(STATUS)),
                (7, f(state::IDS)),
            ],
            &[0, 1, 2, input, 5, 6, 7],
        );
        Box::new(DistributionStage {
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

pub struct DistributionStage {
    method: Distribution,
    uniform: wgpu::Buffer,
    pipeline: wgpu::ComputePipeline,
    bind_group: wgpu::BindGroup,
    status_buffer: wgpu::Buffer,
    status: Part<u32>,
    n: u32,
}

impl Stage for DistributionStage {
    /// The support radii of the next step from this step's density or neighbour counts, and
    /// the program's rate over the next step.
    fn encode(&mut self, _slot: Slot, e: &mut Encoding) -> Result<(), GpuError> {
        e.ctx.queue.write_buffer(
            &self.uniform,
            0,
            bytemuck::bytes_of(&RuleParams {
                cap: self.method.cap.unwrap_or(0.0) as f32,
                neighbours: self.method.target as f32,
                rate: next_rate(&self.method.program, e.time, e.dt) as f32,
                _pad: 0.0,
            }),
        );
        e.encoder().clear_buffer(&self.status_buffer, 0, None);
        e.dispatch(
            "volume_contraction.distribution",
            &self.pipeline,
            &self.bind_group,
            self.n,
        );
        Ok(())
    }

    /// The step's largest radius as a column; a radius past the neighbour grid's reach stops
    /// the run (the next lists would miss neighbours).
    fn finish(&mut self, read: &Readout, report: &mut StepReport) -> Result<(), String> {
        let status = read.get(self.status);
        let largest = report_support_max(&status, report);
        if status[1] > 0 {
            return Err(format!(
                "the support radius from the particle distribution ({}) grew to {largest:.4e} m \
                 (particle {} among others), past the neighbour grid's reach {:.4e} m, {} times \
                 the largest geometric radius: such a radius grows where a particle has few \
                 neighbours (a free surface, a lone droplet; a lone particle's without bound); \
                 set volume_contraction.support_cap",
                self.method.rule.method(),
                status[1] - 1,
                self.method.support_max,
                UNCAPPED_REACH
            ));
        }
        Ok(())
    }
}

/// Refuses what the baselines do not take: the surface tension methods and Weiler 2018 (their
/// CPU twins take the geometric rest density only; the geometric method takes every stage).
fn refuse_unsupported(c: &Check, setup: &Setup) -> Result<(), SceneError> {
    let unsupported = [
        ("surface_tension", "jeske2023"),
        ("surface_tension", "akinci2013"),
        ("viscosity", "weiler2018"),
    ];
    let runs = "DFSPH and viscosity monaghan2005";
    for (category, method) in unsupported {
        if methods::chosen(&setup.scene, category) == Ok(method) {
            return c.fail(
                "volume_contraction.method",
                format!(
                    "{category}.method = \"{method}\" does not take per-particle support radii \
                     with this method yet; it runs with {runs}"
                ),
            );
        }
    }
    Ok(())
}
