//! Per-stage GPU times from timestamp queries (one pair per compute pass, labelled by stage).
//! Without timestamp support the passes run untimed and only wall times are reported.

use super::GpuContext;
use std::collections::BTreeMap;

const CAPACITY: u32 = 256;

pub struct StageTimer {
    queries: Option<wgpu::QuerySet>,
    resolve: wgpu::Buffer,
    labels: Vec<&'static str>,
    period_ns: f64,
    /// Accumulated GPU milliseconds per stage label.
    pub totals_ms: BTreeMap<String, f64>,
}

impl StageTimer {
    /// A timer that writes timestamps where the adapter has them.
    pub fn new(ctx: &GpuContext) -> StageTimer {
        Self::with_queries(ctx, ctx.timestamps)
    }

    /// A timer that times nothing (setup work).
    pub fn disabled(ctx: &GpuContext) -> StageTimer {
        Self::with_queries(ctx, false)
    }

    fn with_queries(ctx: &GpuContext, enabled: bool) -> StageTimer {
        let queries = enabled.then(|| {
            ctx.device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("stage timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: CAPACITY,
            })
        });
        let resolve = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("stage timestamps resolve"),
            size: CAPACITY as u64 * 8,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        StageTimer {
            queries,
            resolve,
            labels: Vec::new(),
            period_ns: ctx.queue.get_timestamp_period() as f64,
            totals_ms: BTreeMap::new(),
        }
    }

    pub fn enabled(&self) -> bool {
        self.queries.is_some()
    }

    /// Begins a compute pass timed under `label` (untimed when the query set is full).
    pub fn pass<'e>(
        &mut self,
        encoder: &'e mut wgpu::CommandEncoder,
        label: &'static str,
    ) -> wgpu::ComputePass<'e> {
        let slot = self.labels.len() as u32 * 2;
        let timestamp_writes = match &self.queries {
            Some(q) if slot + 2 <= CAPACITY => {
                self.labels.push(label);
                Some(wgpu::ComputePassTimestampWrites {
                    query_set: q,
                    beginning_of_pass_write_index: Some(slot),
                    end_of_pass_write_index: Some(slot + 1),
                })
            }
            _ => None,
        };
        encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some(label),
            timestamp_writes,
        })
    }

    /// Resolves the queries written since the last `collect` into the resolve buffer; returns
    /// it and the byte count to read back, or None when nothing was timed.
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) -> Option<(&wgpu::Buffer, u64)> {
        let q = self.queries.as_ref()?;
        if self.labels.is_empty() {
            return None;
        }
        let n = self.labels.len() as u32 * 2;
        encoder.resolve_query_set(q, 0..n, &self.resolve, 0);
        Some((&self.resolve, n as u64 * 8))
    }

    /// Adds the read-back timestamps to the totals and starts over.
    pub fn collect(&mut self, bytes: &[u8]) {
        let ticks: Vec<u64> = bytemuck::pod_collect_to_vec(bytes);
        for (k, label) in self.labels.iter().enumerate() {
            let (a, b) = (ticks[2 * k], ticks[2 * k + 1]);
            let ms = b.saturating_sub(a) as f64 * self.period_ns * 1e-6;
            *self.totals_ms.entry(label.to_string()).or_default() += ms;
        }
        self.labels.clear();
    }
}
