//! Counting-sort uniform grid (Hoetzlein 2014, "Fast Fixed-Radius Nearest Neighbors:
//! Interactive Million-Particle Fluids", GTC): count particles per cell with atomics, exclusive
//! prefix sum over the cells (multi-level), place each particle in its cell's slice (sorted by
//! particle index inside the cell, so the order is the same on every run), gather every persistent
//! array into cell order, then one neighbour list per fluid particle, reused by every pair loop.
//! Shaders: grid_count.wgsl, prefix_sum.wgsl, grid_permute.wgsl, grid_neighbours.wgsl.
//! CPU reference: src/cpu/neighbours.rs.

use super::params::Count;
use super::state::{FluidState, Persistent};
use crate::gpu::{buffers, groups, shaders, timing::StageTimer, GpuContext};

/// Values scanned per workgroup (`SCAN_BLOCK` in shaders/prefix_sum.wgsl).
pub const SCAN_BLOCK: u32 = 1024;

/// The grid pipelines, shared by the fluid and the boundary grid.
pub struct GridPipelines {
    count: wgpu::ComputePipeline,
    scan: wgpu::ComputePipeline,
    add: wgpu::ComputePipeline,
    scatter_index: wgpu::ComputePipeline,
    sort_cells: wgpu::ComputePipeline,
    permute_vec4: wgpu::ComputePipeline,
    permute_u32: wgpu::ComputePipeline,
    pub neighbours: wgpu::ComputePipeline,
}

impl GridPipelines {
    pub fn new(ctx: &GpuContext) -> GridPipelines {
        GridPipelines {
            count: shaders::pipeline(ctx, "grid_count", "main"),
            scan: shaders::pipeline(ctx, "prefix_sum", "scan_blocks"),
            add: shaders::pipeline(ctx, "prefix_sum", "add_offsets"),
            scatter_index: shaders::pipeline(ctx, "grid_permute", "scatter_index"),
            sort_cells: shaders::pipeline(ctx, "grid_permute", "sort_cells"),
            permute_vec4: shaders::pipeline(ctx, "grid_permute", "permute_vec4"),
            permute_u32: shaders::pipeline(ctx, "grid_permute", "permute_u32"),
            neighbours: shaders::pipeline(ctx, "grid_neighbours", "main"),
        }
    }
}

/// In-place exclusive prefix sum of one u32 buffer, as a chain of block scans.
struct PrefixSum {
    /// (workgroups, scan bind group, add bind group) per level, finest first.
    levels: Vec<(u32, wgpu::BindGroup, wgpu::BindGroup)>,
    _buffers: Vec<wgpu::Buffer>,
}

impl PrefixSum {
    fn new(ctx: &GpuContext, p: &GridPipelines, data: &wgpu::Buffer, n: u32) -> PrefixSum {
        let mut levels = Vec::new();
        let mut keep = Vec::new();
        let mut n = n;
        let mut data = data.clone();
        loop {
            let blocks = n.div_ceil(SCAN_BLOCK);
            let count = buffers::uniform(ctx, "prefix_sum.count", &Count::new(n));
            let sums = buffers::storage_zeroed(ctx, "prefix_sum.block_sums", blocks as u64 * 4);
            let entries = [(0, &count), (1, &data), (2, &sums)];
            let scan = buffers::bind(ctx, &p.scan, "prefix_sum.scan", &entries);
            let add = buffers::bind(ctx, &p.add, "prefix_sum.add", &entries);
            levels.push((blocks, scan, add));
            keep.push(count);
            keep.push(sums.clone());
            if blocks == 1 {
                break;
            }
            data = sums;
            n = blocks;
        }
        PrefixSum {
            levels,
            _buffers: keep,
        }
    }

    fn encode(&self, pass: &mut wgpu::ComputePass, p: &GridPipelines) {
        pass.set_pipeline(&p.scan);
        for (blocks, scan, _) in &self.levels {
            pass.set_bind_group(0, scan, &[]);
            pass.dispatch_workgroups(*blocks, 1, 1);
        }
        pass.set_pipeline(&p.add);
        for (blocks, _, add) in self.levels.iter().rev().skip(1) {
            pass.set_bind_group(0, add, &[]);
            pass.dispatch_workgroups(*blocks, 1, 1);
        }
    }
}

/// One counting-sort grid over a set of particles: cell_start has cells + 1 entries, so the
/// particles of cell c are cell_start[c] .. cell_start[c + 1] after the sort.
pub struct CellGrid {
    pub n: u32,
    cells: u32,
    pub cell_start: wgpu::Buffer,
    _buffers: [wgpu::Buffer; 5],
    count_bg: wgpu::BindGroup,
    scan: PrefixSum,
    scatter_bg: wgpu::BindGroup,
    sort_cells_bg: wgpu::BindGroup,
    permute: Vec<(bool, wgpu::BindGroup)>,
    copies: Vec<(wgpu::Buffer, wgpu::Buffer, u64)>,
}

impl CellGrid {
    /// A grid over `n` particles at `positions`, permuting `fields` on every sort.
    pub fn new(
        ctx: &GpuContext,
        p: &GridPipelines,
        params: &wgpu::Buffer,
        cells: u32,
        n: u32,
        positions: &wgpu::Buffer,
        fields: &[&Persistent],
    ) -> CellGrid {
        let cell_start = buffers::storage_zeroed(ctx, "grid.cell_start", (cells as u64 + 1) * 4);
        let particle_cell = buffers::storage_zeroed(ctx, "grid.particle_cell", n as u64 * 4);
        let particle_rank = buffers::storage_zeroed(ctx, "grid.particle_rank", n as u64 * 4);
        let sorted_index = buffers::storage_zeroed(ctx, "grid.sorted_index", n as u64 * 4);
        let count = buffers::uniform(ctx, "grid.count", &Count::new(n));
        let cell_count = buffers::uniform(ctx, "grid.cell_count", &Count::new(cells));
        let count_bg = buffers::bind(
            ctx,
            &p.count,
            "grid_count",
            &[
                (0, params),
                (1, &count),
                (2, positions),
                (3, &cell_start),
                (4, &particle_cell),
                (5, &particle_rank),
            ],
        );
        let scan = PrefixSum::new(ctx, p, &cell_start, cells + 1);
        let scatter_bg = buffers::bind(
            ctx,
            &p.scatter_index,
            "grid.scatter_index",
            &[
                (0, &count),
                (1, &particle_cell),
                (2, &particle_rank),
                (3, &cell_start),
                (4, &sorted_index),
            ],
        );
        let sort_cells_bg = buffers::bind(
            ctx,
            &p.sort_cells,
            "grid.sort_cells",
            &[(0, &cell_count), (3, &cell_start), (4, &sorted_index)],
        );
        let mut permute = Vec::new();
        let mut copies = Vec::new();
        for f in fields {
            let wide = f.stride == 16;
            let (pipe, src, dst) = if wide {
                (&p.permute_vec4, 6, 7)
            } else {
                (&p.permute_u32, 8, 9)
            };
            let bg = buffers::bind(
                ctx,
                pipe,
                f.name,
                &[
                    (0, &count),
                    (5, &sorted_index),
                    (src, &f.main),
                    (dst, &f.sorted),
                ],
            );
            permute.push((wide, bg));
            copies.push((f.sorted.clone(), f.main.clone(), n as u64 * f.stride));
        }
        CellGrid {
            n,
            cells,
            cell_start,
            _buffers: [
                particle_cell,
                particle_rank,
                sorted_index,
                count,
                cell_count,
            ],
            count_bg,
            scan,
            scatter_bg,
            sort_cells_bg,
            permute,
            copies,
        }
    }

    /// Records the sort: count, scan, order each cell's slice, gather into the sorted buffers,
    /// copy back.
    pub fn encode_sort(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        p: &GridPipelines,
        timer: &mut StageTimer,
    ) {
        encoder.clear_buffer(&self.cell_start, 0, None);
        if self.n == 0 {
            return;
        }
        {
            let mut pass = timer.pass(encoder, "grid.sort");
            pass.set_pipeline(&p.count);
            pass.set_bind_group(0, &self.count_bg, &[]);
            pass.dispatch_workgroups(groups(self.n), 1, 1);
            self.scan.encode(&mut pass, p);
            pass.set_pipeline(&p.scatter_index);
            pass.set_bind_group(0, &self.scatter_bg, &[]);
            pass.dispatch_workgroups(groups(self.n), 1, 1);
            pass.set_pipeline(&p.sort_cells);
            pass.set_bind_group(0, &self.sort_cells_bg, &[]);
            pass.dispatch_workgroups(groups(self.cells), 1, 1);
            for (wide, bg) in &self.permute {
                pass.set_pipeline(if *wide {
                    &p.permute_vec4
                } else {
                    &p.permute_u32
                });
                pass.set_bind_group(0, bg, &[]);
                pass.dispatch_workgroups(groups(self.n), 1, 1);
            }
        }
        for (src, dst, bytes) in &self.copies {
            encoder.copy_buffer_to_buffer(src, 0, dst, 0, *bytes);
        }
    }

    /// Bytes per particle of this grid's per-particle arrays.
    pub const BYTES_PER_PARTICLE: u64 = 12;
}

/// The fluid's neighbour lists: `capacity` slots per particle (a multiple of 4), fluid
/// neighbours from the front, padded with the particle itself to a multiple of 4 (the solver
/// passes read them four at a time), boundary neighbours from the back, counts packed as
/// fluid | boundary << 16 (shaders/shared/neighbours.wgsl).
pub struct NeighbourLists {
    pub capacity: u32,
    pub nbrs: wgpu::Buffer,
    pub nbr_count: wgpu::Buffer,
    /// [most slots a row needed (fluid rounded up to 4, plus boundary), a sorted index whose
    /// list overflowed]
    pub status: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    n: u32,
}

impl NeighbourLists {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        ctx: &GpuContext,
        p: &GridPipelines,
        params: &wgpu::Buffer,
        fluid: &FluidState,
        capacity: u32,
        fluid_grid: &CellGrid,
        bpos: &wgpu::Buffer,
        boundary_cell_start: &wgpu::Buffer,
    ) -> NeighbourLists {
        debug_assert!(capacity.is_multiple_of(4), "checked with the scene");
        let nbrs =
            buffers::storage_zeroed(ctx, "neighbours.list", fluid.n as u64 * capacity as u64 * 4);
        let nbr_count = buffers::storage_zeroed(ctx, "neighbours.count", fluid.n as u64 * 4);
        let status = buffers::storage_zeroed(ctx, "neighbours.status", 8);
        let bind_group = buffers::bind(
            ctx,
            &p.neighbours,
            "grid_neighbours",
            &[
                (0, params),
                (1, &fluid.pos.main),
                (2, &fluid_grid.cell_start),
                (3, bpos),
                (4, boundary_cell_start),
                (5, &nbrs),
                (6, &nbr_count),
                (7, &status),
            ],
        );
        NeighbourLists {
            capacity,
            nbrs,
            nbr_count,
            status,
            bind_group,
            n: fluid.n,
        }
    }

    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        p: &GridPipelines,
        timer: &mut StageTimer,
    ) {
        encoder.clear_buffer(&self.status, 0, None);
        let mut pass = timer.pass(encoder, "grid.neighbours");
        pass.set_pipeline(&p.neighbours);
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.dispatch_workgroups(groups(self.n), 1, 1);
    }

    /// Bytes per particle of the lists.
    pub fn bytes_per_particle(capacity: u32) -> u64 {
        capacity as u64 * 4 + 4
    }
}
