//! Divergence-free SPH (DFSPH): Bender & Koschier, "Divergence-free SPH for incompressible and
//! viscous fluids", IEEE TVCG 23(3), 2017, doi 10.1109/TVCG.2016.2578335 (Alg. 2 and 3), in the
//! kappa form of SPlisHSPlasH 2.16 (../shared/REFERENCE-SPLISHSPLASH.md section 3).
//!
//! Both solvers are Jacobi iterations that stay on the GPU: per iteration one pass computes the
//! pressure acceleration from kappa (dfsph_pressure_accel.wgsl), one updates kappa and each
//! particle's residual (dfsph_jacobi.wgsl), and a one-workgroup pass sums the residuals and
//! decides convergence (dfsph_check.wgsl). Passes after convergence return at once, so the host
//! records a chunk of iterations and reads back one 16-byte control block per chunk.
//! The pressure acceleration reads (x_j, kappa_j) as one vec4 from `pos_kappa`, which the
//! solver's initialisation (dfsph_factor, dfsph_source) and each Jacobi pass write (the Jacobi
//! pass reads its own x_i and kappa_i from it too); `kappa` and `kappa_v` stay the solvers'
//! state (warm start, checkpoints, force probes), written at initialisation and by the
//! closing dfsph_apply pass.
//! CPU reference: src/cpu/dfsph.rs.

use crate::gpu::{buffers, groups, shaders, timing::StageTimer, GpuContext};
use crate::sim::grid::NeighbourLists;
use crate::sim::state::FluidState;
use bytemuck::{Pod, Zeroable};

/// Keep in sync with `SolverParams` in shaders/shared/dfsph.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct SolverParams {
    pub min_iterations: u32,
    pub max_iterations: u32,
    pub neighbour_threshold: u32,
    pub mode: u32,
    pub max_error: f32,
    pub warm_start_cap: f32,
    /// Fraction of the capped last-step kappa the solver starts from.
    pub warm_start: f32,
    pub _pad: f32,
}

/// Keep in sync with `SolverControl` in shaders/shared/dfsph.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct SolverControl {
    pub iterations: u32,
    pub done: u32,
    /// Average error of the last iteration, a fraction of rho0.
    pub error: f32,
    pub _pad: u32,
}

/// Which of the two solvers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Solver {
    Divergence,
    Density,
}

/// Bind groups of one solver (its own kappa buffer and control block).
struct SolverBindings {
    accel: wgpu::BindGroup,
    jacobi: wgpu::BindGroup,
    check: wgpu::BindGroup,
    apply: wgpu::BindGroup,
    control: wgpu::Buffer,
    params: wgpu::Buffer,
    max_iterations: u32,
}

pub struct Dfsph {
    factor: wgpu::ComputePipeline,
    source: wgpu::ComputePipeline,
    accel: wgpu::ComputePipeline,
    jacobi: wgpu::ComputePipeline,
    check: wgpu::ComputePipeline,
    apply: wgpu::ComputePipeline,
    factor_bg: wgpu::BindGroup,
    source_bg: wgpu::BindGroup,
    divergence: SolverBindings,
    density: SolverBindings,
    n: u32,
    _residual: wgpu::Buffer,
    _pos_kappa: wgpu::Buffer,
}

/// Settings of both solvers, from the scene.
pub struct DfsphSettings {
    pub divergence: SolverParams,
    pub density: SolverParams,
}

impl DfsphSettings {
    pub fn from_scene(p: &crate::scene::Pressure, dim: u32) -> DfsphSettings {
        DfsphSettings {
            divergence: SolverParams {
                min_iterations: 1,
                max_iterations: p.divergence_max_iterations,
                neighbour_threshold: if dim == 3 { 20 } else { 7 },
                mode: 0,
                max_error: (p.divergence_error_percent / 100.0) as f32,
                // a disabled divergence solver keeps kappa_v at zero
                warm_start_cap: if p.divergence_solver { 0.5 } else { 0.0 },
                // the divergence-free solve keeps the reference's 1/2
                warm_start: 0.5,
                _pad: 0.0,
            },
            density: SolverParams {
                min_iterations: p.min_iterations,
                max_iterations: p.max_iterations,
                neighbour_threshold: 0,
                mode: 1,
                max_error: (p.density_error_percent / 100.0) as f32,
                warm_start_cap: 2.5e-4,
                warm_start: p.warm_start as f32,
                _pad: 0.0,
            },
        }
    }
}

impl Dfsph {
    /// Bytes per fluid particle: the Jacobi residual the convergence check sums, and
    /// (x_i, kappa_i) packed for the pressure accelerations.
    pub const BYTES_PER_PARTICLE: u64 = 4 + 16;

    pub fn new(
        ctx: &GpuContext,
        params: &wgpu::Buffer,
        fluid: &FluidState,
        lists: &NeighbourLists,
        bpos: &wgpu::Buffer,
        settings: &DfsphSettings,
    ) -> Dfsph {
        let factor = shaders::pipeline(ctx, "dfsph_factor", "main");
        let source = shaders::pipeline(ctx, "dfsph_source", "main");
        let accel = shaders::pipeline(ctx, "dfsph_pressure_accel", "main");
        let jacobi = shaders::pipeline(ctx, "dfsph_jacobi", "main");
        let check = shaders::pipeline(ctx, "dfsph_check", "main");
        let apply = shaders::pipeline(ctx, "dfsph_apply", "main");
        let residual = buffers::storage_zeroed(ctx, "dfsph.residual", fluid.n as u64 * 4);
        // (x_i, kappa_i) of the solver running, one vec4 per neighbour in the pressure
        // acceleration (shaders/shared/dfsph_pressure_accel.wgsl): the solver's
        // initialisation (factor or source pass) and each Jacobi pass write it
        let pos_kappa = buffers::storage_zeroed(ctx, "dfsph.pos_kappa", fluid.n as u64 * 16);
        let solver = |which: &str, sp: &SolverParams, kappa: &wgpu::Buffer| {
            let uniform = buffers::uniform(ctx, &format!("dfsph.{which}.params"), sp);
            let control = buffers::storage(
                ctx,
                &format!("dfsph.{which}.control"),
                &[SolverControl::default()],
            );
            SolverBindings {
                accel: buffers::bind(
                    ctx,
                    &accel,
                    "dfsph_pressure_accel",
                    &[
                        (0, params),
                        (2, &pos_kappa),
                        (4, &fluid.boundary_grad),
                        (5, &lists.nbrs),
                        (6, &lists.nbr_count),
                        (7, &control),
                        (8, &fluid.accel),
                    ],
                ),
                jacobi: buffers::bind(
                    ctx,
                    &jacobi,
                    "dfsph_jacobi",
                    &[
                        (0, params),
                        (1, &uniform),
                        (2, &fluid.pos.main),
                        (3, &fluid.accel),
                        (4, &fluid.boundary_grad),
                        (5, &lists.nbrs),
                        (6, &lists.nbr_count),
                        (7, &control),
                        (8, &fluid.alpha_source),
                        (11, &residual),
                        (12, &pos_kappa),
                    ],
                ),
                check: buffers::bind(
                    ctx,
                    &check,
                    "dfsph_check",
                    &[(0, params), (1, &uniform), (2, &residual), (3, &control)],
                ),
                apply: buffers::bind(
                    ctx,
                    &apply,
                    "dfsph_apply",
                    &[
                        (0, params),
                        (1, &pos_kappa),
                        (2, kappa),
                        (3, &fluid.boundary_grad),
                        (4, &lists.nbrs),
                        (5, &lists.nbr_count),
                        (6, &fluid.vel.main),
                    ],
                ),
                control,
                params: uniform,
                max_iterations: sp.max_iterations,
            }
        };
        let divergence = solver("divergence", &settings.divergence, &fluid.kappa_v.main);
        let density = solver("density", &settings.density, &fluid.kappa.main);
        let factor_bg = buffers::bind(
            ctx,
            &factor,
            "dfsph_factor",
            &[
                (0, params),
                (1, &divergence.params),
                (2, &fluid.pos.main),
                (3, &fluid.vel.main),
                (4, bpos),
                (5, &lists.nbrs),
                (6, &lists.nbr_count),
                (7, &fluid.rho),
                (8, &fluid.alpha_source),
                (9, &lists.nbrs),
                (10, &fluid.kappa_v.main),
                (11, &divergence.control),
                (12, &fluid.boundary_grad),
                (13, &pos_kappa),
            ],
        );
        let source_bg = buffers::bind(
            ctx,
            &source,
            "dfsph_source",
            &[
                (0, params),
                (1, &density.params),
                (2, &fluid.pos.main),
                (3, &fluid.vel.main),
                (4, &fluid.boundary_grad),
                (5, &lists.nbrs),
                (6, &lists.nbr_count),
                (7, &fluid.rho),
                (8, &fluid.alpha_source),
                (9, &fluid.kappa.main),
                (10, &density.control),
                (11, &pos_kappa),
            ],
        );
        Dfsph {
            factor,
            source,
            accel,
            jacobi,
            check,
            apply,
            factor_bg,
            source_bg,
            divergence,
            density,
            n: fluid.n,
            _residual: residual,
            _pos_kappa: pos_kappa,
        }
    }

    fn bindings(&self, which: Solver) -> &SolverBindings {
        match which {
            Solver::Divergence => &self.divergence,
            Solver::Density => &self.density,
        }
    }

    pub fn control(&self, which: Solver) -> &wgpu::Buffer {
        &self.bindings(which).control
    }

    pub fn max_iterations(&self, which: Solver) -> u32 {
        self.bindings(which).max_iterations
    }

    /// Replaces the constant-density solver's parameters (the initial relaxation solves
    /// tighter than the steps do).
    pub fn set_density_params(&mut self, ctx: &GpuContext, sp: &SolverParams) {
        ctx.queue
            .write_buffer(&self.density.params, 0, bytemuck::bytes_of(sp));
        self.density.max_iterations = sp.max_iterations;
    }

    /// Density, alpha, and the divergence solver's source and warm start.
    pub fn encode_factor(&self, encoder: &mut wgpu::CommandEncoder, timer: &mut StageTimer) {
        let mut pass = timer.pass(encoder, "dfsph.factor");
        pass.set_pipeline(&self.factor);
        pass.set_bind_group(0, &self.factor_bg, &[]);
        pass.dispatch_workgroups(groups(self.n), 1, 1);
    }

    /// The constant-density solver's source (predicted density) and warm start.
    pub fn encode_density_source(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        timer: &mut StageTimer,
    ) {
        let mut pass = timer.pass(encoder, "dfsph.density");
        pass.set_pipeline(&self.source);
        pass.set_bind_group(0, &self.source_bg, &[]);
        pass.dispatch_workgroups(groups(self.n), 1, 1);
    }

    /// `count` Jacobi iterations (no-ops once converged). The solver's initialisation must have
    /// run earlier in the step (the factor pass for the divergence solver, the density source
    /// for the constant-density one): it writes the `pos_kappa` these passes read.
    pub fn encode_iterations(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        timer: &mut StageTimer,
        which: Solver,
        count: u32,
    ) {
        let b = self.bindings(which);
        let mut pass = timer.pass(encoder, stage_label(which));
        for _ in 0..count {
            pass.set_pipeline(&self.accel);
            pass.set_bind_group(0, &b.accel, &[]);
            pass.dispatch_workgroups(groups(self.n), 1, 1);
            pass.set_pipeline(&self.jacobi);
            pass.set_bind_group(0, &b.jacobi, &[]);
            pass.dispatch_workgroups(groups(self.n), 1, 1);
            pass.set_pipeline(&self.check);
            pass.set_bind_group(0, &b.check, &[]);
            pass.dispatch_workgroups(1, 1, 1);
        }
    }

    /// v += dt a with the final kappa of the solver (from `pos_kappa`; see encode_iterations).
    pub fn encode_apply(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        timer: &mut StageTimer,
        which: Solver,
    ) {
        let mut pass = timer.pass(encoder, stage_label(which));
        pass.set_pipeline(&self.apply);
        pass.set_bind_group(0, &self.bindings(which).apply, &[]);
        pass.dispatch_workgroups(groups(self.n), 1, 1);
    }
}

fn stage_label(which: Solver) -> &'static str {
    match which {
        Solver::Divergence => "dfsph.divergence",
        Solver::Density => "dfsph.density",
    }
}
