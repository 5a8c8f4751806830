//! Buffer helpers: storage and uniform buffers from Pod data, bind groups by binding number,
//! and the one readback path (a reused staging buffer).

use super::GpuContext;
use crate::error::GpuError;
use bytemuck::Pod;
use wgpu::util::DeviceExt;

const STORAGE: wgpu::BufferUsages = wgpu::BufferUsages::STORAGE
    .union(wgpu::BufferUsages::COPY_SRC)
    .union(wgpu::BufferUsages::COPY_DST);

/// A storage buffer holding `data` (at least 16 bytes, so that empty arrays still bind).
pub fn storage<T: Pod>(ctx: &GpuContext, label: &str, data: &[T]) -> wgpu::Buffer {
    let bytes: &[u8] = bytemuck::cast_slice(data);
    if bytes.len() < 16 {
        let mut padded = bytes.to_vec();
        padded.resize(16, 0);
        return ctx
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: &padded,
                usage: STORAGE,
            });
    }
    ctx.device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytes,
            usage: STORAGE,
        })
}

/// A zero-filled storage buffer of `bytes` (at least 16).
pub fn storage_zeroed(ctx: &GpuContext, label: &str, bytes: u64) -> wgpu::Buffer {
    ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: bytes.max(16).next_multiple_of(4),
        usage: STORAGE,
        mapped_at_creation: false,
    })
}

/// A uniform buffer holding `value`, rewritten with `queue.write_buffer`.
pub fn uniform<T: Pod>(ctx: &GpuContext, label: &str, value: &T) -> wgpu::Buffer {
    ctx.device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytemuck::bytes_of(value),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        })
}

/// Bind group 0 of `pipeline` with whole buffers at the given binding numbers.
pub fn bind(
    ctx: &GpuContext,
    pipeline: &wgpu::ComputePipeline,
    label: &str,
    entries: &[(u32, &wgpu::Buffer)],
) -> wgpu::BindGroup {
    bind_layout(ctx, &pipeline.get_bind_group_layout(0), label, entries)
}

/// The pipeline of `shader`'s entry point `entry` with its bind group: of a stage's bindings
/// `all`, those numbered in `bindings` (the ones that entry point uses).
pub fn entry_pass(
    ctx: &GpuContext,
    shader: &str,
    entry: &str,
    all: &[(u32, &wgpu::Buffer)],
    bindings: &[u32],
) -> (wgpu::ComputePipeline, wgpu::BindGroup) {
    let pipeline = super::shaders::pipeline(ctx, shader, entry);
    let entries: Vec<(u32, &wgpu::Buffer)> = all
        .iter()
        .filter(|(k, _)| bindings.contains(k))
        .copied()
        .collect();
    let bind_group = bind(ctx, &pipeline, shader, &entries);
    (pipeline, bind_group)
}

/// A bind group of `layout` with whole buffers at the given binding numbers.
pub fn bind_layout(
    ctx: &GpuContext,
    layout: &wgpu::BindGroupLayout,
    label: &str,
    entries: &[(u32, &wgpu::Buffer)],
) -> wgpu::BindGroup {
    let entries: Vec<wgpu::BindGroupEntry> = entries
        .iter()
        .map(|(binding, buffer)| wgpu::BindGroupEntry {
            binding: *binding,
            resource: buffer.as_entire_binding(),
        })
        .collect();
    ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(label),
        layout,
        entries: &entries,
    })
}

/// Reads GPU buffers back through one staging buffer that grows when needed.
pub struct Readback {
    staging: Option<wgpu::Buffer>,
}

impl Default for Readback {
    fn default() -> Self {
        Self::new()
    }
}

impl Readback {
    pub fn new() -> Readback {
        Readback { staging: None }
    }

    /// Copies `size` bytes from the start of each buffer, after the commands already in
    /// `encoder`, submits, waits and returns one byte vector per part.
    pub fn read(
        &mut self,
        ctx: &GpuContext,
        mut encoder: wgpu::CommandEncoder,
        parts: &[(&wgpu::Buffer, u64)],
    ) -> Result<Vec<Vec<u8>>, GpuError> {
        let sizes: Vec<u64> = parts.iter().map(|(_, s)| s.next_multiple_of(4)).collect();
        let total: u64 = sizes.iter().sum::<u64>().max(4);
        if self.staging.as_ref().is_none_or(|b| b.size() < total) {
            self.staging = Some(ctx.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("readback"),
                size: total.next_power_of_two(),
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }));
        }
        let staging = self.staging.as_ref().expect("created above");
        let mut offset = 0;
        for ((buffer, _), size) in parts.iter().zip(&sizes) {
            encoder.copy_buffer_to_buffer(buffer, 0, staging, offset, *size);
            offset += size;
        }
        ctx.queue.submit([encoder.finish()]);
        let slice = staging.slice(..total);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        ctx.wait()?;
        rx.recv()
            .map_err(|e| GpuError::Readback(e.to_string()))?
            .map_err(|e| GpuError::Readback(e.to_string()))?;
        let mut out = Vec::with_capacity(parts.len());
        {
            let view = slice
                .get_mapped_range()
                .map_err(|e| GpuError::Readback(format!("{e:?}")))?;
            let mut offset = 0usize;
            for ((_, size), padded) in parts.iter().zip(&sizes) {
                out.push(view[offset..offset + *size as usize].to_vec());
                offset += *padded as usize;
            }
        }
        staging.unmap();
        Ok(out)
    }
}

/// Bytes as a vector of Pod values.
pub fn cast_vec<T: Pod>(bytes: &[u8]) -> Vec<T> {
    bytemuck::pod_collect_to_vec(bytes)
}

/// The buffers a readback copies: built once (sizing apart from computing), read whole every
/// time, each part addressed by the typed handle `add` returned.
#[derive(Default)]
pub struct ReadPlan {
    parts: Vec<(wgpu::Buffer, u64)>,
}

/// One part of a ReadPlan: `count` values of T from the start of a buffer.
pub struct Part<T> {
    index: usize,
    count: usize,
    kind: std::marker::PhantomData<T>,
}

impl<T> Clone for Part<T> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<T> Copy for Part<T> {}

impl ReadPlan {
    /// Reads `count` values of T from the start of `buffer`.
    pub fn add<T: Pod>(&mut self, buffer: &wgpu::Buffer, count: usize) -> Part<T> {
        self.parts
            .push((buffer.clone(), (count * std::mem::size_of::<T>()) as u64));
        Part {
            index: self.parts.len() - 1,
            count,
            kind: std::marker::PhantomData,
        }
    }

    /// The parts as (buffer, bytes), in the order they were added.
    pub fn parts(&self) -> Vec<(&wgpu::Buffer, u64)> {
        self.parts.iter().map(|(b, s)| (b, *s)).collect()
    }
}

/// The bytes a ReadPlan read, by part.
pub struct Readout {
    bytes: Vec<Vec<u8>>,
}

impl Readout {
    pub fn new(bytes: Vec<Vec<u8>>) -> Readout {
        Readout { bytes }
    }

    pub fn get<T: Pod>(&self, part: Part<T>) -> Vec<T> {
        let values: Vec<T> = cast_vec(&self.bytes[part.index]);
        debug_assert_eq!(values.len(), part.count);
        values
    }

    /// The first value of a part.
    pub fn one<T: Pod>(&self, part: Part<T>) -> T {
        bytemuck::pod_read_unaligned(&self.bytes[part.index][..std::mem::size_of::<T>()])
    }
}
