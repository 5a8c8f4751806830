//! The implicit heat solve: backward Euler in temperature by Jacobi iterations on the solver
//! driver (enthalpy_implicit.wgsl, and enthalpy_wall.wgsl for conducting walls), from iterate 0
//! into 1 and back. The host decides convergence from the largest change of a chunk's last two
//! sweeps (sim::linear::Contraction); then the conduction passes apply the conservative flux
//! with the final temperatures.

use super::enthalpy::{
    conduction_bind, EnthalpyStage, ENTHALPY, NAME, TABLE, THERMAL, WALL_ENTHALPY, WALL_THERMAL,
};
use super::walls::Walls;
use crate::error::GpuError;
use crate::gpu::{buffers, groups, shaders, GpuContext};
use crate::scene::{Heat, Setup};
use crate::sim::encoding::Encoding;
use crate::sim::fields::{Field, Fields, Per};
use crate::sim::linear::{self, Contraction, Iterations, SolverControl};
use crate::sim::{boundary, grid, state};

/// The fluid's iterates: (T, lambda, liquid fraction, tag) per particle.
const ITERATES: [&str; 2] = ["heat.iterate0", "heat.iterate1"];
/// Per particle: (constant part of the numerator, diagonal).
const COEFF: &str = "heat.coeff";
/// The conducting walls' iterates and coefficients.
const WALL_ITERATES: [&str; 2] = ["heat.wall_iterate0", "heat.wall_iterate1"];
const WALL_COEFF: &str = "heat.wall_coeff";
/// The solve's control block (shaders/shared/linear_change.wgsl).
const CONTROL: &str = "heat.control";

/// The sweeps of one solve.
struct Sweeps {
    jacobi: wgpu::ComputePipeline,
    /// From iterate 0 into 1 and from 1 into 0 ([parity]), recording the largest change into
    /// the control block's entry [slot] (0: the last sweep, 1: the one before).
    jacobi_bg: [[wgpu::BindGroup; 2]; 2],
    walls: Option<WallSweeps>,
    control: wgpu::Buffer,
    max_iterations: u32,
    n: u32,
    _sweep: [wgpu::Buffer; 2],
}

/// The conducting walls' part of the solve.
struct WallSweeps {
    setup: (wgpu::ComputePipeline, wgpu::BindGroup),
    jacobi: wgpu::ComputePipeline,
    jacobi_bg: [[wgpu::BindGroup; 2]; 2],
    /// Conduction with the temperatures of iterate 0 or 1.
    final_bg: [wgpu::BindGroup; 2],
    n: u32,
}

pub struct Implicit {
    setup: (wgpu::ComputePipeline, wgpu::BindGroup),
    sweeps: Sweeps,
    stop: Contraction,
    /// Conduction with the temperatures of iterate 0 or 1.
    conduction_bg: [wgpu::BindGroup; 2],
    iterates: [wgpu::Buffer; 2],
    thermal: wgpu::Buffer,
    /// The walls' state and their iterate 0 (the fixed state twice without conducting walls).
    wall_copy: (wgpu::Buffer, wgpu::Buffer),
}

impl Implicit {
    pub fn fields(setup: &Setup, conducting: bool) -> Vec<Field> {
        let n = setup.fluid_positions.len() as u64;
        let nb = setup.boundary_positions.len() as u64;
        let mut out = vec![
            Field::new(NAME, ITERATES[0], Per::Fluid, n, 16),
            Field::new(NAME, ITERATES[1], Per::Fluid, n, 16),
            Field::new(NAME, COEFF, Per::Fluid, n, 8),
            Field::new(NAME, CONTROL, Per::Other, 1, 16),
        ];
        if conducting {
            out.extend([
                Field::new(NAME, WALL_ITERATES[0], Per::Boundary, nb, 16),
                Field::new(NAME, WALL_ITERATES[1], Per::Boundary, nb, 16),
                Field::new(NAME, WALL_COEFF, Per::Boundary, nb, 8),
            ]);
        }
        out
    }

    pub fn new(
        ctx: &GpuContext,
        params: &wgpu::Buffer,
        fields: &Fields,
        conduction: &wgpu::ComputePipeline,
        walls: Option<&Walls>,
        heat: &Heat,
    ) -> Implicit {
        let f = |name: &str| fields.buffer(name);
        let iterates = ITERATES.map(|k| f(k).clone());
        // without conducting walls the fluid's iterations read the fixed wall state
        let wall_iterates = match walls {
            Some(_) => WALL_ITERATES.map(|k| f(k).clone()),
            None => [f(WALL_THERMAL).clone(), f(WALL_THERMAL).clone()],
        };
        let sweep = [0u32, 1]
            .map(|slot| buffers::uniform(ctx, &format!("enthalpy.sweep{slot}"), &[slot, 0, 0, 0]));
        let control = f(CONTROL);
        let setup_p = shaders::pipeline(ctx, "enthalpy_implicit", "setup");
        let setup_bg = buffers::bind(
            ctx,
            &setup_p,
            "enthalpy.implicit_setup",
            &[
                (0, params),
                (2, f(TABLE)),
                (3, f(state::POS)),
                (4, f(state::RHO)),
                (5, f(grid::NBRS)),
                (6, f(grid::NBR_COUNT)),
                (7, f(ENTHALPY)),
                (8, f(boundary::akinci2012::POS)),
                (9, f(WALL_THERMAL)),
                (10, f(COEFF)),
                (11, &iterates[0]),
                (14, f(grid::NBRS)),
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
                        (3, f(state::POS)),
                        (4, f(state::RHO)),
                        (5, f(grid::NBRS)),
                        (6, f(grid::NBR_COUNT)),
                        (8, f(boundary::akinci2012::POS)),
                        (9, &wall_iterates[a]),
                        (10, f(COEFF)),
                        (11, &iterates[a]),
                        (12, &iterates[b]),
                        (13, control),
                        (14, f(grid::NBRS)),
                        (15, &sweep[slot]),
                    ],
                )
            })
        });
        let conduction_bg = [0, 1].map(|k| {
            conduction_bind(
                ctx,
                conduction,
                params,
                fields,
                &iterates[k],
                &wall_iterates[k],
            )
        });
        let wall_sweeps = walls.map(|w| {
            let setup_p = shaders::pipeline(ctx, "enthalpy_wall", "setup");
            let setup_bg = w.bind(
                ctx,
                &setup_p,
                "enthalpy.wall_setup",
                &[
                    (6, f(THERMAL)),
                    (9, f(WALL_THERMAL)),
                    (10, f(WALL_ENTHALPY)),
                    (12, f(WALL_COEFF)),
                ],
            );
            let jacobi = shaders::pipeline(ctx, "enthalpy_wall", "jacobi");
            let jacobi_bg = [(0, 1), (1, 0)].map(|(a, b)| {
                [0, 1].map(|slot| {
                    w.bind(
                        ctx,
                        &jacobi,
                        "enthalpy.wall_jacobi",
                        &[
                            (6, &iterates[a]),
                            (9, &wall_iterates[a]),
                            (11, &wall_iterates[b]),
                            (12, f(WALL_COEFF)),
                            (13, control),
                            (15, &sweep[slot]),
                        ],
                    )
                })
            });
            let final_bg =
                [0, 1].map(|k| w.conduction_at(ctx, &iterates[k], &wall_iterates[k], fields));
            WallSweeps {
                setup: (setup_p, setup_bg),
                jacobi,
                jacobi_bg,
                final_bg,
                n: w.n(),
            }
        });
        Implicit {
            setup: (setup_p, setup_bg),
            sweeps: Sweeps {
                jacobi,
                jacobi_bg,
                walls: wall_sweeps,
                control: control.clone(),
                max_iterations: heat.max_iterations,
                n: fields.field(state::POS).entries as u32,
                _sweep: sweep,
            },
            stop: Contraction::new(heat.tolerance, heat.check_every),
            conduction_bg,
            thermal: f(THERMAL).clone(),
            iterates: iterates.clone(),
            wall_copy: (f(WALL_THERMAL).clone(), wall_iterates[0].clone()),
        }
    }

    /// The solve from the start-of-step temperatures, then conduction with its final ones.
    /// Returns the sweeps it took.
    pub fn encode(
        &mut self,
        e: &mut Encoding,
        conduction: &wgpu::ComputePipeline,
        walls: Option<&Walls>,
        n: u32,
    ) -> Result<u32, GpuError> {
        e.encoder()
            .copy_buffer_to_buffer(&self.thermal, 0, &self.iterates[0], 0, n as u64 * 16);
        if let Some(w) = &self.sweeps.walls {
            let (state, iterate) = &self.wall_copy;
            e.encoder()
                .copy_buffer_to_buffer(state, 0, iterate, 0, w.n as u64 * 16);
        }
        {
            let mut pass = e.pass("enthalpy.implicit_setup");
            pass.set_pipeline(&self.setup.0);
            pass.set_bind_group(0, &self.setup.1, &[]);
            pass.dispatch_workgroups(groups(n), 1, 1);
            if let Some(w) = &self.sweeps.walls {
                pass.set_pipeline(&w.setup.0);
                pass.set_bind_group(0, &w.setup.1, &[]);
                pass.dispatch_workgroups(groups(w.n), 1, 1);
            }
        }
        let solved = linear::solve(e, &self.sweeps, &mut self.stop)?;
        // after an odd count the last iterate is in buffer 1
        let last = (solved.recorded % 2) as usize;
        let wall_bg = self.sweeps.walls.as_ref().map(|w| &w.final_bg[last]);
        EnthalpyStage::encode_conduction(
            e,
            conduction,
            &self.conduction_bg[last],
            n,
            walls.zip(wall_bg),
        );
        Ok(solved.recorded)
    }

    /// The stopping rule's memory (for checkpoints).
    pub fn save(&self) -> serde_json::Value {
        serde_json::to_value(self.stop).expect("the rule serialises")
    }

    pub fn restore(&mut self, state: &serde_json::Value) -> Result<(), String> {
        self.stop = serde_json::from_value(state.clone()).map_err(|e| e.to_string())?;
        Ok(())
    }
}

impl Sweeps {
    /// `count` sweeps from iterate parity `done`, recording into control entry `slot`.
    fn record(&self, e: &mut Encoding, done: &mut u32, count: u32, slot: usize) {
        let mut pass = e.pass("enthalpy.jacobi");
        for _ in 0..count {
            let parity = (*done % 2) as usize;
            pass.set_pipeline(&self.jacobi);
            pass.set_bind_group(0, &self.jacobi_bg[parity][slot], &[]);
            pass.dispatch_workgroups(groups(self.n), 1, 1);
            if let Some(w) = &self.walls {
                pass.set_pipeline(&w.jacobi);
                pass.set_bind_group(0, &w.jacobi_bg[parity][slot], &[]);
                pass.dispatch_workgroups(groups(w.n), 1, 1);
            }
            *done += 1;
        }
    }
}

impl Iterations for Sweeps {
    /// The sweeps in one timed pass, but the last two each record their largest change (the
    /// control block's `previous` and `residual`) for the stopping rule.
    fn encode(&self, e: &mut Encoding, done: u32, count: u32) {
        let mut done = done;
        let bulk = count.saturating_sub(2);
        if bulk > 0 {
            self.record(e, &mut done, bulk, 1);
        }
        let size = std::mem::size_of::<f32>() as u64;
        let previous = std::mem::offset_of!(SolverControl, previous) as u64;
        let residual = std::mem::offset_of!(SolverControl, residual) as u64;
        e.encoder()
            .clear_buffer(&self.control, previous, Some(size));
        if count >= 2 {
            self.record(e, &mut done, 1, 1);
        }
        e.encoder()
            .clear_buffer(&self.control, residual, Some(size));
        self.record(e, &mut done, 1, 0);
    }

    fn control(&self) -> &wgpu::Buffer {
        &self.control
    }

    fn max_iterations(&self) -> u32 {
        self.max_iterations
    }
}
