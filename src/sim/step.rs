//! One time step (operator splitting, docs/design.md): the slots of
//! sim::schedule in order, each running the simulation's own pass where it has one and then the
//! stages registered for it, every pass on resident buffers:
//! 1. `Neighbours`: the counting sort of the fluid and the neighbour lists (sim::grid)
//! 2. `Factor`: density and the pressure solver's factors
//! 3. with flow: `DivergenceSolve`; `Forces` (non-pressure accelerations); `Integrate`
//!    (v* = v + dt (g + a) first); `DensitySolve`; `AfterSolve`
//! 4. `Heat`, at the positions of the neighbour lists
//! 5. `Advect`, then x += dt v with the statistics reduction (sim::integrate); the CFL time
//!    step for the next step, within the step control's limit.
//!
//! With flow, the step control (sim::control) may redo slots 2-3 up to the end of
//! `DensitySolve` at a smaller dt, from the sorted fields as the sort left them.
//!
//! The host reads back the solvers' control blocks per chunk and, once per step, the readback
//! plan (the statistics, the list status, what the stages add; docs/design.md).

use super::budget;
use super::control::StepControl;
use super::encoding::Encoding;
use super::fields::{Fields, View};
use super::grid::{self, NeighbourGrid};
use super::integrate::{self, Integrator};
use super::params::{vec4, SimParams};
use super::schedule::{Build, Schedule, Slot, Stage};
use super::state;
use super::stats::{GpuStats, StepReport};
use crate::error::GpuError;
use crate::gpu::buffers::{self, cast_vec, Part, ReadPlan, Readback, Readout};
use crate::gpu::{timing::StageTimer, GpuContext};
use crate::scene::Setup;
use std::time::Instant;

pub struct Simulation<'a> {
    ctx: &'a GpuContext,
    pub params: SimParams,
    params_buf: wgpu::Buffer,
    /// Every GPU array, by name.
    pub fields: Fields,
    /// The outputs of the fluid (frames, probes, pictures), the simulation's then the stages'.
    pub views: Vec<View>,
    /// The stages' stats.csv columns, in order.
    pub columns: Vec<&'static str>,
    pub(super) grid: NeighbourGrid,
    integrator: Integrator,
    /// The scene's stages (schedule order) with their method names and slots.
    stages: Vec<(&'static str, &'static [Slot], Box<dyn Stage>)>,
    /// What every step reads back.
    plan: ReadPlan,
    stats: Part<GpuStats>,
    status: Part<[u32; 2]>,
    pub timer: StageTimer,
    readback: Readback,
    pub(super) flow: bool,
    relaxations: u32,
    /// The stages' smallest time-step limit (s).
    pub(super) dt_limit: f64,
    pub(super) cfl_factor: f64,
    pub(super) dt_min: f64,
    pub(super) dt_max: f64,
    pub(super) gravity: f64,
    /// The step control by the solvers.
    control: StepControl,
    /// rho0(t) / rho0_ref as rows [time (s), factor] where a stage sets the rest density apart
    /// from the support radii (params.rest_scale, Method::rest_density_program).
    rest_program: Option<Vec<[f64; 2]>>,
    /// Completed steps.
    pub step: u64,
    /// Simulated time (s).
    pub time: f64,
    /// Simulated time at the start of the last step begun (s): the time of the state the
    /// sorted fields' scratch copies hold.
    pub(super) step_start: f64,
    /// Time step of the next step (s).
    pub dt: f64,
    /// Time step of the last step (s).
    pub dt_prev: f64,
}

impl<'a> Simulation<'a> {
    /// Allocates every field of the scene's schedule (setup.schedule), writes the initial
    /// state, sorts the boundary and computes its volumes, then builds each stage's pipelines
    /// and bind groups once.
    pub fn new(ctx: &'a GpuContext, setup: &Setup) -> Result<Simulation<'a>, GpuError> {
        Self::with_schedule(ctx, setup, &setup.schedule)
    }

    /// The same with another schedule (a test's, with a method of its own).
    pub fn with_schedule(
        ctx: &'a GpuContext,
        setup: &Setup,
        schedule: &Schedule,
    ) -> Result<Simulation<'a>, GpuError> {
        let scene = &setup.scene;
        // every pipeline below takes the scene's support radii
        ctx.variable_support
            .store(setup.variable_support, std::sync::atomic::Ordering::Relaxed);
        let all = budget::fields(setup, schedule);
        budget::check_limits(ctx, setup, schedule, &all)?;
        let n_fluid = setup.fluid_positions.len() as u32;
        let cells = setup.grid_dims.iter().product::<u32>();
        let h = setup.h as f32;
        let params = SimParams {
            n_fluid,
            n_boundary: setup.boundary_positions.len() as u32,
            dim: setup.dim,
            nbr_cap: scene.neighbours.capacity,
            grid_min: vec4(setup.domain_min, 0.0),
            grid_dims: [
                setup.grid_dims[0],
                setup.grid_dims[1],
                setup.grid_dims[2],
                cells,
            ],
            periodic: (0..3).fold(0, |bits, a| bits | ((setup.periodic[a] as u32) << a)),
            h,
            radius: setup.radius as f32,
            rest_density: setup.rest_density as f32,
            mass: setup.mass as f32,
            volume: (setup.mass / setup.rest_density) as f32,
            dt: scene.time.dt_initial as f32,
            dt_prev: scene.time.dt_initial as f32,
            boundary_volume_scale: scene.pressure.boundary_volume_scale as f32,
            moving_boundary: setup.moving_boundary() as u32,
            rest_scale: 0.0,
            support_max: setup.support_max as f32,
            gravity: vec4(setup.gravity, 0.0),
            domain_min: vec4(setup.domain_min, 0.0),
            domain_max: vec4(setup.domain_max, 0.0),
            cell: vec4(setup.cell, 0.0),
            period: vec4(setup.period(), 0.0),
        };
        let params_buf = buffers::uniform(ctx, "params", &params);
        let fields = Fields::allocate(ctx, &all);
        state::init(ctx, setup, &fields);
        super::boundary::akinci2012::init(ctx, setup, &fields);
        for m in &schedule.methods {
            m.init(ctx, setup, &fields);
        }
        // sorts the boundary with its fields, then the volumes of its sorted positions
        let grid = NeighbourGrid::new(ctx, &params_buf, &fields, setup.moving_boundary());
        super::boundary::akinci2012::compute_volumes(ctx, &params_buf, &fields);
        let integrator = Integrator::new(ctx, &params_buf, &fields);
        let mut plan = ReadPlan::default();
        let stats = plan.add(fields.buffer(integrate::STATS), 1);
        let status = plan.add(fields.buffer(grid::STATUS), 1);
        let mut build = Build {
            ctx,
            setup,
            params: &params_buf,
            fields: &fields,
            readback: &mut plan,
            joint_terms: Vec::new(),
        };
        let stages = schedule
            .methods
            .iter()
            .map(|m| (m.name(), m.slots(), m.build(&mut build)))
            .collect();
        let mut views = state::views();
        let mut columns = Vec::new();
        for m in &schedule.methods {
            views.extend(m.views(setup));
            columns.extend(m.columns(setup));
        }
        let t = &scene.time;
        let dt = setup.first_dt_within(schedule.dt_limit());
        Ok(Simulation {
            ctx,
            params,
            params_buf,
            fields,
            views,
            columns,
            grid,
            integrator,
            stages,
            plan,
            stats,
            status,
            timer: StageTimer::new(ctx),
            readback: Readback::new(),
            flow: scene.flow.enabled,
            relaxations: schedule
                .methods
                .iter()
                .map(|m| m.relaxations())
                .max()
                .unwrap_or(0),
            dt_limit: schedule.dt_limit(),
            cfl_factor: t.cfl_factor,
            dt_min: t.dt_min,
            dt_max: t.dt_max,
            gravity: setup.gravity.length(),
            control: StepControl::new(&scene.time, scene.flow.enabled),
            rest_program: schedule
                .methods
                .iter()
                .find_map(|m| m.rest_density_program()),
            step: 0,
            time: 0.0,
            step_start: 0.0,
            dt,
            dt_prev: dt,
        })
    }

    /// The GPU the simulation runs on.
    pub fn ctx(&self) -> &'a GpuContext {
        self.ctx
    }

    /// Fluid particles.
    pub fn n(&self) -> u32 {
        self.params.n_fluid
    }

    /// Boundary particles.
    pub fn n_boundary(&self) -> u32 {
        self.params.n_boundary
    }

    /// The stage of type T, if the scene has it (tests and diagnostics).
    pub fn stage<T: 'static>(&self) -> Option<&T> {
        self.stages
            .iter()
            .find_map(|(_, _, s)| (**s).as_any().downcast_ref::<T>())
    }

    fn write_params(&mut self) {
        let rest = rest_scale(&self.rest_program, self.time + self.dt);
        upload(
            self.ctx,
            &self.params_buf,
            &mut self.params,
            [self.dt, self.dt_prev],
            rest,
        );
    }

    /// Records one slot: the simulation's own pass of the slot, then its stages in order.
    fn run_slot(
        slot: Slot,
        e: &mut Encoding,
        grid: &NeighbourGrid,
        integrator: &Integrator,
        stages: &mut [(&'static str, &'static [Slot], Box<dyn Stage>)],
    ) -> Result<(), GpuError> {
        match slot {
            Slot::Neighbours => {
                let (encoder, timer) = e.parts();
                grid.encode(encoder, timer);
            }
            Slot::Forces => integrator.clear_accel(e.encoder()),
            Slot::Integrate => integrator.encode_integrate(e),
            _ => {}
        }
        for (_, slots, stage) in stages.iter_mut() {
            if slots.contains(&slot) {
                stage.encode(slot, e)?;
            }
        }
        if slot == Slot::Advect {
            integrator.encode_advect(e);
        }
        Ok(())
    }

    /// Sort, neighbour lists, density and the stages' initial state for the current positions
    /// (for output before step 1), after the initial relaxation.
    pub fn prepare(&mut self) -> Result<(), crate::error::Error> {
        self.write_params();
        if self.flow && self.relaxations > 0 {
            self.relax_initial_positions()?;
        }
        self.submit(&[Slot::Neighbours, Slot::Factor, Slot::Initial])?;
        self.ctx.wait()?;
        // setup work is not part of the per-stage profile
        self.timer = StageTimer::new(self.ctx);
        Ok(())
    }

    /// Records `slots` into one submission (solvers read part-way) without advancing time.
    pub(super) fn submit(&mut self, slots: &[Slot]) -> Result<(), GpuError> {
        let mut e = Encoding::new(self.ctx, &mut self.timer, &mut self.readback, self.time);
        for &slot in slots {
            Self::run_slot(slot, &mut e, &self.grid, &self.integrator, &mut self.stages)?;
        }
        e.submit();
        Ok(())
    }

    /// The initial relaxation (`pressure.initial_relaxation`): position-only solves (the
    /// `Relax` slot, then `Advect`), the initial velocities kept, the stages told when it ends.
    fn relax_initial_positions(&mut self) -> Result<(), crate::error::Error> {
        let by_id: Vec<[f32; 4]> = self.read_by_id(state::VEL)?;
        // which particles start frozen (the hold keeps them in place)
        self.submit(&[Slot::Initial])?;
        for _ in 0..self.relaxations {
            self.submit(&[Slot::Neighbours, Slot::Factor, Slot::Relax, Slot::Advect])?;
        }
        let stats: GpuStats = self.read_field::<GpuStats>(integrate::STATS)?[0];
        if stats.bad > 0 {
            return Err(self.unstable(format!(
                "the initial relaxation left {} particle(s) non-finite or outside the domain \
                 (first: particle {}); check the initial state, or set \
                 pressure.initial_relaxation = 0",
                stats.bad, stats.bad_id
            )));
        }
        {
            let mut e = Encoding::new(self.ctx, &mut self.timer, &mut self.readback, self.time);
            for (_, _, stage) in self.stages.iter_mut() {
                stage.relaxed(&mut e);
            }
            e.submit();
        }
        // the initial velocities back, in the order the relaxation left
        let ids: Vec<u32> = self.read_field(state::IDS)?;
        let vel: Vec<[f32; 4]> = ids.iter().map(|&id| by_id[id as usize]).collect();
        self.ctx.queue.write_buffer(
            self.fields.buffer(state::VEL),
            0,
            bytemuck::cast_slice(&vel),
        );
        Ok(())
    }

    /// Advances by one time step. With flow, a step whose solves did not converge is redone
    /// from its start at a smaller dt where the step control allows it (sim::control). On an
    /// unstable state the error names step, quantity and particle; the state at the start of
    /// this step stays readable with `read_frame(true)`.
    pub fn step(&mut self) -> Result<StepReport, crate::error::Error> {
        let start = Instant::now();
        let mut dt = self.dt;
        let (ctx, dt_prev, time) = (self.ctx, self.dt_prev, self.time);
        let (buffer, params, program) = (&self.params_buf, &mut self.params, &self.rest_program);
        let mut set_dt = |dt: f64| {
            let rest = rest_scale(program, time + dt);
            upload(ctx, buffer, params, [dt, dt_prev], rest)
        };
        set_dt(dt);
        self.step_start = self.time;
        let flow = self.flow;
        // the slots up to the end of the solves, which a redone step runs again from `Factor`
        let at = |slot| {
            Slot::STEP
                .iter()
                .position(|s| *s == slot)
                .expect("a step slot")
        };
        let (solving, rest) = Slot::STEP.split_at(at(Slot::DensitySolve) + 1);
        let factor = at(Slot::Factor);
        let mut retries = 0;
        let mut ends: Vec<super::control::SolveEnd>;
        let bytes = {
            let mut e = Encoding::new(self.ctx, &mut self.timer, &mut self.readback, self.time);
            loop {
                let from = if retries == 0 { 0 } else { factor };
                for &slot in &solving[from..] {
                    if flow || !slot.is_flow() {
                        Self::run_slot(
                            slot,
                            &mut e,
                            &self.grid,
                            &self.integrator,
                            &mut self.stages,
                        )?;
                    }
                }
                ends = self
                    .stages
                    .iter()
                    .flat_map(|(_, _, s)| s.solves())
                    .collect();
                let Some(smaller) = self.control.retry(dt, &ends, retries) else {
                    break;
                };
                // what this attempt recorded goes first; the new dt applies to what follows
                e.flush();
                self.grid.encode_restore(e.encoder());
                for (_, _, stage) in self.stages.iter_mut() {
                    stage.redo();
                }
                dt = smaller;
                set_dt(dt);
                retries += 1;
            }
            e.dt = dt;
            for &slot in rest {
                if flow || !slot.is_flow() {
                    Self::run_slot(slot, &mut e, &self.grid, &self.integrator, &mut self.stages)?;
                }
            }
            e.finish(&self.plan.parts())?
        };
        let read = Readout::new(bytes);
        let s = read.one(self.stats);
        let status = read.one(self.status);
        self.step += 1;
        self.time += dt;
        let mut report = StepReport {
            step: self.step,
            time: self.time,
            dt,
            particles: self.n(),
            kinetic_energy: s.kinetic_energy as f64,
            potential_energy: s.potential_energy as f64,
            density_error_max: s.compression_max as f64,
            compression_max_id: s.compression_max_id,
            volume: s.volume as f64,
            v_max: (s.speed2_max as f64).sqrt(),
            speed_max_id: s.speed_max_id,
            retries,
            converged: ends.iter().all(|e| e.converged),
            ..Default::default()
        };
        self.diagnose(&s, status)?;
        for k in 0..self.stages.len() {
            if let Err(d) = self.stages[k].2.finish(&read, &mut report) {
                return Err(self.unstable(d));
            }
        }
        let limit = self.control.next_limit(dt, &ends, retries);
        self.dt_prev = dt;
        self.dt = self.next_dt(&report, limit)?;
        Ok(StepReport {
            wall_ms: start.elapsed().as_secs_f64() * 1e3,
            ..report
        })
    }

    /// Runs `slots` once for the current state without advancing (sort and lists first; the
    /// `Forces` slot clears the acceleration first), e.g. [Factor, Forces] to see a force
    /// stage's accelerations. For tests.
    pub fn evaluate(&mut self, slots: &[Slot]) -> Result<(), GpuError> {
        self.write_params();
        let mut all = vec![Slot::Neighbours];
        all.extend_from_slice(slots);
        self.submit(&all)?;
        self.ctx.wait()
    }

    /// A field as Pod values (fluid fields in slot order).
    pub fn read_field<T: bytemuck::Pod>(&mut self, name: &str) -> Result<Vec<T>, GpuError> {
        let f = self.fields.field(name);
        let bytes = f.bytes();
        let buffer = self.fields.buffer(name).clone();
        self.read_buffer(&buffer, bytes)
    }

    /// A fluid field in particle id order.
    pub fn read_by_id<T: bytemuck::Pod + Default>(
        &mut self,
        name: &str,
    ) -> Result<Vec<T>, GpuError> {
        let values: Vec<T> = self.read_field(name)?;
        let ids: Vec<u32> = self.read_field(state::IDS)?;
        let mut out = vec![T::default(); ids.len()];
        for (slot, &id) in ids.iter().enumerate() {
            out[id as usize] = values[slot];
        }
        Ok(out)
    }

    /// The first `bytes` of a buffer as Pod values (tests and diagnostics).
    pub fn read_buffer<T: bytemuck::Pod>(
        &mut self,
        buffer: &wgpu::Buffer,
        bytes: u64,
    ) -> Result<Vec<T>, GpuError> {
        let enc = self.ctx.device.create_command_encoder(&Default::default());
        let b = self.readback.read(self.ctx, enc, &[(buffer, bytes)])?;
        Ok(cast_vec(&b[0]))
    }

    /// Reads several buffers in one submission.
    pub(super) fn read_parts(
        &mut self,
        parts: &[(&wgpu::Buffer, u64)],
    ) -> Result<Vec<Vec<u8>>, GpuError> {
        let enc = self.ctx.device.create_command_encoder(&Default::default());
        self.readback.read(self.ctx, enc, parts)
    }

    /// The stages, with their method names (frames, checkpoints).
    pub(super) fn stages(&self) -> impl Iterator<Item = (&'static str, &dyn Stage)> {
        self.stages.iter().map(|(n, _, s)| (*n, s.as_ref()))
    }

    pub(super) fn stages_mut(
        &mut self,
    ) -> impl Iterator<Item = (&'static str, &mut Box<dyn Stage>)> {
        self.stages.iter_mut().map(|(n, _, s)| (*n, s))
    }
}

/// The rest-density factor of a step that ends at `t` (s), for params.rest_scale: 0 where the
/// rest density follows from the support radii.
fn rest_scale(program: &Option<Vec<[f64; 2]>>, t: f64) -> f32 {
    program
        .as_ref()
        .map_or(0.0, |rows| crate::scene::table_at(rows, t) as f32)
}

/// Writes the parameters with this step's dt and the last step's (s) and the step's
/// rest-density factor to the uniform; it takes effect from the next submission on.
fn upload(
    ctx: &GpuContext,
    buffer: &wgpu::Buffer,
    params: &mut SimParams,
    [dt, dt_prev]: [f64; 2],
    rest_scale: f32,
) {
    params.dt = dt as f32;
    params.dt_prev = dt_prev as f32;
    params.rest_scale = rest_scale;
    ctx.queue
        .write_buffer(buffer, 0, bytemuck::bytes_of(params));
}
