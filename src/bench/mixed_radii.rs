//! Part of `smelt bench volume`: what the neighbour grid and lists cost when support radii
//! differ by 2x (volume contraction). The bench dam break's block at rest
//! (scenes/bench/dam_break_3d.toml) with the geometric method (its grid's cells 2h wide, the
//! largest radius its program gives) is sorted and its lists built with three sets of radii
//! written into pos.w:
//! every particle at h, every other particle (by id, so that every list mixes them) at 2h, and
//! every particle at 2h; and the same block without volume contraction (cells h wide, the
//! constant path); every list with 384 slots. Time: the wall time of `Simulation::evaluate`
//! (sort and lists, then a wait), per build; rounds interleave the four.

use crate::error::Error;
use crate::gpu::GpuContext;
use crate::scene;
use crate::sim::{grid, state, Simulation};
use std::path::Path;
use std::time::Instant;

/// Whether the particle of this id takes 2h.
type Doubled = fn(u32) -> bool;

/// The radii sets: (label, which particles take 2h).
const SETS: [(&str, Doubled); 3] = [
    ("all h", |_| false),
    ("h and 2h, every other particle", |id| id % 2 == 1),
    ("all 2h", |_| true),
];

/// One set's measurement.
#[derive(Clone, Debug)]
pub struct ListCost {
    pub radii: &'static str,
    pub particles: u32,
    /// Wall ms per sort and list build, the mean over the rounds.
    pub ms: f64,
    /// Fluid and boundary neighbours per particle.
    pub neighbours: f64,
}

/// Measures the three sets, `rounds` interleaved rounds of `builds` builds each; `radius`
/// overrides the scene's particle radius.
pub fn run(
    ctx: &GpuContext,
    file: &Path,
    radius: Option<f64>,
    rounds: u32,
    builds: u32,
) -> Result<Vec<ListCost>, Error> {
    // the volume contraction's settings first, then the block's shared by both
    let mut overrides = vec![
        "volume_contraction.method=\"geometric\"".to_string(),
        // radii up to 2h (rho0 / 8 in 3D), reached long after this bench
        "volume_contraction.rest_density_scale=[[0.0, 1.0], [1e6, 1.0], [2e6, 0.125]]".into(),
        "neighbours.capacity=384".into(),
    ];
    if let Some(r) = radius {
        overrides.push(format!("particle_radius={r}"));
    }
    let constant_overrides: Vec<String> = overrides.split_off(2);
    let constant = scene::load(file, &constant_overrides)?;
    let mut base = Simulation::new(ctx, &constant)?;
    base.prepare()?;
    let setup = scene::load(
        file,
        &overrides
            .into_iter()
            .chain(constant_overrides)
            .collect::<Vec<_>>(),
    )?;
    let mut sim = Simulation::new(ctx, &setup)?;
    sim.prepare()?;
    let h = setup.h as f32;
    let mut totals = [0.0f64; 4];
    let mut neighbours = [0.0f64; 4];
    let time = |sim: &mut Simulation| -> Result<f64, Error> {
        // one untimed build for the new radii
        sim.evaluate(&[])?;
        let start = Instant::now();
        for _ in 0..builds {
            sim.evaluate(&[])?;
        }
        Ok(start.elapsed().as_secs_f64() * 1e3 / builds as f64)
    };
    for _ in 0..rounds {
        totals[3] += time(&mut base)?;
        neighbours[3] = mean_neighbours(&mut base, &constant, file, CONSTANT)?;
        for (k, (_, doubled)) in SETS.iter().enumerate() {
            let ids: Vec<u32> = sim.read_field(state::IDS)?;
            let mut pos: Vec<[f32; 4]> = sim.read_field(state::POS)?;
            for (p, id) in pos.iter_mut().zip(&ids) {
                p[3] = if doubled(*id) { 2.0 * h } else { h };
            }
            ctx.queue
                .write_buffer(sim.fields.buffer(state::POS), 0, bytemuck::cast_slice(&pos));
            totals[k] += time(&mut sim)?;
            neighbours[k] = mean_neighbours(&mut sim, &setup, file, SETS[k].0)?;
        }
    }
    // the constant path first
    let labels = SETS.iter().map(|s| s.0).chain([CONSTANT]);
    let mut costs: Vec<ListCost> = labels
        .enumerate()
        .map(|(k, radii)| ListCost {
            radii,
            particles: sim.n(),
            ms: totals[k] / rounds as f64,
            neighbours: neighbours[k],
        })
        .collect();
    costs.rotate_right(1);
    Ok(costs)
}

/// The label of the constant path.
const CONSTANT: &str = "all h, no volume contraction (cells h wide)";

/// Fluid and boundary neighbours per particle in the last lists; an error where a list
/// overflowed.
fn mean_neighbours(
    sim: &mut Simulation,
    setup: &scene::Setup,
    file: &Path,
    label: &str,
) -> Result<f64, Error> {
    let status: Vec<u32> = sim.read_field(grid::STATUS)?;
    let capacity = setup.scene.neighbours.capacity;
    if status[0] > capacity {
        return Err(crate::bench::accuracy::saved(
            file,
            format!(
                "{label}: a list needs {} slots, more than the bench's {capacity}",
                status[0]
            ),
        ));
    }
    let counts: Vec<u32> = sim.read_field(grid::NBR_COUNT)?;
    let sum: u64 = counts
        .iter()
        .map(|c| ((c & 0xffff) + (c >> 16)) as u64)
        .sum();
    Ok(sum as f64 / counts.len().max(1) as f64)
}
