//! Counting-sort uniform grid (Hoetzlein 2014, "Fast Fixed-Radius Nearest Neighbors:
//! Interactive Million-Particle Fluids", GTC): count particles per cell with atomics, exclusive
//! prefix sum over the cells (multi-level), place each particle in its cell's slice (sorted by
//! particle index inside the cell, so the order is the same on every run), gather every sorted
//! field into cell order, then one neighbour list per fluid particle, reused by every pair loop.
//! The fluid is sorted at the start of every step, the boundary once at setup (and with the
//! fluid where a boundary body moves).
//! Shaders: grid_count.wgsl, prefix_sum.wgsl, grid_permute.wgsl, grid_neighbours.wgsl.
//! CPU reference: src/cpu/neighbours.rs.

use super::fields::{Field, Fields, Per};
use super::params::Count;
use crate::gpu::{buffers, groups, shaders, timing::StageTimer, GpuContext};

/// Values scanned per workgroup (`SCAN_BLOCK` in shaders/prefix_sum.wgsl).
pub const SCAN_BLOCK: u32 = 1024;

/// The fields of one grid, by name.
pub struct GridFields {
    pub stage: &'static str,
    pub per: Per,
    /// cells + 1 entries: the particles of cell c are cell_start[c] .. cell_start[c + 1].
    pub cell_start: &'static str,
    particle_cell: &'static str,
    particle_rank: &'static str,
    sorted_index: &'static str,
    /// The prefix sum's block sums, one field per level (4 levels cover 2^40 cells).
    scan: [&'static str; 4],
}

/// The fluid's grid, sorted every step.
pub const FLUID_GRID: GridFields = GridFields {
    stage: "grid",
    per: Per::Fluid,
    cell_start: "grid.cell_start",
    particle_cell: "grid.particle_cell",
    particle_rank: "grid.particle_rank",
    sorted_index: "grid.sorted_index",
    scan: ["grid.scan0", "grid.scan1", "grid.scan2", "grid.scan3"],
};

/// The boundary's grid, sorted at setup (and every step where a boundary body moves).
pub const BOUNDARY_GRID: GridFields = GridFields {
    stage: "boundary",
    per: Per::Boundary,
    cell_start: "boundary_grid.cell_start",
    particle_cell: "boundary_grid.particle_cell",
    particle_rank: "boundary_grid.particle_rank",
    sorted_index: "boundary_grid.sorted_index",
    scan: [
        "boundary_grid.scan0",
        "boundary_grid.scan1",
        "boundary_grid.scan2",
        "boundary_grid.scan3",
    ],
};

/// The neighbour lists: `capacity` slots per fluid particle (a multiple of 4), fluid
/// neighbours from the front, padded with the particle itself to a multiple of 4, boundary
/// neighbours from the back, counts packed as fluid | boundary << 16
/// (shaders/shared/neighbours.wgsl).
pub const NBRS: &str = "grid.neighbour_lists";
pub const NBR_COUNT: &str = "grid.nbr_count";
/// [most slots a row needed (fluid rounded up to 4, plus boundary), a sorted index whose list
/// overflowed]
pub const STATUS: &str = "grid.status";

/// Block sums per level of the prefix sum over `n` values (finest first, down to one block).
fn scan_levels(n: u64) -> Vec<u64> {
    let mut levels = Vec::new();
    let mut n = n;
    loop {
        let blocks = n.div_ceil(SCAN_BLOCK as u64);
        levels.push(blocks);
        if blocks <= 1 {
            return levels;
        }
        n = blocks;
    }
}

impl GridFields {
    /// The grid's fields for `n` particles in `cells` cells.
    pub fn fields(&self, n: u64, cells: u64) -> Vec<Field> {
        let mut out = vec![
            Field::new(self.stage, self.cell_start, Per::Other, cells + 1, 4),
            Field::new(self.stage, self.particle_cell, self.per, n, 4),
            Field::new(self.stage, self.particle_rank, self.per, n, 4),
            Field::new(self.stage, self.sorted_index, self.per, n, 4),
        ];
        for (k, blocks) in scan_levels(cells + 1).into_iter().enumerate() {
            out.push(Field::new(self.stage, self.scan[k], Per::Other, blocks, 4));
        }
        out
    }
}

/// The neighbour lists' fields for `n` fluid particles.
pub fn list_fields(n: u64, capacity: u32) -> Vec<Field> {
    vec![
        Field::new("grid", NBRS, Per::Fluid, n, capacity as u64 * 4),
        Field::new("grid", NBR_COUNT, Per::Fluid, n, 4),
        Field::new("grid", STATUS, Per::Other, 2, 4),
    ]
}

/// The grid pipelines, shared by the fluid and the boundary grid.
pub struct GridPipelines {
    count: wgpu::ComputePipeline,
    scan: wgpu::ComputePipeline,
    add: wgpu::ComputePipeline,
    scatter_index: wgpu::ComputePipeline,
    sort_cells: wgpu::ComputePipeline,
    permute_vec4: wgpu::ComputePipeline,
    permute_u32: wgpu::ComputePipeline,
    neighbours: wgpu::ComputePipeline,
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
    _counts: Vec<wgpu::Buffer>,
}

impl PrefixSum {
    fn new(
        ctx: &GpuContext,
        p: &GridPipelines,
        data: &wgpu::Buffer,
        sums: &[&wgpu::Buffer],
        n: u32,
    ) -> PrefixSum {
        let mut levels = Vec::new();
        let mut counts = Vec::new();
        let mut n = n;
        let mut data = data;
        for sums in sums {
            let blocks = n.div_ceil(SCAN_BLOCK);
            let count = buffers::uniform(ctx, "prefix_sum.count", &Count::new(n));
            let entries = [(0, &count), (1, data), (2, *sums)];
            let scan = buffers::bind(ctx, &p.scan, "prefix_sum.scan", &entries);
            let add = buffers::bind(ctx, &p.add, "prefix_sum.add", &entries);
            levels.push((blocks, scan, add));
            counts.push(count);
            data = sums;
            n = blocks;
        }
        PrefixSum {
            levels,
            _counts: counts,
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

/// One counting-sort grid over a set of particles.
pub struct CellGrid {
    n: u32,
    cells: u32,
    cell_start: wgpu::Buffer,
    count_bg: wgpu::BindGroup,
    scan: PrefixSum,
    scatter_bg: wgpu::BindGroup,
    sort_cells_bg: wgpu::BindGroup,
    permute: Vec<(bool, wgpu::BindGroup)>,
    copies: Vec<(wgpu::Buffer, wgpu::Buffer, u64)>,
    _uniforms: [wgpu::Buffer; 2],
}

impl CellGrid {
    /// A grid over the `names.per` particles at the field `positions`, permuting every sorted
    /// field of the same particles on each sort.
    pub fn new(
        ctx: &GpuContext,
        p: &GridPipelines,
        params: &wgpu::Buffer,
        names: &GridFields,
        fields: &Fields,
        positions: &str,
    ) -> CellGrid {
        let f = |name: &str| fields.buffer(name);
        let n = fields.field(positions).entries as u32;
        let cells = fields.field(names.cell_start).entries as u32 - 1;
        let count = buffers::uniform(ctx, "grid.count", &Count::new(n));
        let cell_count = buffers::uniform(ctx, "grid.cell_count", &Count::new(cells));
        let count_bg = buffers::bind(
            ctx,
            &p.count,
            "grid_count",
            &[
                (0, params),
                (1, &count),
                (2, f(positions)),
                (3, f(names.cell_start)),
                (4, f(names.particle_cell)),
                (5, f(names.particle_rank)),
            ],
        );
        let sums: Vec<&wgpu::Buffer> = names
            .scan
            .iter()
            .take_while(|s| fields.has(s))
            .map(|s| f(s))
            .collect();
        let scan = PrefixSum::new(ctx, p, f(names.cell_start), &sums, cells + 1);
        let scatter_bg = buffers::bind(
            ctx,
            &p.scatter_index,
            "grid.scatter_index",
            &[
                (0, &count),
                (1, f(names.particle_cell)),
                (2, f(names.particle_rank)),
                (3, f(names.cell_start)),
                (4, f(names.sorted_index)),
            ],
        );
        let sort_cells_bg = buffers::bind(
            ctx,
            &p.sort_cells,
            "grid.sort_cells",
            &[
                (0, &cell_count),
                (3, f(names.cell_start)),
                (4, f(names.sorted_index)),
            ],
        );
        let mut permute = Vec::new();
        let mut copies = Vec::new();
        for (field, main, scratch) in fields.iter() {
            let Some(scratch) = scratch.filter(|_| field.per == names.per) else {
                continue;
            };
            let wide = field.stride == 16;
            debug_assert!(wide || field.stride == 4, "{}: 4 or 16 bytes", field.name);
            let (pipe, src, dst) = if wide {
                (&p.permute_vec4, 6, 7)
            } else {
                (&p.permute_u32, 8, 9)
            };
            let bg = buffers::bind(
                ctx,
                pipe,
                field.name,
                &[
                    (0, &count),
                    (5, f(names.sorted_index)),
                    (src, main),
                    (dst, scratch),
                ],
            );
            permute.push((wide, bg));
            copies.push((scratch.clone(), main.clone(), field.bytes()));
        }
        CellGrid {
            n,
            cells,
            cell_start: f(names.cell_start).clone(),
            count_bg,
            scan,
            scatter_bg,
            sort_cells_bg,
            permute,
            copies,
            _uniforms: [count, cell_count],
        }
    }

    /// Records the sort: count, scan, order each cell's slice, gather into the scratch
    /// buffers, copy back.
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
        self.encode_copy_back(encoder);
    }

    /// Copies every sorted field from its scratch copy, which holds the last sort's result.
    fn encode_copy_back(&self, encoder: &mut wgpu::CommandEncoder) {
        for (src, dst, bytes) in &self.copies {
            encoder.copy_buffer_to_buffer(src, 0, dst, 0, *bytes);
        }
    }
}

/// The neighbour grid of the step: the fluid's sort and the neighbour lists.
pub struct NeighbourGrid {
    pipelines: GridPipelines,
    fluid: CellGrid,
    /// Sorted again every step where a boundary body moves (params.moving_boundary).
    moving_boundary: Option<CellGrid>,
    lists: wgpu::BindGroup,
    status: wgpu::Buffer,
    n: u32,
    pub capacity: u32,
}

impl NeighbourGrid {
    /// Sorts the boundary into its grid (one submission); builds the fluid's grid and lists.
    pub fn new(
        ctx: &GpuContext,
        params: &wgpu::Buffer,
        fields: &Fields,
        moving_boundary: bool,
    ) -> NeighbourGrid {
        let pipelines = GridPipelines::new(ctx);
        let boundary = CellGrid::new(
            ctx,
            &pipelines,
            params,
            &BOUNDARY_GRID,
            fields,
            super::boundary::akinci2012::POS_IN,
        );
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        boundary.encode_sort(&mut encoder, &pipelines, &mut StageTimer::disabled(ctx));
        ctx.queue.submit([encoder.finish()]);
        let fluid = CellGrid::new(
            ctx,
            &pipelines,
            params,
            &FLUID_GRID,
            fields,
            super::state::POS,
        );
        let f = |name: &str| fields.buffer(name);
        let lists = buffers::bind(
            ctx,
            &pipelines.neighbours,
            "grid_neighbours",
            &[
                (0, params),
                (1, f(super::state::POS)),
                (2, f(FLUID_GRID.cell_start)),
                (3, f(super::boundary::akinci2012::POS)),
                (4, f(BOUNDARY_GRID.cell_start)),
                (5, f(NBRS)),
                (6, f(NBR_COUNT)),
                (7, f(STATUS)),
            ],
        );
        let capacity = (fields.field(NBRS).stride / 4) as u32;
        debug_assert!(capacity.is_multiple_of(4), "checked with the scene");
        NeighbourGrid {
            pipelines,
            fluid,
            moving_boundary: moving_boundary.then_some(boundary),
            lists,
            status: f(STATUS).clone(),
            n: fields.field(super::state::POS).entries as u32,
            capacity,
        }
    }

    /// Every sorted fluid field back to its value after this step's sort (a redone step,
    /// sim::control): the scratch copies hold it until the next sort.
    pub fn encode_restore(&self, encoder: &mut wgpu::CommandEncoder) {
        self.fluid.encode_copy_back(encoder);
    }

    /// The fluid's sort (every sorted fluid field into cell order; the boundary's first where
    /// it moves), then the lists.
    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder, timer: &mut StageTimer) {
        if let Some(boundary) = &self.moving_boundary {
            boundary.encode_sort(encoder, &self.pipelines, timer);
        }
        self.fluid.encode_sort(encoder, &self.pipelines, timer);
        encoder.clear_buffer(&self.status, 0, None);
        let mut pass = timer.pass(encoder, "grid.neighbours");
        pass.set_pipeline(&self.pipelines.neighbours);
        pass.set_bind_group(0, &self.lists, &[]);
        pass.dispatch_workgroups(groups(self.n), 1, 1);
    }
}
