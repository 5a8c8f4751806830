//! What a stage records its work into: the command encoder of the running submission, the
//! per-stage timer, and the step's start time (dt is in the SimParams uniform). An iterative solver submits part-way to read its
//! control block (`read`), which starts a new encoder; nothing else crosses to the host.

use crate::error::GpuError;
use crate::gpu::buffers::Readback;
use crate::gpu::{groups, timing::StageTimer, GpuContext};

pub struct Encoding<'a> {
    pub ctx: &'a GpuContext,
    encoder: Option<wgpu::CommandEncoder>,
    pub timer: &'a mut StageTimer,
    readback: &'a mut Readback,
    /// Simulated time at the start of the step (s).
    pub time: f64,
    /// The step's dt (s) once its solves are done (the slots after `DensitySolve`); 0 outside
    /// a step and before.
    pub dt: f64,
}

impl<'a> Encoding<'a> {
    pub fn new(
        ctx: &'a GpuContext,
        timer: &'a mut StageTimer,
        readback: &'a mut Readback,
        time: f64,
    ) -> Encoding<'a> {
        Encoding {
            ctx,
            encoder: Some(ctx.device.create_command_encoder(&Default::default())),
            timer,
            readback,
            time,
            dt: 0.0,
        }
    }

    /// The encoder being recorded.
    pub fn encoder(&mut self) -> &mut wgpu::CommandEncoder {
        self.encoder.as_mut().expect("an open encoder")
    }

    /// The encoder and the timer, for code that records both.
    pub fn parts(&mut self) -> (&mut wgpu::CommandEncoder, &mut StageTimer) {
        (self.encoder.as_mut().expect("an open encoder"), self.timer)
    }

    /// A compute pass timed under `label`.
    pub fn pass(&mut self, label: &'static str) -> wgpu::ComputePass<'_> {
        let encoder = self.encoder.as_mut().expect("an open encoder");
        self.timer.pass(encoder, label)
    }

    /// One pass of a single dispatch over `n` items.
    pub fn dispatch(
        &mut self,
        label: &'static str,
        pipeline: &wgpu::ComputePipeline,
        bind_group: &wgpu::BindGroup,
        n: u32,
    ) {
        let mut pass = self.pass(label);
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, bind_group, &[]);
        pass.dispatch_workgroups(groups(n), 1, 1);
    }

    /// Submits what is recorded with a copy of `parts` (bytes from each buffer's start),
    /// waits, and goes on in a new encoder.
    pub fn read(&mut self, parts: &[(&wgpu::Buffer, u64)]) -> Result<Vec<Vec<u8>>, GpuError> {
        let encoder = self.encoder.take().expect("an open encoder");
        let bytes = self.readback.read(self.ctx, encoder, parts);
        self.encoder = Some(self.ctx.device.create_command_encoder(&Default::default()));
        bytes
    }

    /// Submits what is recorded without waiting and goes on in a new encoder (so that a
    /// parameter written next applies only to what follows).
    pub fn flush(&mut self) {
        let encoder = self.encoder.take().expect("an open encoder");
        self.ctx.queue.submit([encoder.finish()]);
        self.encoder = Some(self.ctx.device.create_command_encoder(&Default::default()));
    }

    /// Submits what is recorded with the timer's queries and `parts`, waits and returns the
    /// bytes of `parts` (the end of a step).
    pub fn finish(mut self, parts: &[(&wgpu::Buffer, u64)]) -> Result<Vec<Vec<u8>>, GpuError> {
        let mut encoder = self.encoder.take().expect("an open encoder");
        let timed = self.timer.resolve(&mut encoder);
        let mut all: Vec<(&wgpu::Buffer, u64)> = parts.to_vec();
        if let Some(t) = timed {
            all.push(t);
        }
        let was_timed = timed.is_some();
        let mut bytes = self.readback.read(self.ctx, encoder, &all)?;
        if was_timed {
            let ticks = bytes.pop().expect("the timestamps");
            self.timer.collect(&ticks);
        }
        Ok(bytes)
    }

    /// Submits what is recorded without waiting (setup work).
    pub fn submit(mut self) {
        let encoder = self.encoder.take().expect("an open encoder");
        self.ctx.queue.submit([encoder.finish()]);
    }
}
