//! Heat conduction in specific enthalpy (Jeske et al. 2022, "Quantitative evaluation of SPH in
//! TIG spot welding", Comput. Part. Mech., doi 10.1007/s40571-022-00465-x), with the
//! pairwise-conservative Cleary & Monaghan 1999 Laplacian and the harmonic mean of the
//! conductivities. Walls are insulated, held at a temperature, or conduct with a material of
//! their own (`enthalpy.wall_*`, the wall particles' enthalpy in their Akinci volume). Per
//! step, after the pressure solve and before advection (the positions of the neighbour lists):
//! - explicit (forward Euler, its step capped at the stable limit by the host):
//!   `enthalpy.conduction` (and `enthalpy.wall_conduction`) update h from the temperatures at
//!   the end of the last step;
//! - implicit (backward Euler): `enthalpy.implicit_setup`, then `enthalpy.jacobi` iterations
//!   for the new temperatures of fluid and conducting walls (the host reads the largest change
//!   every `check_every`), then the conduction passes with those temperatures (conservative at
//!   any residual);
//!
//! then `enthalpy.temperature` (and `enthalpy.wall_temperature`) take T, lambda and the liquid
//! fraction from the new h by the material's enthalpy table, with the thermal statistics.
//!
//! Shaders: enthalpy_conduction.wgsl, enthalpy_implicit.wgsl, enthalpy_temperature.wgsl,
//! enthalpy_wall.wgsl; CPU reference: src/cpu/enthalpy.rs.

use crate::gpu::{buffers, groups, shaders, timing::StageTimer, GpuContext};
use crate::scene::{HeatSolver, Setup};
use crate::sim::boundary::akinci2012::Akinci2012Boundary;
use crate::sim::grid::{CellGrid, NeighbourLists};
use crate::sim::state::FluidState;
use bytemuck::{Pod, Zeroable};

/// shaders/enthalpy_temperature.wgsl `ThermalCount`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct ThermalCount {
    pub groups: u32,
    pub pad: [u32; 3],
}

/// shaders/enthalpy_sources.wgsl `HeatParams`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct HeatParams {
    pub time: f32,
    pub sources: u32,
    pub convection: f32,
    pub emissivity: f32,
    pub ambient: f32,
    pub pad: [f32; 3],
}

/// shaders/enthalpy_sources.wgsl `HeatSource`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct GpuHeatSource {
    pub position: [f32; 4],
    pub velocity: [f32; 4],
    pub direction: [f32; 4],
    pub p0: [f32; 4],
    pub p1: [f32; 4],
}

/// Sources and losses (enthalpy_sources.wgsl), built when the scene has either.
struct Sources {
    pipeline: wgpu::ComputePipeline,
    bind_group: wgpu::BindGroup,
    params: HeatParams,
    uniform: wgpu::Buffer,
    /// Per particle: (power taken in W or W/m, 1 on the free surface).
    power: wgpu::Buffer,
    _keep: Vec<wgpu::Buffer>,
}

/// The thermal statistics of a step, as the GPU reduces them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ThermalStats {
    pub t_min: f64,
    pub t_max: f64,
    pub t_mean: f64,
    /// Total enthalpy sum m h (J, relative to 293.15 K).
    pub enthalpy: f64,
    /// Mean liquid fraction.
    pub liquid_fraction: f64,
    /// Jacobi iterations of the implicit solver (0 for the explicit one).
    pub iterations: u32,
    /// The implicit solver's last change (K).
    pub residual: f64,
    /// With conducting walls: theirs.
    pub walls: Option<WallStats>,
}

/// The conducting walls' thermal statistics of a step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WallStats {
    pub t_min: f64,
    pub t_max: f64,
    /// Total enthalpy sum rho_b V_b h_b (J, relative to 293.15 K).
    pub enthalpy: f64,
}

/// Conducting walls (enthalpy_wall.wgsl), built when a scene has one.
struct Walls {
    n: u32,
    conduction: wgpu::ComputePipeline,
    /// Conduction with the start-of-step temperatures (explicit solver).
    conduction_bg: wgpu::BindGroup,
    temperature: (wgpu::ComputePipeline, wgpu::BindGroup),
    /// The statistics' reduction (enthalpy_temperature.wgsl `reduce` over the walls' partials).
    reduce_bg: wgpu::BindGroup,
    /// The reduced statistics: 32 bytes.
    totals: wgpu::Buffer,
    implicit: Option<WallsImplicit>,
    _keep: [wgpu::Buffer; 2],
}

/// The walls' part of the implicit solve.
struct WallsImplicit {
    setup: (wgpu::ComputePipeline, wgpu::BindGroup),
    jacobi: wgpu::ComputePipeline,
    /// As Implicit::jacobi_bg: [parity][residual slot].
    jacobi_bg: [[wgpu::BindGroup; 2]; 2],
    /// Conduction with the temperatures of iterate 0 or 1.
    final_bg: [wgpu::BindGroup; 2],
    _coeff: wgpu::Buffer,
}

/// The implicit solver's passes and iterates (two ping-pong buffers).
struct Implicit {
    setup: (wgpu::ComputePipeline, wgpu::BindGroup),
    /// Jacobi from iterate 0 into 1 and from 1 into 0 ([parity]), recording the largest change
    /// into residual 0 or 1 ([slot]).
    jacobi: wgpu::ComputePipeline,
    jacobi_bg: [[wgpu::BindGroup; 2]; 2],
    /// Conduction with the temperatures of iterate 0 or 1.
    conduction_bg: [wgpu::BindGroup; 2],
    iterates: [wgpu::Buffer; 2],
    /// The walls' iterates, (T, lambda, liquid fraction, tag) per wall particle.
    wall_iterates: [wgpu::Buffer; 2],
    /// The largest change of a chunk's second-to-last and last sweep (f32 bits).
    residual: [wgpu::Buffer; 2],
    /// Sweeps to record first in the next step: what this step needed, estimated from the
    /// contraction between the last two sweeps.
    first_chunk: std::cell::Cell<u32>,
    tolerance: f64,
    max_iterations: u32,
    check_every: u32,
    _keep: Vec<wgpu::Buffer>,
}

pub struct Enthalpy {
    n: u32,
    mass: f64,
    conduction: (wgpu::ComputePipeline, wgpu::BindGroup),
    temperature: (wgpu::ComputePipeline, wgpu::BindGroup),
    reduce: (wgpu::ComputePipeline, wgpu::BindGroup),
    /// The reduced statistics: 32 bytes.
    pub totals: wgpu::Buffer,
    implicit: Option<Implicit>,
    sources: Option<Sources>,
    walls: Option<Walls>,
    state: wgpu::Buffer,
    wall_state: wgpu::Buffer,
    /// The enthalpy tables, and the dynamic viscosity per row (read by the viscosity stage).
    pub table: wgpu::Buffer,
    pub viscosity_rows: wgpu::Buffer,
    _keep: Vec<wgpu::Buffer>,
}

impl Enthalpy {
    pub fn new(
        ctx: &GpuContext,
        params: &wgpu::Buffer,
        fluid: &FluidState,
        grid: &CellGrid,
        lists: &NeighbourLists,
        boundary: &Akinci2012Boundary,
        setup: &Setup,
    ) -> Enthalpy {
        let th = setup.thermal.as_ref().expect("a scene with heat");
        let tables = &th.tables;
        let settings = setup.scene.heat.as_ref().expect("a scene with heat");
        let mass = setup.mass;
        let t = fluid.thermal.as_ref().expect("a fluid with thermal state");
        let wall = boundary
            .thermal
            .as_ref()
            .expect("wall thermal state with heat");
        // one header row per material (first row, row count, density), then every material's rows
        let mut rows: Vec<[f32; 4]> = Vec::new();
        let mut first = tables.len();
        for (t, rho) in tables.iter().zip(&th.densities) {
            rows.push([first as f32, t.rows.len() as f32, *rho as f32, 0.0]);
            first += t.rows.len();
        }
        for t in tables {
            rows.extend(t.rows.iter().map(|r| r.map(|v| v as f32)));
        }
        let table_buf = buffers::storage(ctx, "enthalpy.table", &rows);
        // mu per row, for the viscosity stage's mu(T); 0 on the header rows
        let mut mu = vec![0f32; tables.len()];
        for t in tables {
            mu.extend(t.viscosity.iter().map(|&v| v as f32));
        }
        let viscosity_rows = buffers::storage(ctx, "enthalpy.viscosity_rows", &mu);
        let wg = groups(fluid.n);
        let count = buffers::uniform(
            ctx,
            "enthalpy.count",
            &ThermalCount {
                groups: wg,
                pad: [0; 3],
            },
        );
        let partials = buffers::storage_zeroed(ctx, "enthalpy.partials", wg as u64 * 32);
        let totals = buffers::storage_zeroed(ctx, "enthalpy.totals", 32);
        let conduction = shaders::pipeline(ctx, "enthalpy_conduction", "main");
        // conduction from the temperatures in `temps` (T in x, lambda in y, held in w) and
        // `btemps` (the walls')
        let conduction_with = |temps: &wgpu::Buffer, btemps: &wgpu::Buffer| {
            buffers::bind(
                ctx,
                &conduction,
                "enthalpy.conduction",
                &[
                    (0, params),
                    (1, &fluid.pos.main),
                    (2, &fluid.rho),
                    (3, &lists.nbrs),
                    (4, &lists.nbr_count),
                    (5, temps),
                    (6, &boundary.pos),
                    (7, btemps),
                    (8, &t.enthalpy.main),
                    (9, &lists.nbrs),
                ],
            )
        };
        let conduction_bg = conduction_with(&t.state.main, &wall.state);
        let n_boundary = boundary.n;
        let losses = settings.convection > 0.0 || settings.emissivity > 0.0;
        let sources = (!th.sources.is_empty() || losses).then(|| {
            let mut list: Vec<GpuHeatSource> = th
                .sources
                .iter()
                .map(|s| {
                    let p = s.params.map(|v| v as f32);
                    GpuHeatSource {
                        position: crate::sim::params::vec4(s.position, 0.0),
                        velocity: crate::sim::params::vec4(s.velocity, 0.0),
                        direction: crate::sim::params::vec4(s.direction, s.kind as f32),
                        p0: [p[0], p[1], p[2], p[3]],
                        p1: [p[4], p[5], p[6], 0.0],
                    }
                })
                .collect();
            let heat_params = HeatParams {
                time: 0.0,
                sources: th.sources.len() as u32,
                convection: settings.convection as f32,
                emissivity: settings.emissivity as f32,
                ambient: settings.ambient as f32,
                pad: [0.0; 3],
            };
            let uniform = buffers::uniform(ctx, "enthalpy.heat_params", &heat_params);
            // a binding holds at least one source; `sources` counts the real ones
            if list.is_empty() {
                list.push(GpuHeatSource::zeroed());
            }
            let list_buf = buffers::storage(ctx, "enthalpy.sources", &list);
            let power = buffers::storage_zeroed(ctx, "enthalpy.power", fluid.n as u64 * 8);
            let pipeline = shaders::pipeline(ctx, "enthalpy_sources", "main");
            let bind_group = buffers::bind(
                ctx,
                &pipeline,
                "enthalpy.sources",
                &[
                    (0, params),
                    (1, &uniform),
                    (2, &list_buf),
                    (3, &fluid.pos.main),
                    (4, &fluid.rho),
                    (5, &lists.nbrs),
                    (6, &lists.nbr_count),
                    (7, &boundary.pos),
                    (8, &t.state.main),
                    (9, &t.enthalpy.main),
                    (10, &power),
                    (11, &lists.nbrs),
                ],
            );
            Sources {
                pipeline,
                bind_group,
                params: heat_params,
                uniform,
                power,
                _keep: vec![list_buf],
            }
        });
        let implicit = (settings.solver == HeatSolver::Implicit).then(|| {
            let iterates = [0, 1].map(|k| {
                buffers::storage_zeroed(ctx, &format!("enthalpy.iterate{k}"), fluid.n as u64 * 16)
            });
            // without conducting walls the fluid's iterations read the fixed wall state
            let wall_iterates = if wall.conducting > 0 {
                [0, 1].map(|k| {
                    buffers::storage_zeroed(
                        ctx,
                        &format!("enthalpy.wall_iterate{k}"),
                        n_boundary as u64 * 16,
                    )
                })
            } else {
                [wall.state.clone(), wall.state.clone()]
            };
            let coeff = buffers::storage_zeroed(ctx, "enthalpy.coeff", fluid.n as u64 * 8);
            let residual =
                [0, 1].map(|k| buffers::storage_zeroed(ctx, &format!("enthalpy.residual{k}"), 4));
            let setup = shaders::pipeline(ctx, "enthalpy_implicit", "setup");
            let setup_bg = buffers::bind(
                ctx,
                &setup,
                "enthalpy.implicit_setup",
                &[
                    (0, params),
                    (2, &table_buf),
                    (3, &fluid.pos.main),
                    (4, &fluid.rho),
                    (5, &lists.nbrs),
                    (6, &lists.nbr_count),
                    (7, &t.enthalpy.main),
                    (8, &boundary.pos),
                    (9, &wall.state),
                    (10, &coeff),
                    (11, &iterates[0]),
                    (14, &lists.nbrs),
                ],
            );
            let jacobi = shaders::pipeline(ctx, "enthalpy_implicit", "jacobi");
            let jacobi_bg = [(0, 1), (1, 0)].map(|(a, b)| {
                [0, 1].map(|slot| {
                    buffers::bind(
                        ctx,
                        &jacobi,
                        "enthalpy.jacobi",
                        &[
                            (0, params),
                            (3, &fluid.pos.main),
                            (4, &fluid.rho),
                            (5, &lists.nbrs),
                            (6, &lists.nbr_count),
                            (8, &boundary.pos),
                            (9, &wall_iterates[a]),
                            (10, &coeff),
                            (11, &iterates[a]),
                            (12, &iterates[b]),
                            (13, &residual[slot]),
                            (14, &lists.nbrs),
                        ],
                    )
                })
            });
            let conduction_bg = [0, 1].map(|k| conduction_with(&iterates[k], &wall_iterates[k]));
            Implicit {
                setup: (setup, setup_bg),
                jacobi,
                jacobi_bg,
                conduction_bg,
                iterates,
                wall_iterates,
                residual,
                first_chunk: std::cell::Cell::new(settings.check_every),
                tolerance: settings.tolerance,
                max_iterations: settings.max_iterations,
                check_every: settings.check_every,
                _keep: vec![coeff],
            }
        });
        let temperature = shaders::pipeline(ctx, "enthalpy_temperature", "temperature");
        let temperature_bg = buffers::bind(
            ctx,
            &temperature,
            "enthalpy.temperature",
            &[
                (0, params),
                (2, &table_buf),
                (3, &t.enthalpy.main),
                (4, &t.tag.main),
                (5, &t.state.main),
                (6, &partials),
            ],
        );
        let reduce = shaders::pipeline(ctx, "enthalpy_temperature", "reduce");
        let walls = (wall.conducting > 0).then(|| {
            // the bindings of every wall pass but the temperature pass, and (6) the fluid's and
            // (9) the walls' temperatures
            let common = [
                (0, params),
                (2, &table_buf),
                (3, &fluid.pos.main),
                (4, &fluid.rho),
                (5, &grid.cell_start),
                (7, &boundary.pos),
                (8, &boundary.cell_start),
            ];
            let conduction = shaders::pipeline(ctx, "enthalpy_wall", "conduction");
            let conduction_at = |temps: &wgpu::Buffer, btemps: &wgpu::Buffer| {
                let mut e = common.to_vec();
                e.extend([(6, temps), (9, btemps), (10, &wall.enthalpy)]);
                buffers::bind(ctx, &conduction, "enthalpy.wall_conduction", &e)
            };
            let conduction_bg = conduction_at(&t.state.main, &wall.state);
            let temperature = shaders::pipeline(ctx, "enthalpy_wall", "temperature");
            let wall_groups = groups(n_boundary);
            let wall_partials =
                buffers::storage_zeroed(ctx, "enthalpy.wall_partials", wall_groups as u64 * 32);
            let wall_count = buffers::uniform(
                ctx,
                "enthalpy.wall_count",
                &ThermalCount {
                    groups: wall_groups,
                    pad: [0; 3],
                },
            );
            let wall_totals = buffers::storage_zeroed(ctx, "enthalpy.wall_totals", 32);
            let temperature_bg = buffers::bind(
                ctx,
                &temperature,
                "enthalpy.wall_temperature",
                &[
                    (0, params),
                    (2, &table_buf),
                    (7, &boundary.pos),
                    (10, &wall.enthalpy),
                    (11, &wall.state),
                    (14, &wall_partials),
                ],
            );
            let reduce_bg = buffers::bind(
                ctx,
                &reduce,
                "enthalpy.wall_reduce",
                &[(1, &wall_count), (6, &wall_partials), (7, &wall_totals)],
            );
            let implicit = implicit.as_ref().map(|im| {
                let bcoeff =
                    buffers::storage_zeroed(ctx, "enthalpy.wall_coeff", n_boundary as u64 * 8);
                let setup_p = shaders::pipeline(ctx, "enthalpy_wall", "setup");
                let mut e = common.to_vec();
                e.extend([
                    (6, &t.state.main),
                    (9, &wall.state),
                    (10, &wall.enthalpy),
                    (12, &bcoeff),
                ]);
                let setup_bg = buffers::bind(ctx, &setup_p, "enthalpy.wall_setup", &e);
                let jacobi = shaders::pipeline(ctx, "enthalpy_wall", "jacobi");
                let jacobi_bg = [(0, 1), (1, 0)].map(|(a, b)| {
                    [0, 1].map(|slot| {
                        let mut e = common.to_vec();
                        e.extend([
                            (6, &im.iterates[a]),
                            (9, &im.wall_iterates[a]),
                            (11, &im.wall_iterates[b]),
                            (12, &bcoeff),
                            (13, &im.residual[slot]),
                        ]);
                        buffers::bind(ctx, &jacobi, "enthalpy.wall_jacobi", &e)
                    })
                });
                let final_bg = [0, 1].map(|k| conduction_at(&im.iterates[k], &im.wall_iterates[k]));
                WallsImplicit {
                    setup: (setup_p, setup_bg),
                    jacobi,
                    jacobi_bg,
                    final_bg,
                    _coeff: bcoeff,
                }
            });
            Walls {
                n: n_boundary,
                conduction,
                conduction_bg,
                temperature: (temperature, temperature_bg),
                reduce_bg,
                totals: wall_totals,
                implicit,
                _keep: [wall_partials, wall_count],
            }
        });
        let reduce_bg = buffers::bind(
            ctx,
            &reduce,
            "enthalpy.reduce",
            &[(1, &count), (6, &partials), (7, &totals)],
        );
        Enthalpy {
            n: fluid.n,
            mass,
            conduction: (conduction, conduction_bg),
            temperature: (temperature, temperature_bg),
            reduce: (reduce, reduce_bg),
            totals,
            implicit,
            sources,
            walls,
            state: t.state.main.clone(),
            wall_state: wall.state.clone(),
            table: table_buf,
            viscosity_rows,
            _keep: vec![count, partials],
        }
    }

    /// The heat step up to the new enthalpy: conduction (explicit), or the implicit solve then
    /// conduction. Returns the encoder to go on with, and (iterations, last change in K).
    pub fn encode_step(
        &self,
        ctx: &GpuContext,
        mut enc: wgpu::CommandEncoder,
        timer: &mut StageTimer,
        readback: &mut buffers::Readback,
    ) -> Result<(wgpu::CommandEncoder, u32, f64), crate::error::GpuError> {
        if let Some(s) = &self.sources {
            let mut pass = timer.pass(&mut enc, "enthalpy.sources");
            pass.set_pipeline(&s.pipeline);
            pass.set_bind_group(0, &s.bind_group, &[]);
            pass.dispatch_workgroups(groups(self.n), 1, 1);
        }
        let Some(im) = &self.implicit else {
            let walls = self.walls.as_ref().map(|w| &w.conduction_bg);
            self.encode_conduction(&mut enc, timer, &self.conduction.1, walls);
            return Ok((enc, 0, 0.0));
        };
        enc.copy_buffer_to_buffer(&self.state, 0, &im.iterates[0], 0, self.n as u64 * 16);
        let walls = self
            .walls
            .as_ref()
            .and_then(|w| w.implicit.as_ref().map(|i| (w.n, i)));
        if let Some((n, _)) = walls {
            let bytes = n as u64 * 16;
            enc.copy_buffer_to_buffer(&self.wall_state, 0, &im.wall_iterates[0], 0, bytes);
        }
        {
            let mut pass = timer.pass(&mut enc, "enthalpy.implicit_setup");
            pass.set_pipeline(&im.setup.0);
            pass.set_bind_group(0, &im.setup.1, &[]);
            pass.dispatch_workgroups(groups(self.n), 1, 1);
            if let Some((n, w)) = walls {
                pass.set_pipeline(&w.setup.0);
                pass.set_bind_group(0, &w.setup.1, &[]);
                pass.dispatch_workgroups(groups(n), 1, 1);
            }
        }
        let mut done = 0u32;
        let mut chunk = im.first_chunk.get();
        let mut residual;
        loop {
            let chunk_now = chunk.clamp(1, im.max_iterations - done);
            // the sweeps in one timed pass, but the last two each record their largest change
            // (residual 0 and 1) for the convergence check and the contraction estimate
            let bulk = chunk_now.saturating_sub(2);
            let mut pass_of = |enc: &mut wgpu::CommandEncoder, sweeps: u32, slot: usize| {
                let mut pass = timer.pass(enc, "enthalpy.jacobi");
                for _ in 0..sweeps {
                    let parity = (done % 2) as usize;
                    pass.set_pipeline(&im.jacobi);
                    pass.set_bind_group(0, &im.jacobi_bg[parity][slot], &[]);
                    pass.dispatch_workgroups(groups(self.n), 1, 1);
                    if let Some((n, w)) = walls {
                        pass.set_pipeline(&w.jacobi);
                        pass.set_bind_group(0, &w.jacobi_bg[parity][slot], &[]);
                        pass.dispatch_workgroups(groups(n), 1, 1);
                    }
                    done += 1;
                }
            };
            if bulk > 0 {
                pass_of(&mut enc, bulk, 0);
            }
            enc.clear_buffer(&im.residual[0], 0, None);
            if chunk_now >= 2 {
                pass_of(&mut enc, 1, 0);
            }
            enc.clear_buffer(&im.residual[1], 0, None);
            pass_of(&mut enc, 1, 1);
            let bytes = readback.read(ctx, enc, &[(&im.residual[0], 4), (&im.residual[1], 4)])?;
            let change = |k: usize| {
                f32::from_bits(bytemuck::pod_read_unaligned::<u32>(&bytes[k][..4])) as f64
            };
            let (before, last) = (change(0), change(1));
            residual = last;
            enc = ctx.device.create_command_encoder(&Default::default());
            // Jacobi contracts about geometrically: the change falls by q per sweep
            let q = if chunk_now >= 2 && before > 0.0 && last < before {
                Some(last / before)
            } else {
                None
            };
            if residual <= im.tolerance || done >= im.max_iterations {
                // the sweep at which the change passed the tolerance, for the next step; if
                // the second-to-last was already within it, fewer would have done
                let needed = match q {
                    Some(q) if residual > 0.0 => {
                        done as f64 + (im.tolerance / residual).ln() / q.ln()
                    }
                    _ if before <= im.tolerance => (chunk_now / 2) as f64,
                    _ => done as f64,
                };
                im.first_chunk
                    .set((needed.ceil() as u32).clamp(2, im.check_every.max(2)));
                break;
            }
            // the sweeps still to go, as estimated, at most check_every
            chunk = match q {
                Some(q) => ((im.tolerance / residual).ln() / q.ln()).ceil().max(1.0) as u32,
                None => im.check_every,
            }
            .min(im.check_every);
        }
        // after an odd count the last iterate is in buffer 1
        let last = (done % 2) as usize;
        let walls = walls.map(|(_, w)| &w.final_bg[last]);
        self.encode_conduction(&mut enc, timer, &im.conduction_bg[last], walls);
        Ok((enc, done, residual))
    }

    /// h += dt / rho div(lambda grad T), with the temperatures bound in `bg`, and the same for
    /// the conducting walls (`walls`) with the opposite flux.
    fn encode_conduction(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        timer: &mut StageTimer,
        bg: &wgpu::BindGroup,
        walls: Option<&wgpu::BindGroup>,
    ) {
        let mut pass = timer.pass(encoder, "enthalpy.conduction");
        pass.set_pipeline(&self.conduction.0);
        pass.set_bind_group(0, bg, &[]);
        pass.dispatch_workgroups(groups(self.n), 1, 1);
        if let (Some(w), Some(bg)) = (&self.walls, walls) {
            pass.set_pipeline(&w.conduction);
            pass.set_bind_group(0, bg, &[]);
            pass.dispatch_workgroups(groups(w.n), 1, 1);
        }
    }

    /// T, lambda, liquid fraction from h, and the reduced statistics in `totals`.
    pub fn encode_temperature(&self, encoder: &mut wgpu::CommandEncoder, timer: &mut StageTimer) {
        let mut pass = timer.pass(encoder, "enthalpy.temperature");
        pass.set_pipeline(&self.temperature.0);
        pass.set_bind_group(0, &self.temperature.1, &[]);
        pass.dispatch_workgroups(groups(self.n), 1, 1);
        pass.set_pipeline(&self.reduce.0);
        pass.set_bind_group(0, &self.reduce.1, &[]);
        pass.dispatch_workgroups(1, 1, 1);
        if let Some(w) = &self.walls {
            pass.set_pipeline(&w.temperature.0);
            pass.set_bind_group(0, &w.temperature.1, &[]);
            pass.dispatch_workgroups(groups(w.n), 1, 1);
            pass.set_pipeline(&self.reduce.0);
            pass.set_bind_group(0, &w.reduce_bg, &[]);
            pass.dispatch_workgroups(1, 1, 1);
        }
    }

    /// Sets the sources' time for the coming step (s): they move.
    pub fn set_time(&mut self, ctx: &GpuContext, time: f64) {
        if let Some(s) = &mut self.sources {
            s.params.time = time as f32;
            ctx.queue
                .write_buffer(&s.uniform, 0, bytemuck::bytes_of(&s.params));
        }
    }

    /// Per particle (power taken in W or W/m, 1 on the free surface) of the last step, in slot
    /// order; None without sources and losses.
    pub fn power(&self) -> Option<&wgpu::Buffer> {
        self.sources.as_ref().map(|s| &s.power)
    }

    /// The conducting walls' reduced statistics (32 bytes), None without conducting walls.
    pub fn wall_totals(&self) -> Option<&wgpu::Buffer> {
        self.walls.as_ref().map(|w| &w.totals)
    }

    /// The statistics from the 32 bytes of `totals` (and of `wall_totals`, with walls).
    pub fn stats(&self, bytes: &[u8], walls: Option<&[u8]>) -> ThermalStats {
        let v: [f32; 8] = bytemuck::pod_read_unaligned(&bytes[..32]);
        let n = self.n.max(1) as f64;
        ThermalStats {
            t_min: v[0] as f64,
            t_max: v[1] as f64,
            t_mean: v[2] as f64 / n,
            enthalpy: v[3] as f64 * self.mass,
            liquid_fraction: v[4] as f64 / n,
            iterations: 0,
            residual: 0.0,
            walls: walls.map(|b| {
                let v: [f32; 8] = bytemuck::pod_read_unaligned(&b[..32]);
                WallStats {
                    t_min: v[0] as f64,
                    t_max: v[1] as f64,
                    enthalpy: v[3] as f64,
                }
            }),
        }
    }
}
