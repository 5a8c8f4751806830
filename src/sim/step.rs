//! One time step (operator splitting, ../shared/DESIGN.md "The step"), every stage a compute
//! pass on resident buffers:
//! 1. neighbour grid: counting sort of the fluid, neighbour lists
//! 2. density, DFSPH factor, divergence source            (dfsph.factor)
//! 3. divergence-free solve; non-pressure forces; v* = v + dt (g + a)
//! 4. constant-density solve
//! 5. with heat: conduction in enthalpy, then temperature from enthalpy (thermal/enthalpy.rs),
//!    at the positions of the neighbour lists; the freezing surrogate (solid/freeze.rs)
//! 6. advect (symplectic Euler) with the statistics reduction; CFL time step for the next step
//!
//! With `flow.enabled = false` steps 3 and 4 are left out and velocities stay zero.
//! The host reads back a 16-byte control block per solver chunk and 40 bytes of statistics per
//! step (72 with heat, 104 with conducting walls; 16 more per body that force probes read).

use super::boundary::akinci2012::{
    Akinci2012Boundary, Akinci2012Force, ForceMean, WallThermalInit,
};
use super::grid::{CellGrid, GridPipelines, NeighbourLists};
use super::params::{vec4, SimParams};
use super::pressure::dfsph::{Dfsph, DfsphSettings, Solver, SolverControl, SolverParams};
use super::solid::freeze::Freeze;
use super::state::{thermal_tag, wall_tag, FluidState, ThermalState};
use super::stats::{GpuStats, StepReport};
use super::thermal::enthalpy::{Enthalpy, ThermalStats};
use super::viscosity::monaghan2005::{Monaghan2005Viscosity, ViscosityTables};
use crate::error::{GpuError, SimError};
use crate::gpu::buffers::{self, cast_vec, Readback};
use crate::gpu::{groups, shaders, timing::StageTimer, GpuContext};
use crate::scene::{Setup, ThermalSetup, ViscosityMethod};
use std::time::Instant;

/// Bytes of one statistics record (GpuStats, `Stats` in shaders/shared/stats.wgsl).
const STATS_BYTES: u64 = std::mem::size_of::<GpuStats>() as u64;

/// With gravity only, a fluid's mechanical energy (kinetic + potential, the potential energy
/// measured from the domain's lowest corner) can only fall. A step whose pressure solve ran to
/// its iteration limit and that leaves the energy more than this fraction of its value after
/// the first step above that value stops the run: the unconverged solve is feeding energy in.
/// Without gravity there is no check.
/// Converged solves are not judged: without the initial relaxation they turn the sampled
/// density error next to walls (up to 1.5 %) into velocity, a kick that grows as 1 / dt (about
/// 4 m/s in a resting 2D column at dt = 0.25 ms).
const ENERGY_GROWTH_LIMIT: f64 = 0.05;

/// GPU memory the simulation allocates.
#[derive(Clone, Debug, serde::Serialize)]
pub struct MemoryEstimate {
    pub fluid_bytes_per_particle: u64,
    pub fluid_bytes: u64,
    pub boundary_bytes: u64,
    pub grid_bytes: u64,
    pub total_bytes: u64,
}

impl MemoryEstimate {
    /// `stages`: the optional stages' bytes per fluid and per boundary particle
    /// (stage_bytes_per_particle).
    pub fn new(
        n_fluid: u64,
        n_boundary: u64,
        cells: u64,
        capacity: u32,
        (stages, wall_stages): (u64, u64),
    ) -> MemoryEstimate {
        let per = FluidState::BYTES_PER_PARTICLE
            + Dfsph::BYTES_PER_PARTICLE
            + stages
            + NeighbourLists::bytes_per_particle(capacity)
            + CellGrid::BYTES_PER_PARTICLE
            + 2;
        let fluid = per * n_fluid;
        let boundary = (16 + wall_stages) * n_boundary;
        let grid =
            2 * 4 * (cells + 1) + 4 * (cells + 1).div_ceil(super::grid::SCAN_BLOCK as u64) * 2;
        MemoryEstimate {
            fluid_bytes_per_particle: per,
            fluid_bytes: fluid,
            boundary_bytes: boundary,
            grid_bytes: grid,
            total_bytes: fluid + boundary + grid,
        }
    }
}

/// The optional stages' GPU bytes per fluid particle and per boundary particle: heat
/// (thermal_bytes_per_particle) and the force probes' shares (per fluid particle and body)
/// with the boundary's body slots (and their sort copy).
pub fn stage_bytes_per_particle(setup: &Setup) -> (u64, u64) {
    let (fluid, boundary) = thermal_bytes_per_particle(setup);
    let bodies = setup.force_bodies.len() as u64;
    let slots = if bodies > 0 { 2 * 4 } else { 0 };
    (
        fluid + bodies * Akinci2012Force::BYTES_PER_PARTICLE_AND_BODY,
        boundary + slots,
    )
}

/// The heat stage's GPU bytes per fluid particle and per boundary particle; 0 without heat.
/// Fluid: the thermal state, plus the implicit solver's iterates and coefficients, plus the
/// sources' power buffer, plus nu with mu(T). Boundary: the walls' state and enthalpy with their sort copies, plus
/// with conducting walls and the implicit solver their iterates and coefficients.
fn thermal_bytes_per_particle(setup: &Setup) -> (u64, u64) {
    let (Some(heat), Some(t)) = (&setup.scene.heat, &setup.thermal) else {
        return (0, 0);
    };
    let implicit = if heat.solver == crate::scene::HeatSolver::Implicit {
        2 * 16 + 8
    } else {
        0
    };
    let losses = heat.convection > 0.0 || heat.emissivity > 0.0;
    let sources = if !t.sources.is_empty() || losses {
        8
    } else {
        0
    };
    let nu = if setup.viscosity_from_temperature {
        4
    } else {
        0
    };
    let conducting = t.boundary_material.iter().any(Option::is_some);
    let walls = 2 * 16 + 2 * 4 + if conducting { implicit } else { 0 };
    (
        ThermalState::BYTES_PER_PARTICLE + implicit + sources + nu,
        walls,
    )
}

/// Particle fields read back for output, in id order.
#[derive(Clone, Debug, Default)]
pub struct FrameData {
    pub time: f64,
    pub ids: Vec<u32>,
    pub pos: Vec<[f32; 3]>,
    pub vel: Vec<[f32; 3]>,
    pub rho: Vec<f32>,
    /// p = (kappa + kappa_v) rho^2 / rho0 (Pa).
    pub pressure: Vec<f32>,
    /// With heat (empty without): temperature (K), specific enthalpy (J/kg), liquid fraction.
    pub temperature: Vec<f32>,
    pub enthalpy: Vec<f32>,
    pub liquid_fraction: Vec<f32>,
    /// With force probes: the fluid's pressure force on each body of Setup::force_bodies
    /// (N, or N/m in 2D), the time mean over the steps since the last output; empty before
    /// the first step and for the state at a step's start.
    pub boundary_force: Vec<[f64; 3]>,
}

/// The persistent per-particle state, for checkpoints (current slot order).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StateArrays {
    pub pos: Vec<[f32; 4]>,
    pub vel: Vec<[f32; 4]>,
    pub ids: Vec<u32>,
    pub kappa: Vec<f32>,
    pub kappa_v: Vec<f32>,
    /// With heat (empty without): specific enthalpy (J/kg).
    pub enthalpy: Vec<f32>,
    /// With conducting walls (empty without): the wall particles' specific enthalpy (J/kg).
    pub wall_enthalpy: Vec<f32>,
}

pub struct Simulation<'a> {
    ctx: &'a GpuContext,
    pub params: SimParams,
    params_buf: wgpu::Buffer,
    pub fluid: FluidState,
    pub boundary: Akinci2012Boundary,
    grid_pipelines: GridPipelines,
    fluid_grid: CellGrid,
    pub lists: NeighbourLists,
    dfsph: Dfsph,
    viscosity: Option<Monaghan2005Viscosity>,
    /// With force probes: the fluid's pressure force on those boundary bodies.
    boundary_force: Option<Akinci2012Force>,
    /// With force probes: its time mean since the last output (run.rs resets it there).
    pub force_mean: ForceMean,
    heat: Option<Enthalpy>,
    /// With heat and a melting range: frozen particles are held still.
    freeze: Option<Freeze>,
    /// Per particle id: its thermal tag (material, held; heat only).
    tags: Vec<u32>,
    flow: bool,
    /// The explicit heat solver's stable step (s); infinite without heat.
    dt_heat: f64,
    integrate: (wgpu::ComputePipeline, wgpu::BindGroup),
    advect: (wgpu::ComputePipeline, wgpu::BindGroup),
    reduce: (wgpu::ComputePipeline, wgpu::BindGroup),
    stats: wgpu::Buffer,
    _stat_partials: wgpu::Buffer,
    pub timer: StageTimer,
    readback: Readback,
    divergence_solver: bool,
    /// pressure.initial_relaxation.
    relaxation: u32,
    /// The constant-density solver's parameters of a step.
    density_params: SolverParams,
    cfl_factor: f64,
    dt_min: f64,
    dt_max: f64,
    density_tolerance: f64,
    gravity: f64,
    /// The fluid's mechanical energy after the first step (J, J/m in 2D), the reference of
    /// the energy check; kept in checkpoints.
    pub energy_baseline: Option<f64>,
    /// Completed steps.
    pub step: u64,
    /// Simulated time (s).
    pub time: f64,
    /// Time step of the next step (s).
    pub dt: f64,
    /// Time step of the last step (s).
    pub dt_prev: f64,
    /// Iterations recorded per chunk before the first readback, from the last step's counts.
    chunk: [u32; 2],
}

impl<'a> Simulation<'a> {
    /// Builds buffers, pipelines and bind groups once; sorts the boundary and computes its volumes.
    pub fn new(ctx: &'a GpuContext, setup: &Setup) -> Result<Simulation<'a>, GpuError> {
        let scene = &setup.scene;
        let n_fluid = setup.fluid_positions.len() as u32;
        let n_boundary = setup.boundary_positions.len() as u32;
        let cap = scene.neighbours.capacity;
        let cells = setup.grid_dims.iter().product::<u32>();
        check_limits(ctx, setup, n_fluid, n_boundary, cells)?;
        let h = setup.h as f32;
        let params = SimParams {
            n_fluid,
            n_boundary,
            dim: setup.dim,
            nbr_cap: cap,
            grid_min: vec4(setup.domain_min, 0.0),
            grid_dims: [
                setup.grid_dims[0],
                setup.grid_dims[1],
                setup.grid_dims[2],
                cells,
            ],
            cell_size: h,
            h,
            radius: setup.radius as f32,
            rest_density: setup.rest_density as f32,
            mass: setup.mass as f32,
            volume: (setup.mass / setup.rest_density) as f32,
            dt: scene.time.dt_initial as f32,
            dt_prev: scene.time.dt_initial as f32,
            viscosity: setup.kinematic_viscosity as f32,
            boundary_volume_scale: scene.pressure.boundary_volume_scale as f32,
            _pad: [0.0; 2],
            gravity: vec4(setup.gravity, 0.0),
            domain_min: vec4(setup.domain_min, 0.0),
            domain_max: vec4(setup.domain_max, 0.0),
        };
        let params_buf = buffers::uniform(ctx, "params", &params);
        let pos: Vec<[f32; 4]> = setup
            .fluid_positions
            .iter()
            .map(|p| vec4(*p, 0.0))
            .collect();
        let vel: Vec<[f32; 4]> = setup
            .fluid_velocities
            .iter()
            .map(|v| vec4(*v, 0.0))
            .collect();
        // without flow nothing moves
        let vel: Vec<[f32; 4]> = if scene.flow.enabled {
            vel
        } else {
            vec![[0.0; 4]; vel.len()]
        };
        let ids: Vec<u32> = (0..n_fluid).collect();
        let zeros = vec![0f32; n_fluid as usize];
        let thermal = setup.thermal.as_ref().map(|t| {
            let h: Vec<f32> = t.enthalpy.iter().map(|&h| h as f32).collect();
            ThermalState::new(ctx, &h, &tags_of(t))
        });
        let fluid = FluidState::new(ctx, &pos, &vel, &ids, &zeros, &zeros, thermal);
        let grid_pipelines = GridPipelines::new(ctx);
        let bpos: Vec<[f32; 4]> = setup
            .boundary_positions
            .iter()
            .map(|p| vec4(*p, 0.0))
            .collect();
        let wall_thermal = setup.thermal.as_ref().map(wall_thermal_init);
        let boundary = Akinci2012Boundary::new(
            ctx,
            &grid_pipelines,
            &params_buf,
            cells,
            &bpos,
            wall_thermal.as_ref(),
            if setup.force_bodies.is_empty() {
                &[]
            } else {
                &setup.boundary_force_slot
            },
        );
        let fluid_grid = CellGrid::new(
            ctx,
            &grid_pipelines,
            &params_buf,
            cells,
            n_fluid,
            &fluid.pos.main,
            &fluid.persistent(),
        );
        let lists = NeighbourLists::new(
            ctx,
            &grid_pipelines,
            &params_buf,
            &fluid,
            cap,
            &fluid_grid,
            &boundary.pos,
            &boundary.cell_start,
        );
        let boundary_force = Akinci2012Force::new(
            ctx,
            &params_buf,
            &fluid,
            &lists,
            &boundary,
            setup.force_bodies.len() as u32,
        );
        let settings = DfsphSettings::from_scene(&scene.pressure, setup.dim);
        let dfsph = Dfsph::new(ctx, &params_buf, &fluid, &lists, &boundary.pos, &settings);
        let heat = setup.thermal.is_some().then(|| {
            Enthalpy::new(
                ctx,
                &params_buf,
                &fluid,
                &fluid_grid,
                &lists,
                &boundary,
                setup,
            )
        });
        let viscosity = (scene.viscosity.method == ViscosityMethod::Monaghan2005).then(|| {
            let tables = heat
                .as_ref()
                .filter(|_| setup.viscosity_from_temperature)
                .map(|h| ViscosityTables {
                    table: &h.table,
                    viscosity_rows: &h.viscosity_rows,
                });
            Monaghan2005Viscosity::new(ctx, &params_buf, &fluid, &lists, tables)
        });
        let melts = setup
            .thermal
            .as_ref()
            .is_some_and(|t| t.tables.iter().any(|tb| tb.rows.iter().any(|r| r[3] < 1.0)));
        let freeze = (melts && scene.flow.enabled).then(|| Freeze::new(ctx, &params_buf, &fluid));
        let integrate_p = shaders::pipeline(ctx, "integrate_velocity", "main");
        let integrate_bg = buffers::bind(
            ctx,
            &integrate_p,
            "integrate_velocity",
            &[(0, &params_buf), (1, &fluid.accel), (2, &fluid.vel.main)],
        );
        let stat_partials =
            buffers::storage_zeroed(ctx, "stats.partials", groups(n_fluid) as u64 * STATS_BYTES);
        let stats = buffers::storage_zeroed(ctx, "stats", STATS_BYTES);
        let advect_p = shaders::pipeline(ctx, "advect", "main");
        let advect_bg = buffers::bind(
            ctx,
            &advect_p,
            "advect",
            &[
                (0, &params_buf),
                (1, &fluid.vel.main),
                (2, &fluid.rho),
                (3, &fluid.ids.main),
                (4, &fluid.pos.main),
                (5, &stat_partials),
            ],
        );
        let reduce_p = shaders::pipeline(ctx, "stats_reduce", "main");
        let reduce_bg = buffers::bind(
            ctx,
            &reduce_p,
            "stats_reduce",
            &[(0, &params_buf), (1, &stat_partials), (2, &stats)],
        );
        let t = &scene.time;
        let dt = setup.first_dt();
        Ok(Simulation {
            ctx,
            params,
            params_buf,
            fluid,
            boundary,
            grid_pipelines,
            fluid_grid,
            lists,
            dfsph,
            viscosity,
            boundary_force,
            force_mean: ForceMean::default(),
            heat,
            freeze,
            tags: setup.thermal.as_ref().map(tags_of).unwrap_or_default(),
            flow: scene.flow.enabled,
            dt_heat: setup.thermal.as_ref().map_or(f64::INFINITY, |t| t.dt_limit),
            integrate: (integrate_p, integrate_bg),
            advect: (advect_p, advect_bg),
            reduce: (reduce_p, reduce_bg),
            stats,
            _stat_partials: stat_partials,
            timer: StageTimer::new(ctx),
            readback: Readback::new(),
            divergence_solver: scene.pressure.divergence_solver,
            relaxation: scene.pressure.initial_relaxation,
            density_params: settings.density,
            cfl_factor: t.cfl_factor,
            dt_min: t.dt_min,
            dt_max: t.dt_max,
            density_tolerance: scene.pressure.density_error_percent / 100.0,
            gravity: setup.gravity.length(),
            energy_baseline: None,
            step: 0,
            time: 0.0,
            dt,
            dt_prev: dt,
            chunk: [1, scene.pressure.min_iterations.max(1)],
        })
    }

    /// The GPU the simulation runs on.
    pub fn ctx(&self) -> &'a GpuContext {
        self.ctx
    }

    fn encoder(&self) -> wgpu::CommandEncoder {
        self.ctx.device.create_command_encoder(&Default::default())
    }

    fn write_params(&mut self) {
        self.params.dt = self.dt as f32;
        self.params.dt_prev = self.dt_prev as f32;
        self.ctx
            .queue
            .write_buffer(&self.params_buf, 0, bytemuck::bytes_of(&self.params));
    }

    /// The start of every step and of each test hook: the neighbour sort, the neighbour lists
    /// and the DFSPH factor pass (density, alpha, the divergence source, the boundary gradient
    /// sum), all for the current positions.
    fn encode_neighbours_and_factor(&mut self, enc: &mut wgpu::CommandEncoder) {
        self.fluid_grid
            .encode_sort(enc, &self.grid_pipelines, &mut self.timer);
        self.lists
            .encode(enc, &self.grid_pipelines, &mut self.timer);
        self.dfsph.encode_factor(enc, &mut self.timer);
    }

    /// Sort, neighbour lists and density for the current positions (for output before step 1),
    /// after `pressure.initial_relaxation` position-only density solves.
    pub fn prepare(&mut self) -> Result<(), crate::error::Error> {
        self.write_params();
        if self.flow && self.relaxation > 0 {
            self.relax_initial_positions()?;
        }
        let mut enc = self.encoder();
        self.encode_neighbours_and_factor(&mut enc);
        if let Some(heat) = &self.heat {
            heat.encode_temperature(&mut enc, &mut self.timer);
        }
        self.ctx.queue.submit([enc.finish()]);
        self.ctx.wait()?;
        // setup work is not part of the per-stage profile
        self.timer = StageTimer::new(self.ctx);
        Ok(())
    }

    /// The initial relaxation (`pressure.initial_relaxation`): constant-density solves applied
    /// to the positions alone, the initial velocities kept, the warm starts cleared.
    fn relax_initial_positions(&mut self) -> Result<(), crate::error::Error> {
        let n = self.fluid.n as u64;
        let ids: Vec<u32> = self.read_buffer(&self.fluid.ids.main.clone(), n * 4)?;
        let vel: Vec<[f32; 4]> = self.read_buffer(&self.fluid.vel.main.clone(), n * 16)?;
        let mut by_id = vec![[0f32; 4]; n as usize];
        for (slot, &id) in ids.iter().enumerate() {
            by_id[id as usize] = vel[slot];
        }
        // which particles start frozen (the hold below keeps them in place)
        if let Some(heat) = &self.heat {
            let mut enc = self.encoder();
            heat.encode_temperature(&mut enc, &mut self.timer);
            self.ctx.queue.submit([enc.finish()]);
        }
        // tighter than a step: a tenth of the tolerance, at least 1000 iterations
        let step_params = self.density_params;
        self.dfsph.set_density_params(
            self.ctx,
            &SolverParams {
                max_error: step_params.max_error / 10.0,
                max_iterations: step_params.max_iterations.max(1000),
                ..step_params
            },
        );
        for _ in 0..self.relaxation {
            let mut enc = self.encoder();
            self.encode_neighbours_and_factor(&mut enc);
            enc.clear_buffer(&self.fluid.vel.main, 0, None);
            enc.clear_buffer(&self.fluid.kappa.main, 0, None);
            self.dfsph.encode_density_source(&mut enc, &mut self.timer);
            self.solve(enc, Solver::Density)?;
            let mut enc = self.encoder();
            self.dfsph
                .encode_apply(&mut enc, &mut self.timer, Solver::Density);
            if let Some(f) = &self.freeze {
                f.encode(&mut enc, &mut self.timer);
            }
            self.encode_advect(&mut enc);
            self.ctx.queue.submit([enc.finish()]);
        }
        let stats: Vec<GpuStats> = self.read_buffer(&self.stats.clone(), STATS_BYTES)?;
        if stats[0].bad > 0 {
            return Err(self.unstable(format!(
                "the initial relaxation left {} particle(s) non-finite or outside the domain \
                 (first: particle {}); check the initial state, or set \
                 pressure.initial_relaxation = 0",
                stats[0].bad, stats[0].bad_id
            )));
        }
        self.dfsph.set_density_params(self.ctx, &step_params);
        self.chunk[1] = step_params.min_iterations.max(1);
        // the initial velocities back, in the order the relaxation left; no warm start
        let ids: Vec<u32> = self.read_buffer(&self.fluid.ids.main.clone(), n * 4)?;
        let vel: Vec<[f32; 4]> = ids.iter().map(|&id| by_id[id as usize]).collect();
        self.ctx
            .queue
            .write_buffer(&self.fluid.vel.main, 0, bytemuck::cast_slice(&vel));
        let mut enc = self.encoder();
        enc.clear_buffer(&self.fluid.kappa.main, 0, None);
        enc.clear_buffer(&self.fluid.kappa_v.main, 0, None);
        self.ctx.queue.submit([enc.finish()]);
        Ok(())
    }

    /// x += dt v with the per-workgroup statistics, then their one-workgroup reduction into
    /// `stats`.
    fn encode_advect(&mut self, enc: &mut wgpu::CommandEncoder) {
        let mut pass = self.timer.pass(enc, "advect");
        pass.set_pipeline(&self.advect.0);
        pass.set_bind_group(0, &self.advect.1, &[]);
        pass.dispatch_workgroups(groups(self.fluid.n), 1, 1);
        pass.set_pipeline(&self.reduce.0);
        pass.set_bind_group(0, &self.reduce.1, &[]);
        pass.dispatch_workgroups(1, 1, 1);
    }

    /// Records iterations of a solver into `enc`, then reads its control block back and records
    /// more chunks until it has converged or reached its iteration limit.
    fn solve(
        &mut self,
        mut enc: wgpu::CommandEncoder,
        which: Solver,
    ) -> Result<SolverControl, GpuError> {
        let slot = (which == Solver::Density) as usize;
        let max = self.dfsph.max_iterations(which);
        let mut recorded = self.chunk[slot].clamp(1, max);
        self.dfsph
            .encode_iterations(&mut enc, &mut self.timer, which, recorded);
        loop {
            let bytes = self
                .readback
                .read(self.ctx, enc, &[(self.dfsph.control(which), 16)])?;
            let control: SolverControl = bytemuck::pod_read_unaligned(&bytes[0]);
            if control.done != 0 || recorded >= max {
                self.chunk[slot] = control.iterations.max(1);
                return Ok(control);
            }
            let more = (recorded / 2).clamp(1, max - recorded);
            enc = self.encoder();
            self.dfsph
                .encode_iterations(&mut enc, &mut self.timer, which, more);
            recorded += more;
        }
    }

    /// Advances by one time step. On an unstable state the error names step, quantity and
    /// particle; the state at the start of this step stays readable with `read_frame(true)`.
    pub fn step(&mut self) -> Result<StepReport, crate::error::Error> {
        let start = Instant::now();
        self.write_params();
        let dt = self.dt;
        let mut enc = self.encoder();
        self.encode_neighbours_and_factor(&mut enc);
        let (divergence, density, mut enc) = if self.flow {
            self.encode_flow(enc)?
        } else {
            (SolverControl::default(), SolverControl::default(), enc)
        };
        // heat at the positions of this step's neighbour lists (the wall passes find the same
        // pairs through the grid)
        let mut heat_solve = (0, 0.0);
        if let Some(heat) = &mut self.heat {
            heat.set_time(self.ctx, self.time);
        }
        if let Some(heat) = &self.heat {
            let (e, iterations, residual) =
                heat.encode_step(self.ctx, enc, &mut self.timer, &mut self.readback)?;
            enc = e;
            heat_solve = (iterations, residual);
            heat.encode_temperature(&mut enc, &mut self.timer);
        }
        if let Some(f) = &self.freeze {
            f.encode(&mut enc, &mut self.timer);
        }
        self.encode_advect(&mut enc);
        let mut parts = vec![(&self.stats, STATS_BYTES), (&self.lists.status, 8)];
        if let Some(heat) = &self.heat {
            parts.push((&heat.totals, 32));
            if let Some(w) = heat.wall_totals() {
                parts.push((w, 32));
            }
        }
        let has_walls = self.heat.as_ref().and_then(|h| h.wall_totals()).is_some();
        let force_part = parts.len();
        if let Some(f) = &self.boundary_force {
            parts.push((&f.total, f.total_bytes()));
        }
        let timed = self.timer.resolve(&mut enc);
        if let Some(t) = timed {
            parts.push(t);
        }
        let bytes = self.readback.read(self.ctx, enc, &parts)?;
        if timed.is_some() {
            self.timer.collect(bytes.last().expect("the timestamps"));
        }
        let thermal = self.heat.as_ref().map(|h| ThermalStats {
            iterations: heat_solve.0,
            residual: heat_solve.1,
            ..h.stats(&bytes[2], has_walls.then(|| &bytes[3][..]))
        });
        if self.boundary_force.is_some() {
            self.force_mean
                .add(dt, &cast_vec::<[f32; 4]>(&bytes[force_part]));
        }
        let s: GpuStats = bytemuck::pod_read_unaligned(&bytes[0]);
        let status: [u32; 2] = bytemuck::pod_read_unaligned(&bytes[1]);
        self.step += 1;
        self.time += dt;
        let report = StepReport {
            step: self.step,
            time: self.time,
            dt,
            particles: self.fluid.n,
            kinetic_energy: s.kinetic_energy as f64,
            density_error: density.error as f64,
            density_error_max: s.compression_max as f64,
            divergence_error: divergence.error as f64,
            pressure_iterations: density.iterations,
            divergence_iterations: divergence.iterations,
            volume: s.volume as f64,
            v_max: (s.speed2_max as f64).sqrt(),
            wall_ms: 0.0,
            thermal,
        };
        if self.flow {
            self.diagnose(
                &s,
                status,
                &report,
                density.iterations >= self.dfsph.max_iterations(Solver::Density),
            )?;
        } else {
            self.diagnose_static(&s, status)?;
        }
        if let Some(t) = &report.thermal {
            let bad = |lo: f64, hi: f64| !(lo.is_finite() && hi.is_finite()) || lo <= 0.0;
            let hint = if self.dt_heat.is_finite() {
                "the explicit heat solver diverges above its stable step; lower heat.explicit_dt_factor"
            } else {
                "a heat source or loss too strong for the step, or a diverging implicit solve"
            };
            if bad(t.t_min, t.t_max) {
                return Err(self.unstable(format!(
                    "temperature out of range: min {:.4e} K, max {:.4e} K ({hint})",
                    t.t_min, t.t_max
                )));
            }
            if let Some(w) = t.walls.filter(|w| bad(w.t_min, w.t_max)) {
                return Err(self.unstable(format!(
                    "conducting wall temperature out of range: min {:.4e} K, max {:.4e} K ({hint})",
                    w.t_min, w.t_max
                )));
            }
        }
        if !self.flow {
            // nothing moves: no CFL bound
            self.dt_prev = dt;
            self.dt = self.dt_max.min(self.dt_heat);
            return Ok(StepReport {
                wall_ms: start.elapsed().as_secs_f64() * 1e3,
                ..report
            });
        }
        // CFL for the next step, with the speed gained from gravity over it
        let v = report.v_max + self.gravity * dt;
        let dt_cfl =
            crate::scene::cfl_bound(self.cfl_factor, self.params.radius as f64, v.max(1e-9));
        if dt_cfl < self.dt_min {
            return Err(self.unstable(format!(
                "CFL condition violated at time.dt_min = {:.3e} s: speed {:.4e} m/s at particle {} needs dt <= {:.3e} s",
                self.dt_min, report.v_max, s.speed_max_id, dt_cfl
            )));
        }
        self.dt_prev = dt;
        self.dt = dt_cfl.min(self.dt_max).min(self.dt_heat);
        Ok(StepReport {
            wall_ms: start.elapsed().as_secs_f64() * 1e3,
            ..report
        })
    }

    /// The fluid part of a step after the factor pass: divergence-free solve, non-pressure
    /// forces, v* = v + dt (g + a), constant-density solve. Returns the solvers' controls and
    /// the encoder to go on with.
    fn encode_flow(
        &mut self,
        enc: wgpu::CommandEncoder,
    ) -> Result<(SolverControl, SolverControl, wgpu::CommandEncoder), GpuError> {
        let mut enc = enc;
        let divergence = if self.divergence_solver {
            let c = self.solve(enc, Solver::Divergence)?;
            enc = self.encoder();
            self.dfsph
                .encode_apply(&mut enc, &mut self.timer, Solver::Divergence);
            c
        } else {
            SolverControl::default()
        };
        enc.clear_buffer(&self.fluid.accel, 0, None);
        if let Some(v) = &self.viscosity {
            v.encode(&mut enc, &mut self.timer);
        }
        {
            let mut pass = self.timer.pass(&mut enc, "integrate");
            pass.set_pipeline(&self.integrate.0);
            pass.set_bind_group(0, &self.integrate.1, &[]);
            pass.dispatch_workgroups(groups(self.fluid.n), 1, 1);
        }
        self.dfsph.encode_density_source(&mut enc, &mut self.timer);
        let density = self.solve(enc, Solver::Density)?;
        let mut enc = self.encoder();
        self.dfsph
            .encode_apply(&mut enc, &mut self.timer, Solver::Density);
        if let Some(f) = &self.boundary_force {
            f.encode(&mut enc, &mut self.timer);
        }
        Ok((divergence, density, enc))
    }

    fn unstable(&self, diagnosis: String) -> crate::error::Error {
        SimError::Unstable {
            step: self.step,
            time: self.time,
            diagnosis,
        }
        .into()
    }

    /// Without flow: only a non-finite state or overflowing neighbour lists can go wrong.
    fn diagnose_static(
        &mut self,
        s: &GpuStats,
        status: [u32; 2],
    ) -> Result<(), crate::error::Error> {
        if status[0] > self.lists.capacity || s.bad > 0 {
            let r = StepReport::default();
            return self.diagnose(s, status, &r, false);
        }
        Ok(())
    }

    fn diagnose(
        &mut self,
        s: &GpuStats,
        status: [u32; 2],
        r: &StepReport,
        at_limit: bool,
    ) -> Result<(), crate::error::Error> {
        if status[0] > self.lists.capacity {
            let id = self.read_id(status[1])?;
            return Err(self.unstable(format!(
                "neighbour list overflow: particle {id} needs {} list slots (its fluid neighbours rounded \
                 up to 4, plus its boundary neighbours), more than neighbours.capacity = {} \
                 (strong compression: the run went unstable, or raise the capacity)",
                status[0], self.lists.capacity
            )));
        }
        if s.bad > 0 {
            return Err(self.unstable(format!(
                "{} particle(s) have non-finite position, velocity or density, or left the domain (first: particle {})",
                s.bad, s.bad_id
            )));
        }
        let diverging = at_limit && r.density_error > (10.0 * self.density_tolerance).max(0.01);
        if diverging || r.density_error_max > 0.5 {
            return Err(self.unstable(format!(
                "density error diverging: average {:.3} % after {} pressure iterations (tolerance {:.3} %), \
                 largest compression {:.2} % at particle {}",
                100.0 * r.density_error,
                r.pressure_iterations,
                100.0 * self.density_tolerance,
                100.0 * r.density_error_max,
                s.compression_max_id
            )));
        }
        let energy = s.kinetic_energy as f64 + s.potential_energy as f64;
        let baseline = *self.energy_baseline.get_or_insert(energy);
        let growth = energy - baseline;
        if at_limit && self.gravity > 0.0 && growth > ENERGY_GROWTH_LIMIT * baseline {
            return Err(self.unstable(format!(
                "mechanical energy grew: kinetic + potential (above the domain's lowest corner) \
                 {energy:.4e} J is {:.1} % above its value after step 1, {baseline:.4e} J \
                 (limit {:.0} %; J/m in 2D), so the unconverged pressure solve feeds energy into the \
                 fluid ({} pressure iterations, the limit {}; fastest particle {} at {:.3} \
                 m/s): lower time.dt_max or raise pressure.max_iterations",
                100.0 * growth / baseline,
                100.0 * ENERGY_GROWTH_LIMIT,
                r.pressure_iterations,
                self.dfsph.max_iterations(Solver::Density),
                s.speed_max_id,
                r.v_max
            )));
        }
        Ok(())
    }

    fn read_id(&mut self, slot: u32) -> Result<u32, GpuError> {
        let ids: Vec<u32> =
            self.read_buffer(&self.fluid.ids.main.clone(), self.fluid.n as u64 * 4)?;
        Ok(ids.get(slot as usize).copied().unwrap_or(u32::MAX))
    }

    /// Per fluid particle, in slot order: (heat power taken in the last step in W, or W/m in
    /// 2D; 1 on the free surface, else 0). None without heat sources and losses.
    pub fn heat_power(&mut self) -> Result<Option<Vec<[f32; 2]>>, GpuError> {
        let Some(buffer) = self.heat.as_ref().and_then(|h| h.power().cloned()) else {
            return Ok(None);
        };
        let n = self.fluid.n as u64;
        Ok(Some(self.read_buffer(&buffer, n * 8)?))
    }

    /// The viscous acceleration of every particle (m/s^2, id order) at the current state, as
    /// the step's viscosity stage computes it (sort, neighbour lists, density, viscosity);
    /// None without viscosity. For tests.
    pub fn viscous_acceleration(&mut self) -> Result<Option<Vec<[f32; 4]>>, GpuError> {
        if self.viscosity.is_none() {
            return Ok(None);
        }
        self.write_params();
        let mut enc = self.encoder();
        self.encode_neighbours_and_factor(&mut enc);
        enc.clear_buffer(&self.fluid.accel, 0, None);
        if let Some(v) = &self.viscosity {
            v.encode(&mut enc, &mut self.timer);
        }
        let n = self.fluid.n as u64;
        let parts = [(&self.fluid.accel, n * 16), (&self.fluid.ids.main, n * 4)];
        let b = self.readback.read(self.ctx, enc, &parts)?;
        let accel: Vec<[f32; 4]> = cast_vec(&b[0]);
        let ids: Vec<u32> = cast_vec(&b[1]);
        let mut out = vec![[0.0; 4]; n as usize];
        for (slot, &id) in ids.iter().enumerate() {
            out[id as usize] = accel[slot];
        }
        Ok(Some(out))
    }

    /// The force the step's boundary-force passes give each force-probe body (xyzw, slot
    /// order) for the current state and kappa (sort, neighbour lists, density, then those
    /// passes); None without force probes. For tests.
    pub fn boundary_force_now(&mut self) -> Result<Option<Vec<[f32; 4]>>, GpuError> {
        if self.boundary_force.is_none() {
            return Ok(None);
        }
        self.write_params();
        let mut enc = self.encoder();
        self.encode_neighbours_and_factor(&mut enc);
        let f = self.boundary_force.as_ref().expect("checked above");
        f.encode(&mut enc, &mut self.timer);
        let b = self
            .readback
            .read(self.ctx, enc, &[(&f.total, f.total_bytes())])?;
        Ok(Some(cast_vec(&b[0])))
    }

    /// The first `bytes` of a buffer as Pod values (tests and diagnostics).
    pub fn read_buffer<T: bytemuck::Pod>(
        &mut self,
        buffer: &wgpu::Buffer,
        bytes: u64,
    ) -> Result<Vec<T>, GpuError> {
        let enc = self.encoder();
        let b = self.readback.read(self.ctx, enc, &[(buffer, bytes)])?;
        Ok(cast_vec(&b[0]))
    }

    /// Reads the fields of the current state, or with `last_good` the state at the start of the
    /// last step (kept in the sort's scratch buffers), sorted by particle id.
    pub fn read_frame(&mut self, last_good: bool) -> Result<FrameData, GpuError> {
        let n = self.fluid.n as u64;
        let f = &self.fluid;
        let (pos, vel, ids, kappa, kappa_v) = if last_good {
            (
                &f.pos.sorted,
                &f.vel.sorted,
                &f.ids.sorted,
                &f.kappa.sorted,
                &f.kappa_v.sorted,
            )
        } else {
            (
                &f.pos.main,
                &f.vel.main,
                &f.ids.main,
                &f.kappa.main,
                &f.kappa_v.main,
            )
        };
        let mut parts = vec![
            (pos, n * 16),
            (vel, n * 16),
            (ids, n * 4),
            (&f.rho, n * 4),
            (kappa, n * 4),
            (kappa_v, n * 4),
        ];
        if let Some(t) = &f.thermal {
            let (h, state) = if last_good {
                (&t.enthalpy.sorted, &t.state.sorted)
            } else {
                (&t.enthalpy.main, &t.state.main)
            };
            parts.extend([(h, n * 4), (state, n * 16)]);
        }
        let enc = self.encoder();
        let b = self.readback.read(self.ctx, enc, &parts)?;
        // the mean force covers steps up to now: none for the state at the last step's start
        let boundary_force = if last_good {
            Vec::new()
        } else {
            self.force_mean.mean()
        };
        let pos: Vec<[f32; 4]> = cast_vec(&b[0]);
        let vel: Vec<[f32; 4]> = cast_vec(&b[1]);
        let ids: Vec<u32> = cast_vec(&b[2]);
        let rho: Vec<f32> = cast_vec(&b[3]);
        let kappa: Vec<f32> = cast_vec(&b[4]);
        let kappa_v: Vec<f32> = cast_vec(&b[5]);
        let mut frame = FrameData {
            time: if last_good {
                self.time - self.dt_prev
            } else {
                self.time
            },
            ids: (0..self.fluid.n).collect(),
            pos: vec![[0.0; 3]; n as usize],
            vel: vec![[0.0; 3]; n as usize],
            rho: vec![0.0; n as usize],
            pressure: vec![0.0; n as usize],
            boundary_force,
            ..Default::default()
        };
        let thermal = (b.len() == 8).then(|| {
            let h: Vec<f32> = cast_vec(&b[6]);
            let state: Vec<[f32; 4]> = cast_vec(&b[7]);
            (h, state)
        });
        if thermal.is_some() {
            frame.temperature = vec![0.0; n as usize];
            frame.enthalpy = vec![0.0; n as usize];
            frame.liquid_fraction = vec![0.0; n as usize];
        }
        let rho0 = self.params.rest_density;
        for (slot, &id) in ids.iter().enumerate() {
            let i = id as usize;
            if i >= frame.pos.len() {
                return Err(GpuError::Readback(format!("particle id {id} out of range")));
            }
            frame.pos[i] = [pos[slot][0], pos[slot][1], pos[slot][2]];
            frame.vel[i] = [vel[slot][0], vel[slot][1], vel[slot][2]];
            frame.rho[i] = rho[slot];
            frame.pressure[i] = (kappa[slot] + kappa_v[slot]) * rho[slot] * rho[slot] / rho0;
            if let Some((h, state)) = &thermal {
                frame.enthalpy[i] = h[slot];
                frame.temperature[i] = state[slot][0];
                frame.liquid_fraction[i] = state[slot][2];
            }
        }
        Ok(frame)
    }

    /// The persistent state, for a checkpoint.
    pub fn save_state(&mut self) -> Result<StateArrays, GpuError> {
        let n = self.fluid.n as u64;
        let f = &self.fluid;
        let mut parts = vec![
            (&f.pos.main, n * 16),
            (&f.vel.main, n * 16),
            (&f.ids.main, n * 4),
            (&f.kappa.main, n * 4),
            (&f.kappa_v.main, n * 4),
        ];
        if let Some(t) = &f.thermal {
            parts.push((&t.enthalpy.main, n * 4));
        }
        let walls = self.boundary.conducting_enthalpy();
        if let Some(w) = walls {
            parts.push((w, self.boundary.n as u64 * 4));
        }
        let enc = self.encoder();
        let b = self.readback.read(self.ctx, enc, &parts)?;
        Ok(StateArrays {
            pos: cast_vec(&b[0]),
            vel: cast_vec(&b[1]),
            ids: cast_vec(&b[2]),
            kappa: cast_vec(&b[3]),
            kappa_v: cast_vec(&b[4]),
            enthalpy: b.get(5).map(|e| cast_vec(e)).unwrap_or_default(),
            wall_enthalpy: b.get(6).map(|e| cast_vec(e)).unwrap_or_default(),
        })
    }

    /// Restores a checkpointed state (same scene, so the same particle count).
    pub fn restore_state(&mut self, s: &StateArrays, step: u64, time: f64, dt: f64, dt_prev: f64) {
        let q = &self.ctx.queue;
        let f = &self.fluid;
        q.write_buffer(&f.pos.main, 0, bytemuck::cast_slice(&s.pos));
        q.write_buffer(&f.vel.main, 0, bytemuck::cast_slice(&s.vel));
        q.write_buffer(&f.ids.main, 0, bytemuck::cast_slice(&s.ids));
        q.write_buffer(&f.kappa.main, 0, bytemuck::cast_slice(&s.kappa));
        q.write_buffer(&f.kappa_v.main, 0, bytemuck::cast_slice(&s.kappa_v));
        if let (Some(t), Some(heat)) = (&f.thermal, &self.heat) {
            q.write_buffer(&t.enthalpy.main, 0, bytemuck::cast_slice(&s.enthalpy));
            let tags: Vec<u32> = s
                .ids
                .iter()
                .map(|&id| self.tags.get(id as usize).copied().unwrap_or(0))
                .collect();
            q.write_buffer(&t.tag.main, 0, bytemuck::cast_slice(&tags));
            if let Some(w) = self.boundary.conducting_enthalpy() {
                q.write_buffer(w, 0, bytemuck::cast_slice(&s.wall_enthalpy));
            }
            // the thermal state follows from the enthalpy
            let mut enc = self.ctx.device.create_command_encoder(&Default::default());
            heat.encode_temperature(&mut enc, &mut StageTimer::disabled(self.ctx));
            q.submit([enc.finish()]);
        }
        self.step = step;
        self.time = time;
        self.dt = dt;
        self.dt_prev = dt_prev;
    }
}

/// The walls' initial thermal state: insulated walls carry T = -1, held ones their
/// temperature, conducting ones (T, lambda, f) from their enthalpy.
fn wall_thermal_init(t: &ThermalSetup) -> WallThermalInit {
    let state = t
        .boundary_temperature
        .iter()
        .zip(&t.boundary_material)
        .zip(&t.boundary_enthalpy)
        .map(|((&temp, &m), &h)| match m {
            Some(m) => {
                let [temp, lambda, f] = t.tables[m as usize].state(h);
                [temp as f32, lambda as f32, f as f32, wall_tag(m) as f32]
            }
            None if temp.is_finite() => [temp as f32, 0.0, 0.0, 0.0],
            None => [-1.0, 0.0, 0.0, 0.0],
        })
        .collect();
    let enthalpy = t.boundary_enthalpy.iter().map(|&h| h as f32).collect();
    WallThermalInit { state, enthalpy }
}

/// The thermal tag of every particle, in id order.
fn tags_of(t: &crate::scene::ThermalSetup) -> Vec<u32> {
    t.material
        .iter()
        .zip(&t.held)
        .map(|(&m, &h)| thermal_tag(m, h))
        .collect()
}

fn check_limits(
    ctx: &GpuContext,
    setup: &Setup,
    n_fluid: u32,
    n_boundary: u32,
    cells: u32,
) -> Result<(), GpuError> {
    let cap = setup.scene.neighbours.capacity as u64;
    let hint = "use a larger particle_radius or a smaller scene";
    ctx.check_storage(
        &format!("the neighbour list of {n_fluid} fluid particles x {cap} slots"),
        n_fluid as u64 * cap * 4,
        hint,
    )?;
    let bodies = setup.force_bodies.len() as u64;
    ctx.check_storage(
        &format!("the force probes' shares of {n_fluid} fluid particles x {bodies} bodies"),
        n_fluid as u64 * bodies * Akinci2012Force::BYTES_PER_PARTICLE_AND_BODY,
        "read fewer boundary bodies with force probes",
    )?;
    ctx.check_storage(
        &format!("{n_boundary} boundary particles"),
        n_boundary as u64 * 16,
        hint,
    )?;
    ctx.check_storage(
        &format!("the neighbour grid of {cells} cells"),
        (cells as u64 + 1) * 4,
        "use a smaller domain",
    )?;
    let max_groups = ctx.limits.max_compute_workgroups_per_dimension as u64;
    let largest = n_fluid.max(n_boundary).max(cells);
    let needed = groups(largest) as u64;
    if needed > max_groups {
        return Err(GpuError::Limit {
            what: format!("{largest} particles or grid cells"),
            needed,
            limit: max_groups,
            unit: "workgroups",
            limit_name: "max_compute_workgroups_per_dimension",
            adapter: ctx.info.name.clone(),
            hint: hint.into(),
        });
    }
    // the most storage buffers one stage binds: enthalpy_wall (13), enthalpy_implicit (12),
    // dfsph_factor (11)
    let (needed, what) = if setup.scene.heat.is_some() {
        (13, "the heat passes")
    } else {
        (11, "the DFSPH factor pass")
    };
    let storage = ctx.limits.max_storage_buffers_per_shader_stage as u64;
    if storage < needed {
        return Err(GpuError::Limit {
            what: what.into(),
            needed,
            limit: storage,
            unit: "storage buffers",
            limit_name: "max_storage_buffers_per_shader_stage",
            adapter: ctx.info.name.clone(),
            hint: "run on an adapter with more storage-buffer bindings (any desktop Vulkan, Metal or DX12 GPU)".into(),
        });
    }
    Ok(())
}
