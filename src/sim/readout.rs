//! What leaves the GPU besides the per-step statistics: frames for output (the views of
//! sim::fields, in particle id order) and the persistent state for checkpoints (the fields
//! marked `checkpoint`, with the stages' host state).

use super::schedule::Slot;
use super::state;
use super::step::Simulation;
use crate::error::GpuError;
use crate::gpu::buffers::cast_vec;
use crate::gpu::timing::StageTimer;

/// One output quantity of every particle, in id order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Column {
    pub name: String,
    /// Values per particle (3 for a vector).
    pub components: usize,
    pub data: Vec<f32>,
}

/// Particle fields read back for output, in id order.
#[derive(Clone, Debug, Default)]
pub struct FrameData {
    pub time: f64,
    pub ids: Vec<u32>,
    pub pos: Vec<[f32; 3]>,
    /// The views (velocity, density, pressure, and those of the scene's stages), in order.
    pub columns: Vec<Column>,
    /// With force probes: the fluid's pressure force on each body of Setup::force_bodies
    /// (N, or N/m in 2D), the time mean over the steps since the last output; empty before
    /// the first step and for the state at a step's start.
    pub boundary_force: Vec<[f64; 3]>,
}

/// What a scalar is taken from a column: its value, a vector's component, or its length.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reduce {
    Value,
    Component(usize),
    Magnitude,
}

impl Column {
    /// One value per particle.
    pub fn scalar(name: &str, data: Vec<f32>) -> Column {
        Column {
            name: name.to_string(),
            components: 1,
            data,
        }
    }
}

impl FrameData {
    pub fn column(&self, name: &str) -> Option<&Column> {
        self.columns.iter().find(|c| c.name == name)
    }

    /// The values of a column (empty when the frame has none of that name).
    pub fn values(&self, name: &str) -> &[f32] {
        self.column(name).map_or(&[], |c| &c.data)
    }

    /// The values of a column to change (a frame made by hand).
    pub fn values_mut(&mut self, name: &str) -> &mut Vec<f32> {
        &mut self
            .columns
            .iter_mut()
            .find(|c| c.name == name)
            .unwrap_or_else(|| panic!("the frame has no column `{name}`"))
            .data
    }

    /// One scalar per particle from a column; None when the frame has no such column.
    pub fn scalars(&self, name: &str, reduce: Reduce) -> Option<Vec<f32>> {
        let c = self.column(name)?;
        let k = c.components;
        Some(match reduce {
            Reduce::Value => c.data.clone(),
            Reduce::Component(i) => c.data.chunks_exact(k).map(|v| v[i]).collect(),
            Reduce::Magnitude => c
                .data
                .chunks_exact(k)
                .map(|v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
                .collect(),
        })
    }
}

/// A checkpointed array: its field's name, entries and stride, and its bytes.
#[derive(Clone, Debug, PartialEq)]
pub struct SavedArray {
    pub name: String,
    pub entries: u64,
    pub stride: u64,
    pub data: Vec<u8>,
}

/// The persistent state, for a checkpoint (current slot order).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SavedState {
    pub arrays: Vec<SavedArray>,
    /// Each stage's host state, by method name.
    pub stages: std::collections::BTreeMap<String, serde_json::Value>,
}

/// Where a run stands in time, for a checkpoint.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Clock {
    /// Completed steps.
    pub step: u64,
    /// Simulated time (s).
    pub time: f64,
    /// The next step and the last (s).
    pub dt: f64,
    pub dt_prev: f64,
}

impl Simulation<'_> {
    /// Where the run stands.
    pub fn clock(&self) -> Clock {
        Clock {
            step: self.step,
            time: self.time,
            dt: self.dt,
            dt_prev: self.dt_prev,
        }
    }

    /// Reads the views of the current state, or with `last_good` of the state at the start of
    /// the last step (the sorted fields' scratch copies), in particle id order.
    pub fn read_frame(&mut self, last_good: bool) -> Result<FrameData, GpuError> {
        let pick = |sim: &Simulation, name: &str| -> wgpu::Buffer {
            let f = sim.fields.field(name);
            if last_good && f.sorted {
                sim.fields.scratch(name).clone()
            } else {
                sim.fields.buffer(name).clone()
            }
        };
        let mut names: Vec<&'static str> = vec![state::IDS, state::POS];
        for v in &self.views {
            for r in v.reads() {
                if !names.contains(&r) {
                    names.push(r);
                }
            }
        }
        let buffers: Vec<(wgpu::Buffer, u64)> = names
            .iter()
            .map(|n| (pick(self, n), self.fields.field(n).bytes()))
            .collect();
        let parts: Vec<(&wgpu::Buffer, u64)> = buffers.iter().map(|(b, s)| (b, *s)).collect();
        let bytes = self.read_parts(&parts)?;
        let words: Vec<Vec<f32>> = bytes.iter().map(|b| cast_vec(b)).collect();
        let ids: Vec<u32> = cast_vec(&bytes[0]);
        let n = ids.len();
        let mut frame = FrameData {
            time: if last_good {
                self.step_start
            } else {
                self.time
            },
            ids: (0..n as u32).collect(),
            pos: vec![[0.0; 3]; n],
            ..Default::default()
        };
        let pos = &words[1];
        for (slot, &id) in ids.iter().enumerate() {
            let i = id as usize;
            if i >= n {
                return Err(GpuError::Readback(format!("particle id {id} out of range")));
            }
            frame.pos[i] = [pos[4 * slot], pos[4 * slot + 1], pos[4 * slot + 2]];
        }
        let mut value = Vec::new();
        for v in &self.views {
            let inputs: Vec<&[f32]> = v
                .reads()
                .iter()
                .map(|r| &words[names.iter().position(|n| n == r).expect("read")][..])
                .collect();
            let k = v.components();
            let mut data = vec![0.0; n * k];
            for (slot, &id) in ids.iter().enumerate() {
                value.clear();
                v.evaluate(&inputs, slot, &mut value);
                data[id as usize * k..(id as usize + 1) * k].copy_from_slice(&value);
            }
            frame.columns.push(Column {
                name: v.name.to_string(),
                components: k,
                data,
            });
        }
        // the stages' host values cover the steps up to now: none for the last step's start
        if !last_good {
            for (_, stage) in self.stages() {
                stage.frame(&mut frame);
            }
        }
        Ok(frame)
    }

    /// The persistent state, for a checkpoint.
    pub fn save_state(&mut self) -> Result<SavedState, GpuError> {
        let saved: Vec<(String, u64, u64, wgpu::Buffer)> = self
            .fields
            .iter()
            .filter(|(f, _, _)| f.checkpoint)
            .map(|(f, b, _)| (f.name.to_string(), f.entries, f.stride, b.clone()))
            .collect();
        let parts: Vec<(&wgpu::Buffer, u64)> =
            saved.iter().map(|(_, e, s, b)| (b, e * s)).collect();
        let bytes = self.read_parts(&parts)?;
        Ok(SavedState {
            arrays: saved
                .into_iter()
                .zip(bytes)
                .map(|((name, entries, stride, _), data)| SavedArray {
                    name,
                    entries,
                    stride,
                    data,
                })
                .collect(),
            stages: self
                .stages()
                .map(|(name, s)| (name.to_string(), s.save()))
                .filter(|(_, v)| !v.is_null())
                .collect(),
        })
    }

    /// Restores a checkpointed state (same layout: checked by the caller), then the state that
    /// follows from it (the `Initial` slot).
    pub fn restore_state(&mut self, s: &SavedState, clock: &Clock) -> Result<(), String> {
        for a in &s.arrays {
            self.ctx()
                .queue
                .write_buffer(self.fields.buffer(&a.name), 0, &a.data);
        }
        for (name, stage) in self.stages_mut() {
            if let Some(v) = s.stages.get(name) {
                stage.restore(v).map_err(|e| format!("{name}: {e}"))?;
            }
        }
        // what follows from the restored arrays (heat: T, lambda, f from h), untimed
        let untimed = StageTimer::disabled(self.ctx());
        let timer = std::mem::replace(&mut self.timer, untimed);
        let initial = self.submit(&[Slot::Initial]);
        self.timer = timer;
        initial.map_err(|e| e.to_string())?;
        self.step = clock.step;
        self.time = clock.time;
        self.step_start = clock.time;
        self.dt = clock.dt;
        self.dt_prev = clock.dt_prev;
        Ok(())
    }

    /// Tells the stages that an output time was written (means over the interval restart).
    pub fn output_written(&mut self) {
        for (_, stage) in self.stages_mut() {
            stage.output();
        }
    }
}
