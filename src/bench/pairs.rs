//! `smelt bench pairs`: what one pass over the neighbours costs on this adapter, read six ways
//! (shaders/bench_pairs.wgsl): the per-particle lists read one u32 index per load, the same
//! loop loading only the indices, the lists read as vec4<u32> in nested loops and through
//! the pair passes' neighbour loop (shaders/shared/fluid_neighbours.wgsl), one union list per
//! 8 consecutive particles, and positions and accelerations from textures.
//!
//! The data: a jittered cubic lattice (spacing 2R, R = 25 mm, h = 4R, the bench dam break's),
//! ordered in 2 x 2 x 2 blocks so that consecutive particles are neighbours, with random
//! accelerations. Each variant's sums are compared with a CPU sum in f64 (`max_error`; the
//! command fails beyond `TOLERANCE`, after writing its files); the time is the wall time of
//! submissions of `PASSES` dispatches.

use crate::cpu::kernel::Kernel;
use crate::cpu::neighbours::brute_force;
use crate::error::Error;
use crate::gpu::{buffers, shaders, GpuContext};
use crate::sim::params::SimParams;
use bytemuck::Zeroable;
use glam::DVec3;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Dispatches per timed submission.
const PASSES: u32 = 20;
/// List slots per particle (the scene default of neighbours.capacity).
const CAPACITY: usize = 64;
/// Particles per union list (BLOCK in the shader).
const BLOCK: usize = 8;
/// Texels per row of the position and acceleration textures.
const TEXTURE_WIDTH: u32 = 256;
/// Largest accepted deviation from the CPU sum, relative to the sum of the terms' magnitudes.
pub const TOLERANCE: f64 = 1e-4;

const VARIANTS: &[(&str, &str)] = &[
    ("list", "per-particle u32 lists, one index per load"),
    ("indices_only", "the same loop, loading only the indices"),
    (
        "list_vec4",
        "the lists read as vec4<u32>, padded with i, in nested loops",
    ),
    (
        "fluid_neighbours",
        "the same through shared/fluid_neighbours.wgsl (the pair passes)",
    ),
    (
        "block_union",
        "one union list per 8 consecutive particles (loads uniform in a workgroup)",
    ),
    (
        "textures",
        "positions and accelerations from rgba32float textures",
    ),
];

#[derive(Clone, Debug)]
pub struct PairRow {
    pub variant: &'static str,
    pub particles: usize,
    /// Neighbours per particle (per-particle lists).
    pub neighbours: f64,
    /// Entries each particle's loop visits (the union list's length for block_union).
    pub loop_length: f64,
    pub ms_best: f64,
    pub ms_median: f64,
    /// Largest |GPU - CPU| relative to the sum of the terms' magnitudes, over the particles.
    pub max_error: f64,
}

struct Lattice {
    pos: Vec<[f32; 4]>,
    acc: Vec<[f32; 4]>,
    lists: Vec<Vec<u32>>,
    h: f32,
}

/// `side`^3 particles on the jittered lattice, in 2 x 2 x 2 block order (`side` even).
fn lattice(side: usize) -> Lattice {
    let radius = 0.025f32;
    let spacing = 2.0 * radius;
    let mut seed = 12345u32;
    let mut random = move || {
        seed = seed.wrapping_mul(1664525).wrapping_add(1013904223);
        (seed >> 8) as f32 / 16_777_216.0 - 0.5
    };
    let mut cells: Vec<([usize; 3], [f32; 4])> = Vec::with_capacity(side.pow(3));
    for z in 0..side {
        for y in 0..side {
            for x in 0..side {
                let p = [x, y, z].map(|c| c as f32 * spacing);
                let jitter = [random(), random(), random()].map(|r| 0.05 * spacing * r);
                cells.push((
                    [x, y, z],
                    [p[0] + jitter[0], p[1] + jitter[1], p[2] + jitter[2], 0.0],
                ));
            }
        }
    }
    let block_key = |c: &[usize; 3]| {
        let b = ((c[2] / 2) * side + c[1] / 2) * side + c[0] / 2;
        (b, (c[2] % 2) * 4 + (c[1] % 2) * 2 + c[0] % 2)
    };
    cells.sort_by_key(|(c, _)| block_key(c));
    let pos: Vec<[f32; 4]> = cells.into_iter().map(|(_, p)| p).collect();
    let acc = (0..pos.len())
        .map(|_| [random(), random(), random(), 0.0])
        .collect();
    let h = 4.0 * radius;
    let xyz: Vec<[f32; 3]> = pos.iter().map(|p| [p[0], p[1], p[2]]).collect();
    let lists = brute_force(&xyz, &xyz, h, true, [0.0; 3]);
    Lattice { pos, acc, lists, h }
}

/// sum_j (a_i - a_j) . grad W_ij in f64 and the sum of the terms' magnitudes, per particle.
fn cpu_sums(l: &Lattice) -> Vec<(f64, f64)> {
    let kernel = Kernel::new(l.h as f64, 3);
    let v = |p: &[f32; 4]| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64);
    l.lists
        .iter()
        .enumerate()
        .map(|(i, list)| {
            list.iter().fold((0.0, 0.0), |(s, m), &j| {
                let j = j as usize;
                let g = kernel.grad(v(&l.pos[i]) - v(&l.pos[j]));
                let t = (v(&l.acc[i]) - v(&l.acc[j])).dot(g);
                (s + t, m + t.abs())
            })
        })
        .collect()
}

fn texture(ctx: &GpuContext, label: &str, data: &[[f32; 4]]) -> wgpu::TextureView {
    use wgpu::util::DeviceExt;
    let rows = (data.len() as u32).div_ceil(TEXTURE_WIDTH);
    let mut texels = data.to_vec();
    texels.resize((rows * TEXTURE_WIDTH) as usize, [0.0; 4]);
    ctx.device
        .create_texture_with_data(
            &ctx.queue,
            &wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d {
                    width: TEXTURE_WIDTH,
                    height: rows,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: wgpu::TextureFormat::Rgba32Float,
                usage: wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: &[],
            },
            wgpu::util::TextureDataOrder::LayerMajor,
            bytemuck::cast_slice(&texels),
        )
        .create_view(&Default::default())
}

/// Runs every variant on `side`^3 particles, `repeats` timed submissions each.
pub fn run(ctx: &GpuContext, side: usize, repeats: usize) -> Result<Vec<PairRow>, Error> {
    let l = lattice(side);
    let n = l.pos.len();
    let reference = cpu_sums(&l);

    let mut rows_u32 = vec![0u32; n * CAPACITY];
    let mut counts = vec![0u32; n];
    for (i, list) in l.lists.iter().enumerate() {
        // rows padded to a multiple of 4 with i itself, for list_vec4; the lattice gives at
        // most 32 neighbours
        assert!(list.len().next_multiple_of(4) <= CAPACITY);
        let row = &mut rows_u32[i * CAPACITY..(i + 1) * CAPACITY];
        row[..list.len()].copy_from_slice(list);
        row[list.len()..list.len().next_multiple_of(4)].fill(i as u32);
        counts[i] = list.len() as u32;
    }
    let mut union = Vec::new();
    let mut starts = vec![0u32];
    for block in l.lists.chunks(BLOCK) {
        let mut members: Vec<u32> = block.iter().flatten().copied().collect();
        members.sort_unstable();
        members.dedup();
        union.extend(members);
        starts.push(union.len() as u32);
    }

    let params = SimParams {
        n_fluid: n as u32,
        dim: 3,
        nbr_cap: CAPACITY as u32,
        h: l.h,
        ..Zeroable::zeroed()
    };
    let uniform = buffers::uniform(ctx, "bench_pairs.params", &params);
    let texture_width = buffers::uniform(ctx, "bench_pairs.texture", &[TEXTURE_WIDTH, 0, 0, 0]);
    let pos = buffers::storage(ctx, "bench_pairs.pos", &l.pos);
    let acc = buffers::storage(ctx, "bench_pairs.acc", &l.acc);
    let nbrs = buffers::storage(ctx, "bench_pairs.nbrs", &rows_u32);
    let count = buffers::storage(ctx, "bench_pairs.count", &counts);
    let out = buffers::storage_zeroed(ctx, "bench_pairs.out", n as u64 * 4);
    let block_nbrs = buffers::storage(ctx, "bench_pairs.block_nbrs", &union);
    let block_start = buffers::storage(ctx, "bench_pairs.block_start", &starts);
    let pos_tex = texture(ctx, "bench_pairs.pos_tex", &l.pos);
    let acc_tex = texture(ctx, "bench_pairs.acc_tex", &l.acc);

    fn buffer(b: &wgpu::Buffer) -> wgpu::BindingResource<'_> {
        b.as_entire_binding()
    }
    let neighbours = counts.iter().map(|&c| c as f64).sum::<f64>() / n as f64;
    let mut readback = buffers::Readback::new();
    let mut rows = Vec::new();
    for &(variant, _) in VARIANTS {
        let entry = match variant {
            "fluid_neighbours" => "fluid_neighbours_loop",
            v => v,
        };
        let pipeline = shaders::pipeline(ctx, "bench_pairs", entry);
        let mut entries = vec![(0, buffer(&uniform)), (5, buffer(&out))];
        match variant {
            "list" | "list_vec4" | "fluid_neighbours" | "indices_only" => {
                if variant != "indices_only" {
                    entries.extend([(1, buffer(&pos)), (2, buffer(&acc))]);
                }
                let list = if variant == "list" || variant == "indices_only" {
                    3
                } else {
                    6
                };
                entries.extend([(list, buffer(&nbrs)), (4, buffer(&count))]);
            }
            "block_union" => entries.extend([
                (1, buffer(&pos)),
                (2, buffer(&acc)),
                (7, buffer(&block_nbrs)),
                (8, buffer(&block_start)),
            ]),
            _ => entries.extend([
                (3, buffer(&nbrs)),
                (4, buffer(&count)),
                (9, wgpu::BindingResource::TextureView(&pos_tex)),
                (10, wgpu::BindingResource::TextureView(&acc_tex)),
                (11, buffer(&texture_width)),
            ]),
        }
        let entries: Vec<wgpu::BindGroupEntry> = entries
            .into_iter()
            .map(|(binding, resource)| wgpu::BindGroupEntry { binding, resource })
            .collect();
        let bind = ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(variant),
            layout: &pipeline.get_bind_group_layout(0),
            entries: &entries,
        });
        let groups = if variant == "block_union" {
            n.div_ceil(BLOCK) as u32
        } else {
            crate::gpu::groups(n as u32)
        };
        let submit = |passes: u32| -> Result<f64, Error> {
            let mut enc = ctx.device.create_command_encoder(&Default::default());
            {
                let mut pass = enc.begin_compute_pass(&Default::default());
                pass.set_pipeline(&pipeline);
                pass.set_bind_group(0, &bind, &[]);
                for _ in 0..passes {
                    pass.dispatch_workgroups(groups, 1, 1);
                }
            }
            let start = Instant::now();
            ctx.queue.submit([enc.finish()]);
            ctx.wait()?;
            Ok(start.elapsed().as_secs_f64() * 1e3 / passes as f64)
        };
        // a variant that left a particle unwritten must not pass on the last one's sums
        let mut enc = ctx.device.create_command_encoder(&Default::default());
        enc.clear_buffer(&out, 0, None);
        ctx.queue.submit([enc.finish()]);
        submit(1)?; // compiles and warms up
        let mut times = (0..repeats)
            .map(|_| submit(PASSES))
            .collect::<Result<Vec<f64>, Error>>()?;
        times.sort_by(f64::total_cmp);
        let enc = ctx.device.create_command_encoder(&Default::default());
        let bytes = readback.read(ctx, enc, &[(&out, n as u64 * 4)])?;
        let gpu: Vec<f32> = buffers::cast_vec(&bytes[0]);
        let max_error = gpu
            .iter()
            .zip(&reference)
            .zip(&l.lists)
            .map(|((&g, &(s, m)), list)| {
                if variant == "indices_only" {
                    let want: f64 = list.iter().map(|&j| j as f64).sum();
                    (g as f64 - want).abs() / want.max(1.0)
                } else {
                    (g as f64 - s).abs() / m.max(1e-30)
                }
            })
            .fold(0.0, f64::max);
        let loop_length = if variant == "block_union" {
            union.len() as f64 / n.div_ceil(BLOCK) as f64
        } else {
            neighbours
        };
        rows.push(PairRow {
            variant,
            particles: n,
            neighbours,
            loop_length,
            ms_best: times[0],
            ms_median: times[times.len() / 2],
            max_error,
        });
    }
    Ok(rows)
}

/// The rows as a Markdown table.
pub fn table(rows: &[PairRow], adapter: &str) -> String {
    let mut t = format!(
        "adapter: {adapter}\n\n| variant | what | particles | neighbours | loop length | ms/pass (best) | ms/pass (median) | max error |\n|---|---|---|---|---|---|---|---|\n"
    );
    for r in rows {
        let what = VARIANTS
            .iter()
            .find(|(v, _)| *v == r.variant)
            .map_or("", |(_, w)| w);
        writeln!(
            t,
            "| {} | {what} | {} | {:.1} | {:.1} | {:.3} | {:.3} | {:.1e} |",
            r.variant,
            r.particles,
            r.neighbours,
            r.loop_length,
            r.ms_best,
            r.ms_median,
            r.max_error
        )
        .expect("write to a String");
    }
    t
}

/// Writes pairs.csv and pairs.md into `out`.
pub fn write(out: &Path, rows: &[PairRow], adapter: &str) -> Result<Vec<PathBuf>, Error> {
    let mut csv = format!(
        "# adapter: {adapter}\nvariant,particles,neighbours,loop_length,ms_per_pass_best,ms_per_pass_median,max_error\n"
    );
    for r in rows {
        writeln!(
            csv,
            "{},{},{:.3},{:.3},{:.4},{:.4},{:.3e}",
            r.variant,
            r.particles,
            r.neighbours,
            r.loop_length,
            r.ms_best,
            r.ms_median,
            r.max_error
        )
        .expect("write to a String");
    }
    let csv_path = out.join("pairs.csv");
    crate::output::write_atomic(&csv_path, csv.as_bytes())?;
    let md_path = out.join("pairs.md");
    let md = format!(
        "# One pass over the neighbours, six ways\n\n{}",
        table(rows, adapter)
    );
    crate::output::write_atomic(&md_path, md.as_bytes())?;
    Ok(vec![csv_path, md_path])
}
