//! `smelt bench`: the reference 3D dam break (scenes/bench/dam_break_3d.toml) at several
//! particle radii, with the figures of the speed goal: ms per step, solver iterations, ms per
//! solver iteration, neighbour-pass particle updates per second, GPU memory per particle; and
//! its growth with the particle count (`smelt bench scaling`).
//!
//! accuracy.rs: error against cost over the validation cases; stability.rs: stable/unstable
//! maps; volume.rs: the seed's Figure 4, with mixed_radii.rs: the lists' cost with radii that
//! differ by 2x; pairs.rs: the cost of one pass over the neighbours, read five ways; reference/: the
//! validation cases' reference solutions and errors; fit.rs: fits and curve comparisons;
//! chart.rs: the charts (PNG and SVG); bitmap.rs: the charts' PNG backend.

pub mod accuracy;
mod bitmap;
pub mod chart;
pub mod fit;
pub mod mixed_radii;
pub mod pairs;
pub mod reference;
pub mod stability;
pub mod viscosity;
pub mod volume;

use crate::error::Error;
use crate::gpu::GpuContext;
use crate::run::{run, RunOptions};
use crate::scene;
use crate::sim::MemoryEstimate;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// One benchmark run: `file` with `overrides`, quietly into `dir`, to `until` (else its
/// end_time). The scene as resolved (for measuring the run), and how the run ended: a run
/// that stopped unstable is a result of the sweeps that look for it.
pub fn run_scene(
    ctx: &GpuContext,
    file: &Path,
    overrides: Vec<String>,
    dir: &Path,
    until: Option<f64>,
) -> Result<(scene::Setup, Result<crate::run::RunSummary, Error>), Error> {
    let setup = scene::load(file, &overrides)?;
    let opts = RunOptions {
        out: dir.to_path_buf(),
        until,
        quiet: true,
        overrides,
        ..Default::default()
    };
    let result = run(ctx, &setup, &opts);
    Ok((setup, result))
}

/// Column `name` of a run's stats.csv or probes.csv against its `time_s` column, row by row
/// (a value that does not parse, a NaN, is kept as NaN: the stability bench counts it as
/// unstable); None where the file has no such column or no `time_s`.
pub fn csv_series(path: &Path, name: &str) -> Result<Option<Vec<(f64, f64)>>, Error> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| accuracy::saved(path, format!("cannot read: {e}")))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let (Some(time), Some(col)) = (
        header.iter().position(|h| *h == "time_s"),
        header.iter().position(|h| *h == name),
    ) else {
        return Ok(None);
    };
    let value = |line: &str, k: usize| {
        line.split(',')
            .nth(k)
            .and_then(|v| v.parse::<f64>().ok())
            .unwrap_or(f64::NAN)
    };
    Ok(Some(
        lines
            .map(|line| (value(line, time), value(line, col)))
            .collect(),
    ))
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct BenchRow {
    pub radius: f64,
    pub particles: u32,
    pub boundary_particles: u32,
    pub steps: u64,
    pub ms_per_step: f64,
    pub pressure_iterations: f64,
    pub divergence_iterations: f64,
    pub ms_per_solver_iteration: Option<f64>,
    pub neighbour_updates_per_s: f64,
    pub bytes_per_particle: u64,
    pub stage_ms_per_step: std::collections::BTreeMap<String, f64>,
}

/// Runs the scene once per radius up to `until` seconds of simulated time.
pub fn dam_break(
    ctx: &GpuContext,
    scene_file: &Path,
    radii: &[f64],
    until: Option<f64>,
    out: &Path,
) -> Result<Vec<BenchRow>, Error> {
    let mut rows = Vec::new();
    for &r in radii {
        let overrides = vec![format!("particle_radius={r}")];
        let (setup, s) = run_scene(
            ctx,
            scene_file,
            overrides,
            &out.join(format!("r{r}")),
            until,
        )?;
        let s = s?;
        let steps = s.steps.max(1) as f64;
        let ms_per_step = s.wall_s * 1e3 / steps;
        let solver_ms: f64 = ["dfsph.density", "dfsph.divergence"]
            .iter()
            .filter_map(|k| s.stage_ms.get(*k))
            .sum();
        let iterations = (s.mean_pressure_iterations + s.mean_divergence_iterations) * steps;
        // neighbour passes per step: list build, factor, 2 per iteration, 2 applies, density source, viscosity
        let passes = 5.0 + 2.0 * (s.mean_pressure_iterations + s.mean_divergence_iterations) + 1.0;
        let mem = MemoryEstimate::of(&setup);
        rows.push(BenchRow {
            radius: r,
            particles: s.fluid_particles,
            boundary_particles: s.boundary_particles,
            steps: s.steps,
            ms_per_step,
            pressure_iterations: s.mean_pressure_iterations,
            divergence_iterations: s.mean_divergence_iterations,
            ms_per_solver_iteration: (solver_ms > 0.0).then(|| solver_ms / iterations.max(1.0)),
            neighbour_updates_per_s: s.fluid_particles as f64 * passes / (ms_per_step * 1e-3),
            bytes_per_particle: mem.fluid_bytes_per_particle,
            stage_ms_per_step: s
                .stage_ms
                .iter()
                .map(|(k, v)| (k.clone(), v / steps))
                .collect(),
        });
    }
    Ok(rows)
}

/// The rows as a markdown table.
pub fn table(rows: &[BenchRow], adapter: &str) -> String {
    let mut t = format!("adapter: {adapter}\n\n");
    t.push_str("| R (m) | fluid | boundary | steps | ms/step | ms/step/1k | pressure it. | divergence it. | ms/solver it. | nbr updates/s | B/particle |\n");
    t.push_str("|---|---|---|---|---|---|---|---|---|---|---|\n");
    for r in rows {
        t.push_str(&format!(
            "| {} | {} | {} | {} | {:.1} | {:.2} | {:.2} | {:.2} | {} | {:.2e} | {} |\n",
            r.radius,
            r.particles,
            r.boundary_particles,
            r.steps,
            r.ms_per_step,
            r.ms_per_step / (r.particles as f64 / 1000.0),
            r.pressure_iterations,
            r.divergence_iterations,
            r.ms_per_solver_iteration
                .map_or("n/a".into(), |v| format!("{v:.2}")),
            r.neighbour_updates_per_s,
            r.bytes_per_particle
        ));
    }
    if let Some(first) = rows.first() {
        t.push_str("\nGPU ms per step by stage (timestamp queries):\n\n| R (m) |");
        for k in first.stage_ms_per_step.keys() {
            t.push_str(&format!(" {k} |"));
        }
        t.push_str("\n|---|");
        t.push_str(&"---|".repeat(first.stage_ms_per_step.len()));
        t.push('\n');
        for r in rows {
            t.push_str(&format!("| {} |", r.radius));
            for v in r.stage_ms_per_step.values() {
                t.push_str(&format!(" {v:.2} |"));
            }
            t.push('\n');
        }
    }
    t
}

/// The radii and simulated time of `smelt bench scaling`: full, and --quick.
pub const SCALING_RADII: [f64; 5] = [0.04, 0.032, 0.025, 0.02, 0.016];
pub const QUICK_SCALING_RADII: [f64; 3] = [0.06, 0.05, 0.04];
pub const SCALING_UNTIL: f64 = 0.3;
pub const QUICK_SCALING_UNTIL: f64 = 0.02;

/// The fitted growth of the cost per step with the fluid particle count: ms/step = a N^b.
pub fn growth(rows: &[BenchRow]) -> (f64, f64) {
    let points: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r.particles as f64, r.ms_per_step))
        .collect();
    fit::power_law(&points)
}

/// Writes scaling.csv, scaling.png (ms/step and particle updates/s against N, with the fitted
/// exponent) and stages.png (GPU ms per step by stage) into `out`.
pub fn write_scaling(out: &Path, rows: &[BenchRow], adapter: &str) -> Result<Vec<PathBuf>, Error> {
    let (b, a) = growth(rows);
    let mut csv = format!(
        "# ms_per_step = {a:.4e} N^{b:.3} (least squares in log-log)\n{}\n",
        "radius_m,particles,steps,ms_per_step,particle_updates_per_s,pressure_iterations,divergence_iterations"
    );
    for r in rows {
        writeln!(
            csv,
            "{},{},{},{:.3},{:.4e},{:.3},{:.3}",
            r.radius,
            r.particles,
            r.steps,
            r.ms_per_step,
            r.neighbour_updates_per_s,
            r.pressure_iterations,
            r.divergence_iterations
        )
        .expect("write to a String");
    }
    let csv_path = out.join("scaling.csv");
    crate::output::write_atomic(&csv_path, csv.as_bytes())?;
    let n_lo = rows
        .iter()
        .map(|r| r.particles as f64)
        .fold(f64::INFINITY, f64::min);
    let n_hi = rows.iter().map(|r| r.particles as f64).fold(0.0, f64::max);
    let series = [
        chart::Series {
            label: "ms per step".into(),
            points: rows
                .iter()
                .map(|r| (r.particles as f64, r.ms_per_step))
                .collect(),
        },
        chart::Series {
            label: format!("fit: N^{b:.2}"),
            points: vec![(n_lo, a * n_lo.powf(b)), (n_hi, a * n_hi.powf(b))],
        },
    ];
    let mut written = vec![csv_path];
    let chart = chart::lines(
        &format!("3D dam break: ms per step against particles, fit ms = {a:.3e} N^{b:.3}"),
        adapter,
        chart::Axis {
            label: "fluid particles N",
            log: true,
        },
        chart::Axis {
            label: "ms per step",
            log: true,
        },
        &series,
        &[],
    );
    written.extend(chart.write(&out.join("scaling.png"))?);
    let updates = [chart::Series {
        label: "particle updates/s".into(),
        points: rows
            .iter()
            .map(|r| (r.particles as f64, r.neighbour_updates_per_s))
            .collect(),
    }];
    let chart = chart::lines(
        "3D dam break: neighbour-pass particle updates per second",
        adapter,
        chart::Axis {
            label: "fluid particles N",
            log: true,
        },
        chart::Axis {
            label: "particle updates per s",
            log: true,
        },
        &updates,
        &[],
    );
    written.extend(chart.write(&out.join("scaling_updates.png"))?);
    written.extend(write_stages(out, rows, adapter)?);
    Ok(written)
}

/// stages.png and stages.svg: GPU ms per step by stage, one stacked bar per size.
pub fn write_stages(out: &Path, rows: &[BenchRow], adapter: &str) -> Result<Vec<PathBuf>, Error> {
    let bars: Vec<(String, Vec<(String, f64)>)> = rows
        .iter()
        .map(|r| {
            (
                format!("{}k", (r.particles as f64 / 1000.0).round()),
                r.stage_ms_per_step
                    .iter()
                    .map(|(k, v)| (k.clone(), *v))
                    .collect(),
            )
        })
        .collect();
    let chart = chart::stacked_bars(
        "3D dam break: GPU ms per step by stage (timestamp queries)",
        adapter,
        "ms per step",
        &bars,
    );
    Ok(chart.write(&out.join("stages.png"))?)
}

/// Timing of offscreen pictures: `particles` spheres at random in a unit cube.
#[derive(Clone, Debug, serde::Serialize)]
pub struct RenderBench {
    pub particles: u32,
    pub width: u32,
    pub height: u32,
    pub supersample: u32,
    /// Particles drawn after occlusion culling (the others are hidden).
    pub drawn: u32,
    /// Cull, draw, resolve and read back the pixels, then colour bar and text (ms per picture).
    pub ms_per_picture: f64,
    /// The same, plus encoding the PNG (ms per picture).
    pub ms_per_png: f64,
    /// The same as ms_per_picture with every particle drawn (culling off).
    pub ms_per_picture_unculled: f64,
}

/// Renders `repeats` pictures of `particles` random spheres at width x height.
pub fn render(
    ctx: &GpuContext,
    particles: u32,
    size: [u32; 2],
    supersample: u32,
    repeats: u32,
) -> Result<RenderBench, Error> {
    use crate::render::{encode_png, picture, Renderer, SetKind};
    let settings = crate::scene::Render {
        size,
        supersample,
        ..Default::default()
    };
    let (lo, hi) = (glam::DVec3::ZERO, glam::DVec3::ONE);
    let mut r = Renderer::new(ctx, &settings, 3, lo, hi)?;
    // a fixed linear congruential sequence: the same particles on every run
    let mut seed = 12345u64;
    let mut next = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 40) as f32 / (1u64 << 24) as f32
    };
    // the spacing of a lattice of that many particles in the cube
    let radius = 0.5 / (particles as f32).cbrt();
    let pos: Vec<[f32; 3]> = (0..particles).map(|_| [next(), next(), next()]).collect();
    let values: Vec<[f32; 2]> = pos.iter().map(|p| [p[1], radius]).collect();
    let set = r.upload(ctx, SetKind::Fluid, &pos, &values);
    // one picture to warm up (pipeline compilation on first use)
    picture(ctx, &mut r, &set, None, None, 0.0)?;
    let drawn = r.drawn(ctx, &set)?;
    let time = |r: &mut Renderer, png: bool| -> Result<f64, Error> {
        let t = std::time::Instant::now();
        for _ in 0..repeats {
            let img = picture(ctx, r, &set, None, None, 0.0)?;
            if png {
                encode_png(&img).expect("PNG into memory");
            }
        }
        Ok(t.elapsed().as_secs_f64() * 1e3 / repeats as f64)
    };
    let ms_per_picture = time(&mut r, false)?;
    let ms_per_png = time(&mut r, true)?;
    r.culling = false;
    let ms_per_picture_unculled = time(&mut r, false)?;
    Ok(RenderBench {
        particles,
        width: size[0],
        height: size[1],
        supersample: settings.supersample,
        drawn,
        ms_per_picture,
        ms_per_png,
        ms_per_picture_unculled,
    })
}
