//! What a scene needs of the GPU, before anything is allocated: every field of the simulation
//! and its stages (the memory estimate, per stage), and the adapter's limits checked against
//! them (the largest storage binding, workgroups per dispatch, storage buffers per shader).

use super::fields::{Field, Per};
use super::grid::{self, BOUNDARY_GRID, FLUID_GRID};
use super::schedule::Schedule;
use super::{boundary, integrate, state};
use crate::error::GpuError;
use crate::gpu::{groups, GpuContext};
use crate::scene::Setup;

/// Every field a scene's simulation allocates: its own, then its stages' in schedule order.
pub fn fields(setup: &Setup, schedule: &Schedule) -> Vec<Field> {
    let n = setup.fluid_positions.len() as u64;
    let nb = setup.boundary_positions.len() as u64;
    let cells = setup.grid_dims.iter().map(|&d| d as u64).product::<u64>();
    let mut all = state::fields(n);
    all.extend(FLUID_GRID.fields(n, cells));
    all.extend(grid::list_fields(n, setup.scene.neighbours.capacity));
    all.extend(boundary::akinci2012::fields(nb, setup.moving_boundary()));
    all.extend(BOUNDARY_GRID.fields(nb, cells));
    all.extend(integrate::fields(n));
    for m in &schedule.methods {
        all.extend(m.fields(setup));
    }
    if setup.moving_boundary() {
        // the boundary's order changes every step: a resumed run needs it as it was
        for f in all.iter_mut() {
            if f.per == Per::Boundary && f.sorted {
                f.checkpoint = true;
            }
        }
    }
    all
}

/// The host memory available to new allocations (bytes): Linux's MemAvailable; None where it
/// cannot be read.
pub fn host_available_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let kb: u64 = text
        .lines()
        .find(|l| l.starts_with("MemAvailable:"))?
        .split_whitespace()
        .nth(1)?
        .parse()
        .ok()?;
    Some(kb * 1024)
}

/// GPU memory the simulation allocates, by stage.
#[derive(Clone, Debug, serde::Serialize)]
pub struct MemoryEstimate {
    /// (stage, bytes), in the order the fields are registered.
    pub stages: Vec<(String, u64)>,
    /// Bytes of the arrays with one entry per fluid particle, per fluid particle.
    pub fluid_bytes_per_particle: u64,
    pub total_bytes: u64,
}

impl MemoryEstimate {
    pub fn new(fields: &[Field]) -> MemoryEstimate {
        let mut stages: Vec<(String, u64)> = Vec::new();
        for f in fields {
            match stages.iter_mut().find(|(s, _)| s == f.stage) {
                Some((_, b)) => *b += f.allocated(),
                None => stages.push((f.stage.to_string(), f.allocated())),
            }
        }
        let per = fields
            .iter()
            .filter(|f| f.per == Per::Fluid)
            .map(|f| f.allocated() / f.entries.max(1))
            .sum();
        MemoryEstimate {
            total_bytes: stages.iter().map(|(_, b)| b).sum(),
            stages,
            fluid_bytes_per_particle: per,
        }
    }

    /// For a scene: its simulation's fields.
    pub fn of(setup: &Setup) -> MemoryEstimate {
        MemoryEstimate::new(&fields(setup, &setup.schedule))
    }
}

/// The most fluid particles whose neighbour lists (`capacity` slots of 4 bytes each, the
/// largest per-particle array) fit one storage binding of the adapter.
pub fn max_fluid_particles(ctx: &GpuContext, capacity: u32) -> u64 {
    let limit = ctx
        .limits
        .max_storage_buffer_binding_size
        .min(ctx.limits.max_buffer_size);
    limit / (capacity.max(1) as u64 * 4)
}

/// A parsed scene sized against the adapter from its shapes (`scene::particle_estimate`),
/// before any particle is sampled: refused at once where the estimated neighbour lists
/// exceed the adapter's storage binding by more than the estimate's error (10 %); nearer the
/// limit the exact check after sampling (`check_limits`) decides.
pub fn precheck(ctx: &GpuContext, scene: &crate::scene::Scene) -> Result<(), GpuError> {
    let r = scene.particle_radius;
    if r.is_nan() || r <= 0.0 {
        // refused with its own message by the scene check
        return Ok(());
    }
    let (fluid, _) = crate::scene::particle_estimate(scene);
    let capacity = scene.neighbours.capacity;
    let most = max_fluid_particles(ctx, capacity);
    if fluid > 1.1 * most as f64 {
        let bytes = (fluid * capacity as f64 * 4.0) as u64;
        return Err(GpuError::Limit {
            what: format!(
                "the neighbour-list array of about {fluid:.3e} fluid particles (estimated from the \
                 shapes; {capacity} slots each)"
            ),
            needed: bytes,
            limit: most * capacity as u64 * 4,
            unit: "bytes",
            limit_name: "max_storage_buffer_binding_size",
            adapter: ctx.info.name.clone(),
            hint: format!(
                "it holds about {most} fluid particles at this neighbours.capacity: use a larger \
                 particle_radius or a smaller scene"
            ),
        });
    }
    Ok(())
}

/// Fails with the adapter's limit, the quantity and a hint where the scene needs more.
pub fn check_limits(
    ctx: &GpuContext,
    setup: &Setup,
    schedule: &Schedule,
    fields: &[Field],
) -> Result<(), GpuError> {
    for f in fields {
        let what = match f.per {
            Per::Fluid => format!("`{}` of {} fluid particles", f.name, f.entries),
            Per::Boundary => format!("`{}` of {} boundary particles", f.name, f.entries),
            Per::Other => format!("`{}` ({} entries)", f.name, f.entries),
        };
        ctx.check_storage(
            &what,
            f.bytes(),
            "use a larger particle_radius or a smaller scene (or fewer neighbours.capacity slots, force probes)",
        )?;
    }
    let max_groups = ctx.limits.max_compute_workgroups_per_dimension as u64;
    let n_fluid = setup.fluid_positions.len() as u32;
    let n_boundary = setup.boundary_positions.len() as u32;
    let cells = setup.grid_dims.iter().product::<u32>();
    let largest = n_fluid.max(n_boundary).max(cells);
    let needed = groups(largest) as u64;
    if needed > max_groups {
        return Err(GpuError::Limit {
            what: format!("{largest} particles or grid cells"),
            needed,
            limit: max_groups,
            unit: "workgroups",
            limit_name: "max_compute_workgroups_per_dimension",
            adapter: ctx.info.name.clone(),
            hint: "use a larger particle_radius or a smaller scene".into(),
        });
    }
    let storage = ctx.limits.max_storage_buffers_per_shader_stage as u64;
    let own = [
        "grid_count",
        "prefix_sum",
        "grid_permute",
        "grid_neighbours",
        "akinci2012_volume",
        "integrate_velocity",
        "advect",
        "stats_reduce",
    ];
    let shaders = own
        .iter()
        .chain(schedule.methods.iter().flat_map(|m| m.shaders()));
    for stage in shaders {
        let needed = crate::gpu::shaders::storage_bindings(stage) as u64;
        if needed > storage {
            return Err(GpuError::Limit {
                what: format!("the shader {stage}"),
                needed,
                limit: storage,
                unit: "storage buffers",
                limit_name: "max_storage_buffers_per_shader_stage",
                adapter: ctx.info.name.clone(),
                hint: "run on an adapter with more storage-buffer bindings (any desktop Vulkan, Metal or DX12 GPU)".into(),
            });
        }
    }
    Ok(())
}
