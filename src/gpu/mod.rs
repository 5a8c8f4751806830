//! GPU plumbing: adapter choice, typed buffers with one readback helper, shader loading, and
//! per-stage timestamp timing.

pub mod buffers;
pub mod context;
pub mod shaders;
pub mod timing;

pub use context::{AdapterChoice, GpuContext};

/// Threads per workgroup of every per-particle pass (`WG_SIZE` in shaders/shared/params.wgsl).
pub const WORKGROUP_SIZE: u32 = 128;

/// Workgroups that cover `n` items.
pub fn groups(n: u32) -> u32 {
    n.div_ceil(WORKGROUP_SIZE).max(1)
}
