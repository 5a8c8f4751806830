//! Divergence-free SPH (DFSPH): Bender & Koschier, "Divergence-free SPH for incompressible and
//! viscous fluids", IEEE TVCG 23(3), 2017, doi 10.1109/TVCG.2016.2578335 (Alg. 2 and 3), in the
//! kappa form of SPlisHSPlasH 2.16 (../shared/REFERENCE-SPLISHSPLASH.md section 3).
//!
//! Slots: `Factor` (density, alpha, the divergence source, the Akinci boundary gradient sum;
//! dfsph_factor.wgsl), and with flow `DivergenceSolve` and `DensitySolve` (dfsph_source.wgsl
//! starts the constant-density solve), each a Jacobi solve on the solver driver (sim::linear;
//! jacobi.rs) closed by dfsph_apply.wgsl (v += dt a, the final kappa into the solver's state),
//! and `Relax` (`pressure.initial_relaxation`). The pressure acceleration reads (x_j, kappa_j)
//! as one vec4 from `dfsph.pos_kappa`, which each solver's initialisation and each Jacobi pass
//! write; `dfsph.kappa` and `dfsph.kappa_v` stay the solvers' state (warm start, checkpoints,
//! force probes). CPU reference: src/cpu/dfsph.rs.

mod jacobi;
mod settings;

use super::super::control::SolveEnd;
use super::super::encoding::Encoding;
use super::super::fields::{Field, Per, View, ViewValue};
use super::super::linear::{self, GpuDecides};
use super::super::schedule::{Build, Method, Registration, Slot, Stage};
use super::super::volume_contraction::REST_RATE;
use super::super::{boundary, grid, state, stats::StepReport};
use crate::error::{GpuError, SceneError};
use crate::gpu::{buffers, shaders};
use crate::scene::{Check, Setup};
use bytemuck::{Pod, Zeroable};
use glam::DVec3;
use jacobi::Jacobi;
pub use jacobi::Solver;
pub use settings::Pressure;

pub const REGISTRATION: Registration = Registration {
    category: None,
    plan,
};

const NAME: &str = "dfsph";

/// Constant-density solver unknown kappa = p / rho^2 (rho0 units, m^2/s^2), warm start.
pub const KAPPA: &str = "dfsph.kappa";
/// Divergence-free solver unknown, warm start.
pub const KAPPA_V: &str = "dfsph.kappa_v";
/// vec2: the factor alpha_i and the source term of the running solver (one load per Jacobi
/// pass).
pub const ALPHA_SOURCE: &str = "dfsph.alpha_source";
/// xyz: the Akinci boundary gradient sum gamma sum_b V_b grad W_ib of this step (dfsph_factor);
/// boundaries are static within a step, so the solver passes read it instead of looping over
/// the boundary neighbours.
pub const BOUNDARY_GRAD: &str = "dfsph.boundary_grad";
/// Each particle's residual of the last Jacobi iteration, summed by the convergence check.
pub const RESIDUAL: &str = "dfsph.residual";
/// (x_i, kappa_i) of the running solver.
pub const POS_KAPPA: &str = "dfsph.pos_kappa";

/// With gravity only, a fluid's mechanical energy (kinetic + potential, the potential energy
/// measured from the domain's lowest corner) can only fall. A step whose pressure solve ran to
/// its iteration limit and that leaves the energy more than this fraction of its value after
/// the first step above that value stops the run: the unconverged solve is feeding energy in.
/// Without gravity, or with volume contraction (a changing rest density moves the fluid's
/// centre of mass by design), there is no check. Converged solves are not judged: without the initial
/// relaxation they turn the sampled density error next to walls (up to 1.5 %) into velocity,
/// a kick that grows as 1 / dt.
const ENERGY_GROWTH_LIMIT: f64 = 0.05;

fn plan(setup: &Setup) -> Result<Option<Box<dyn Method>>, SceneError> {
    let p = &setup.scene.pressure;
    p.check(&Check { file: &setup.file })?;
    Ok(Some(Box::new(Dfsph {
        settings: p.clone(),
        flow: setup.scene.flow.enabled,
        dim: setup.dim,
        rest_density: setup.rest_density as f32,
        // along a periodic axis gravity has no potential energy (advect.wgsl): the check
        // judges the rest; none with volume contraction
        gravity: match setup.variable_support {
            true => 0.0,
            false => DVec3::from_array(std::array::from_fn(|a| {
                if setup.periodic[a] {
                    0.0
                } else {
                    setup.gravity[a]
                }
            }))
            .length(),
        },
    })))
}

/// DFSPH as a scene sets it.
#[derive(Debug)]
pub struct Dfsph {
    settings: Pressure,
    flow: bool,
    dim: u32,
    rest_density: f32,
    gravity: f64,
}

/// Keep in sync with `SolverParams` in shaders/shared/dfsph.wgsl (a test checks the members).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct SolverParams {
    pub neighbour_threshold: u32,
    pub mode: u32,
    pub warm_start_cap: f32,
    /// Fraction of the capped last-step kappa the solver starts from.
    pub warm_start: f32,
}

impl Dfsph {
    fn divergence_params(&self) -> (SolverParams, linear::Convergence) {
        let p = &self.settings;
        (
            SolverParams {
                neighbour_threshold: if self.dim == 3 { 20 } else { 7 },
                mode: 0,
                // a disabled divergence solver keeps kappa_v at zero
                warm_start_cap: if p.divergence_solver { 0.5 } else { 0.0 },
                // the divergence-free solve keeps the reference's 1/2
                warm_start: 0.5,
            },
            linear::Convergence {
                min_iterations: 1,
                max_iterations: p.divergence_max_iterations,
                tolerance: (p.divergence_error_percent / 100.0) as f32,
                dt_power: 1,
            },
        )
    }

    fn density_params(&self) -> (SolverParams, linear::Convergence) {
        let p = &self.settings;
        (
            SolverParams {
                neighbour_threshold: 0,
                mode: 1,
                warm_start_cap: 2.5e-4,
                warm_start: p.warm_start as f32,
            },
            linear::Convergence {
                min_iterations: p.min_iterations,
                max_iterations: p.max_iterations,
                tolerance: (p.density_error_percent / 100.0) as f32,
                dt_power: 0,
            },
        )
    }
}

impl Method for Dfsph {
    fn name(&self) -> &'static str {
        NAME
    }

    fn slots(&self) -> &'static [Slot] {
        if self.flow {
            &[
                Slot::Relax,
                Slot::Factor,
                Slot::DivergenceSolve,
                Slot::DensitySolve,
            ]
        } else {
            &[Slot::Factor]
        }
    }

    fn describe(&self) -> String {
        let p = &self.settings;
        format!(
            "DFSPH: density error {} %, divergence error {} %, iterations {}..{}, warm start {}, \
             initial relaxation {}, boundary volume scale {}",
            p.density_error_percent,
            p.divergence_error_percent,
            p.min_iterations,
            p.max_iterations,
            p.warm_start,
            p.initial_relaxation,
            p.boundary_volume_scale
        )
    }

    fn fields(&self, setup: &Setup) -> Vec<Field> {
        let n = setup.fluid_positions.len() as u64;
        vec![
            Field::new(NAME, KAPPA, Per::Fluid, n, 4).persistent(),
            Field::new(NAME, KAPPA_V, Per::Fluid, n, 4).persistent(),
            Field::new(NAME, ALPHA_SOURCE, Per::Fluid, n, 8),
            Field::new(NAME, BOUNDARY_GRAD, Per::Fluid, n, 16),
            Field::new(NAME, RESIDUAL, Per::Fluid, n, 4),
            Field::new(NAME, POS_KAPPA, Per::Fluid, n, 16),
        ]
    }

    /// Pressure (Pa).
    fn views(&self, _setup: &Setup) -> Vec<View> {
        vec![View {
            name: "pressure",
            value: ViewValue::Pressure {
                kappa: KAPPA,
                kappa_v: KAPPA_V,
                rho: state::RHO,
                rest_density: self.rest_density,
            },
        }]
    }

    fn relaxations(&self) -> u32 {
        if self.flow {
            self.settings.initial_relaxation
        } else {
            0
        }
    }

    fn shaders(&self) -> &'static [&'static str] {
        &[
            "dfsph_factor",
            "dfsph_source",
            "dfsph_pressure_accel",
            "dfsph_jacobi",
            "dfsph_apply",
            "linear_converge",
        ]
    }

    fn build(&self, b: &mut Build) -> Box<dyn Stage> {
        let ctx = b.ctx;
        let fields = b.fields;
        let f = |name: &str| fields.buffer(name);
        let (div_params, div_conv) = self.divergence_params();
        let (den_params, den_conv) = self.density_params();
        let divergence = Jacobi::new(
            ctx,
            b.params,
            fields,
            Solver::Divergence,
            &div_params,
            &div_conv,
        );
        let density = Jacobi::new(
            ctx,
            b.params,
            fields,
            Solver::Density,
            &den_params,
            &den_conv,
        );
        let factor = shaders::pipeline(ctx, "dfsph_factor", "main");
        // the rest density's rate with volume contraction; unread without it
        let unread = buffers::storage_zeroed(ctx, "dfsph.no_rest_rate", 16);
        let rest_rate = match fields.has(REST_RATE) {
            true => f(REST_RATE),
            false => &unread,
        };
        let factor_bg = buffers::bind(
            ctx,
            &factor,
            "dfsph_factor",
            &[
                (0, b.params),
                (1, &divergence.params),
                (2, f(state::POS)),
                (3, f(state::VEL)),
                (4, f(boundary::akinci2012::POS)),
                (5, f(grid::NBRS)),
                (6, f(grid::NBR_COUNT)),
                (7, f(state::RHO)),
                (8, f(ALPHA_SOURCE)),
                (9, f(grid::NBRS)),
                (10, f(KAPPA_V)),
                (11, &divergence.control),
                (12, f(BOUNDARY_GRAD)),
                (13, f(POS_KAPPA)),
                (14, f(boundary::akinci2012::VEL)),
                (15, rest_rate),
            ],
        );
        let source = shaders::pipeline(ctx, "dfsph_source", "main");
        let source_bg = buffers::bind(
            ctx,
            &source,
            "dfsph_source",
            &[
                (0, b.params),
                (1, &density.params),
                (2, f(state::POS)),
                (3, f(state::VEL)),
                (4, f(BOUNDARY_GRAD)),
                (5, f(grid::NBRS)),
                (6, f(grid::NBR_COUNT)),
                (7, f(state::RHO)),
                (8, f(ALPHA_SOURCE)),
                (9, f(KAPPA)),
                (10, &density.control),
                (11, f(POS_KAPPA)),
            ],
        );
        let stops = (
            GpuDecides { last: 1 },
            GpuDecides {
                last: den_conv.min_iterations.max(1),
            },
        );
        Box::new(DfsphStage {
            factor: (factor, factor_bg),
            source: (source, source_bg),
            divergence,
            density,
            divergence_stop: stops.0,
            density_stop: stops.1,
            solved: [linear::Solved::default(); 2],
            stops_at_start: stops,
            convergence: [div_conv, den_conv],
            divergence_solver: self.settings.divergence_solver,
            relaxing: false,
            n: fields.field(state::POS).entries as u32,
            kappa: f(KAPPA).clone(),
            kappa_v: f(KAPPA_V).clone(),
            vel: f(state::VEL).clone(),
            flow: self.flow,
            gravity: self.gravity,
            density_tolerance: self.settings.density_error_percent / 100.0,
            energy_baseline: None,
        })
    }
}

/// The relaxation's solves: a tenth of the step's tolerance, at least 1000 iterations.
fn relaxation_convergence(step: &linear::Convergence) -> linear::Convergence {
    linear::Convergence {
        tolerance: step.tolerance / 10.0,
        max_iterations: step.max_iterations.max(1000),
        ..*step
    }
}

pub struct DfsphStage {
    factor: (wgpu::ComputePipeline, wgpu::BindGroup),
    source: (wgpu::ComputePipeline, wgpu::BindGroup),
    divergence: Jacobi,
    density: Jacobi,
    divergence_stop: GpuDecides,
    density_stop: GpuDecides,
    /// This step's solves: divergence, density.
    solved: [linear::Solved; 2],
    /// The stopping rules at the start of the step's attempt, for a redone step (they set only
    /// how many iterations are recorded before the first read).
    stops_at_start: (GpuDecides, GpuDecides),
    /// The step's convergence settings: divergence, density.
    convergence: [linear::Convergence; 2],
    divergence_solver: bool,
    /// Whether the relaxation's settings are in place.
    relaxing: bool,
    n: u32,
    kappa: wgpu::Buffer,
    kappa_v: wgpu::Buffer,
    vel: wgpu::Buffer,
    flow: bool,
    gravity: f64,
    density_tolerance: f64,
    /// The fluid's mechanical energy after the first step (J, J/m in 2D), the reference of
    /// the energy check.
    energy_baseline: Option<f64>,
}

#[derive(serde::Serialize, serde::Deserialize)]
struct Saved {
    energy_baseline: Option<f64>,
    divergence: GpuDecides,
    density: GpuDecides,
}

impl DfsphStage {
    /// How the last solve of each kind ended.
    pub fn solved(&self, which: Solver) -> linear::Solved {
        match which {
            Solver::Divergence => self.solved[0],
            Solver::Density => self.solved[1],
        }
    }

    fn encode_source(&self, e: &mut Encoding) {
        e.dispatch("dfsph.density", &self.source.0, &self.source.1, self.n);
    }

    /// The constant-density solve from the source pass on, with the closing velocity update.
    fn density_solve(&mut self, e: &mut Encoding) -> Result<(), GpuError> {
        self.encode_source(e);
        self.solved[1] = linear::solve(e, &self.density, &mut self.density_stop)?;
        self.density.encode_apply(e);
        Ok(())
    }
}

impl Stage for DfsphStage {
    fn encode(&mut self, slot: Slot, e: &mut Encoding) -> Result<(), GpuError> {
        match slot {
            Slot::Factor => {
                self.stops_at_start = (self.divergence_stop, self.density_stop);
                e.dispatch("dfsph.factor", &self.factor.0, &self.factor.1, self.n)
            }
            Slot::DivergenceSolve => {
                self.solved[0] = linear::Solved::default();
                if self.divergence_solver {
                    self.solved[0] = linear::solve(e, &self.divergence, &mut self.divergence_stop)?;
                    self.divergence.encode_apply(e);
                }
            }
            Slot::DensitySolve => self.density_solve(e)?,
            Slot::Relax => {
                // positions only: from rest, without warm start, tighter than a step
                if !self.relaxing {
                    let tight = relaxation_convergence(&self.convergence[1]);
                    self.density.set_convergence(e.ctx, &tight);
                    self.relaxing = true;
                }
                e.encoder().clear_buffer(&self.vel, 0, None);
                e.encoder().clear_buffer(&self.kappa, 0, None);
                self.density_solve(e)?;
            }
            _ => {}
        }
        Ok(())
    }

    fn finish(
        &mut self,
        _read: &crate::gpu::buffers::Readout,
        r: &mut StepReport,
    ) -> Result<(), String> {
        if !self.flow {
            return Ok(());
        }
        let [divergence, density] = self.solved;
        r.divergence_error = divergence.control.residual as f64;
        r.divergence_iterations = divergence.control.iterations;
        r.density_error = density.control.residual as f64;
        r.pressure_iterations = density.control.iterations;
        let at_limit = r.pressure_iterations >= self.density.max_iterations;
        let diverging = at_limit && r.density_error > (10.0 * self.density_tolerance).max(0.01);
        if diverging || r.density_error_max > 0.5 {
            return Err(format!(
                "density error diverging: average {:.3} % after {} pressure iterations (tolerance {:.3} %), \
                 largest compression {:.2} % at particle {}",
                100.0 * r.density_error,
                r.pressure_iterations,
                100.0 * self.density_tolerance,
                100.0 * r.density_error_max,
                r.compression_max_id
            ));
        }
        let energy = r.kinetic_energy + r.potential_energy;
        let baseline = *self.energy_baseline.get_or_insert(energy);
        let growth = energy - baseline;
        if at_limit && self.gravity > 0.0 && growth > ENERGY_GROWTH_LIMIT * baseline {
            return Err(format!(
                "mechanical energy grew: kinetic + potential (above the domain's lowest corner) \
                 {energy:.4e} J is {:.1} % above its value after step 1, {baseline:.4e} J \
                 (limit {:.0} %; J/m in 2D), so the unconverged pressure solve feeds energy into the \
                 fluid ({} pressure iterations, the limit {}; fastest particle {} at {:.3} \
                 m/s): lower time.dt_max or raise pressure.max_iterations",
                100.0 * growth / baseline,
                100.0 * ENERGY_GROWTH_LIMIT,
                r.pressure_iterations,
                self.density.max_iterations,
                r.speed_max_id,
                r.v_max
            ));
        }
        Ok(())
    }

    /// The divergence-free solve (where it runs) and the constant-density solve of the attempt.
    fn solves(&self) -> Vec<SolveEnd> {
        let ran = [self.divergence_solver, true];
        (0..2)
            .filter(|&k| self.flow && ran[k])
            .map(|k| SolveEnd {
                iterations: self.solved[k].control.iterations,
                max_iterations: self.convergence[k].max_iterations,
                // a NaN residual did not converge
                converged: self.solved[k].control.residual <= self.convergence[k].tolerance,
            })
            .collect()
    }

    fn redo(&mut self) {
        (self.divergence_stop, self.density_stop) = self.stops_at_start;
    }

    /// The step's settings back, no warm start.
    fn relaxed(&mut self, e: &mut Encoding) {
        self.density.set_convergence(e.ctx, &self.convergence[1]);
        self.density_stop.last = self.convergence[1].min_iterations.max(1);
        self.relaxing = false;
        e.encoder().clear_buffer(&self.kappa, 0, None);
        e.encoder().clear_buffer(&self.kappa_v, 0, None);
    }

    fn save(&self) -> serde_json::Value {
        serde_json::to_value(Saved {
            energy_baseline: self.energy_baseline,
            divergence: self.divergence_stop,
            density: self.density_stop,
        })
        .expect("the state serialises")
    }

    fn restore(&mut self, state: &serde_json::Value) -> Result<(), String> {
        let s: Saved = serde_json::from_value(state.clone()).map_err(|e| e.to_string())?;
        self.energy_baseline = s.energy_baseline;
        self.divergence_stop = s.divergence;
        self.density_stop = s.density;
        Ok(())
    }
}
