//! The pressure force of the fluid on each boundary body a force probe reads: the reaction of
//! the Akinci 2012 boundary term of the pressure acceleration (shader akinci2012_force.wgsl).
//! After both solvers one pass writes every fluid particle's share per body and a second sums
//! the shares; the host reads the sums with the step's statistics and keeps their time mean
//! since the last output (`ForceMean`, in checkpoints). CPU reference: src/cpu/akinci2012.rs
//! `boundary_force`.

use crate::error::{GpuError, SceneError};
use crate::gpu::buffers::{self, Part, Readout};
use crate::gpu::{shaders, GpuContext};
use crate::scene::Setup;
use crate::sim::encoding::Encoding;
use crate::sim::fields::{Field, Fields, Per};
use crate::sim::readout::FrameData;
use crate::sim::schedule::{Build, Method, Registration, Slot, Stage};
use crate::sim::stats::StepReport;
use crate::sim::{grid, pressure::dfsph, state};

pub const REGISTRATION: Registration = Registration {
    category: None,
    plan,
};

const NAME: &str = "akinci2012.force";
/// Per boundary particle: the slot of its body (u32::MAX: no probe reads it).
pub const SLOT: &str = "force.slot";
/// Per fluid particle (slot order) and body: its share of the force, xyz (N or N/m).
pub const REACTION: &str = "force.reaction";
/// Per body: the force of the step, xyz (N or N/m).
pub const TOTAL: &str = "force.total";

fn plan(setup: &Setup) -> Result<Option<Box<dyn Method>>, SceneError> {
    let bodies = setup.force_bodies.len() as u32;
    Ok((bodies > 0).then(|| Box::new(Akinci2012Force { bodies }) as Box<dyn Method>))
}

/// Force probes on `bodies` boundary bodies.
#[derive(Debug)]
pub struct Akinci2012Force {
    bodies: u32,
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct ForceParams {
    slots: u32,
    _pad: [u32; 3],
}

impl Method for Akinci2012Force {
    fn name(&self) -> &'static str {
        NAME
    }

    fn slots(&self) -> &'static [Slot] {
        &[Slot::AfterSolve]
    }

    fn describe(&self) -> String {
        format!(
            "the fluid's pressure force on {} boundary bod{} (force probes)",
            self.bodies,
            if self.bodies == 1 { "y" } else { "ies" }
        )
    }

    fn fields(&self, setup: &Setup) -> Vec<Field> {
        let n = setup.fluid_positions.len() as u64;
        let b = self.bodies as u64;
        vec![
            Field::new(
                NAME,
                SLOT,
                Per::Boundary,
                setup.boundary_positions.len() as u64,
                4,
            )
            .sorted(),
            Field::new(NAME, REACTION, Per::Other, n * b, 16),
            Field::new(NAME, TOTAL, Per::Other, b, 16),
        ]
    }

    fn shaders(&self) -> &'static [&'static str] {
        &["akinci2012_force"]
    }

    fn init(&self, ctx: &GpuContext, setup: &Setup, fields: &Fields) {
        ctx.queue.write_buffer(
            fields.buffer(SLOT),
            0,
            bytemuck::cast_slice(&setup.boundary_force_slot),
        );
    }

    fn build(&self, b: &mut Build) -> Box<dyn Stage> {
        let ctx = b.ctx;
        let f = |name: &str| b.fields.buffer(name);
        let uniform = buffers::uniform(
            ctx,
            "akinci2012_force.params",
            &ForceParams {
                slots: self.bodies,
                _pad: [0; 3],
            },
        );
        let share_p = shaders::pipeline(ctx, "akinci2012_force", "main");
        let share_bg = buffers::bind(
            ctx,
            &share_p,
            "akinci2012_force",
            &[
                (0, b.params),
                (1, &uniform),
                (2, f(state::POS)),
                (3, f(dfsph::KAPPA)),
                (4, f(dfsph::KAPPA_V)),
                (5, f(crate::sim::boundary::akinci2012::POS)),
                (6, f(SLOT)),
                (7, f(grid::NBRS)),
                (8, f(grid::NBR_COUNT)),
                (9, f(REACTION)),
            ],
        );
        let sum_p = shaders::pipeline(ctx, "akinci2012_force", "sum");
        let sum_bg = buffers::bind(
            ctx,
            &sum_p,
            "akinci2012_force.sum",
            &[
                (0, b.params),
                (1, &uniform),
                (9, f(REACTION)),
                (10, f(TOTAL)),
            ],
        );
        Box::new(ForceStage {
            share: (share_p, share_bg),
            sum: (sum_p, sum_bg),
            total: b.readback.add(f(TOTAL), self.bodies as usize),
            mean: ForceMean::default(),
            n: b.fields.field(state::POS).entries as u32,
            _uniform: uniform,
        })
    }
}

pub struct ForceStage {
    share: (wgpu::ComputePipeline, wgpu::BindGroup),
    sum: (wgpu::ComputePipeline, wgpu::BindGroup),
    total: Part<[f32; 4]>,
    /// The time mean since the last output.
    pub mean: ForceMean,
    n: u32,
    _uniform: wgpu::Buffer,
}

impl Stage for ForceStage {
    /// The force of this step on each body into `force.total`, with the positions, lists and
    /// kappa of the solvers.
    fn encode(&mut self, _slot: Slot, e: &mut Encoding) -> Result<(), GpuError> {
        let mut pass = e.pass("akinci2012.force");
        pass.set_pipeline(&self.share.0);
        pass.set_bind_group(0, &self.share.1, &[]);
        pass.dispatch_workgroups(crate::gpu::groups(self.n), 1, 1);
        pass.set_pipeline(&self.sum.0);
        pass.set_bind_group(0, &self.sum.1, &[]);
        pass.dispatch_workgroups(1, 1, 1);
        Ok(())
    }

    fn finish(&mut self, read: &Readout, report: &mut StepReport) -> Result<(), String> {
        self.mean.add(report.dt, &read.get(self.total));
        Ok(())
    }

    fn frame(&self, frame: &mut FrameData) {
        frame.boundary_force = self.mean.mean();
    }

    fn output(&mut self) {
        self.mean = ForceMean::default();
    }

    fn save(&self) -> serde_json::Value {
        serde_json::to_value(&self.mean).expect("the mean serialises")
    }

    fn restore(&mut self, state: &serde_json::Value) -> Result<(), String> {
        self.mean = serde_json::from_value(state.clone()).map_err(|e| e.to_string())?;
        Ok(())
    }
}

/// The time mean of the force on each force-probe body since the last output, kept on the host
/// from each step's sum (and in checkpoints, so that a resumed run writes the same probes).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ForceMean {
    /// sum over the steps of dt F per body (N s, or N s/m in 2D).
    pub impulse: Vec<[f64; 3]>,
    /// sum of the steps' dt (s).
    pub time: f64,
}

impl ForceMean {
    /// Adds one step's forces (xyzw per body, as `force.total` holds them).
    pub fn add(&mut self, dt: f64, force: &[[f32; 4]]) {
        self.impulse.resize(force.len(), [0.0; 3]);
        for (acc, f) in self.impulse.iter_mut().zip(force) {
            for a in 0..3 {
                acc[a] += dt * f[a] as f64;
            }
        }
        self.time += dt;
    }

    /// The mean force per body (N or N/m); empty before the first step.
    pub fn mean(&self) -> Vec<[f64; 3]> {
        if self.time <= 0.0 {
            return Vec::new();
        }
        self.impulse
            .iter()
            .map(|i| i.map(|c| c / self.time))
            .collect()
    }
}
