//! Shared test helpers: the adapter (tests skip with a visible reason when there is none) and
//! scenes written from text (built with `case::Case`).
#![allow(dead_code)]

pub mod case;

use smelt::gpu::{AdapterChoice, GpuContext};
use smelt::run::{run, RunOptions, RunSummary};
use smelt::scene::Setup;
use std::path::{Path, PathBuf};

/// The adapter for GPU tests; None (and a printed reason) when the machine has none.
pub fn gpu() -> Option<GpuContext> {
    let choice = AdapterChoice::from_env().unwrap_or_default();
    match GpuContext::new(choice) {
        Ok(ctx) => Some(ctx),
        Err(e) => {
            eprintln!("SKIPPED: no adapter for GPU tests: {e}");
            if std::env::var("SMELT_REQUIRE_GPU").is_ok() {
                panic!("SMELT_REQUIRE_GPU is set but no adapter is available: {e}");
            }
            None
        }
    }
}

/// Writes `text` as a scene file in a fresh temporary folder and returns its path.
pub fn scene_file(name: &str, text: &str) -> PathBuf {
    let dir = temp_dir(name);
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

pub fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("smelt-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Options of a run into `out` that prints nothing, the rest at their defaults (change
/// fields with `RunOptions { until: Some(t), ..quiet_run(&out) }`).
pub fn quiet_run(out: &Path) -> RunOptions {
    RunOptions {
        out: out.to_path_buf(),
        quiet: true,
        ..Default::default()
    }
}

/// Runs `setup` quietly to its end time into a fresh temporary folder `name`; returns it and
/// the run's summary.
pub fn run_to_end(ctx: &GpuContext, setup: &Setup, name: &str) -> (PathBuf, RunSummary) {
    let out = temp_dir(name);
    let summary = run(ctx, setup, &quiet_run(&out)).unwrap();
    (out, summary)
}

/// Runs `setup` into `out` until `stop` (s), then resumes it from its last checkpoint to `end`
/// (s; None: the scene's end time): the resumed run's summary.
pub fn stop_and_resume(
    ctx: &GpuContext,
    setup: &Setup,
    out: &Path,
    stop: f64,
    end: Option<f64>,
) -> RunSummary {
    let opts = |until: Option<f64>, resume: bool| RunOptions {
        until,
        resume,
        ..quiet_run(out)
    };
    run(ctx, setup, &opts(Some(stop), false)).unwrap();
    run(ctx, setup, &opts(end, true)).unwrap()
}

pub fn repo_file(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// The largest difference of one channel between two pictures of the same size (levels).
pub fn worst_level(a: &image::RgbaImage, b: &image::RgbaImage) -> i32 {
    assert_eq!(
        a.dimensions(),
        b.dimensions(),
        "pictures of different sizes"
    );
    a.pixels()
        .zip(b.pixels())
        .flat_map(|(p, q)| (0..4).map(move |c| (p.0[c] as i32 - q.0[c] as i32).abs()))
        .max()
        .unwrap_or(0)
}

/// Small deterministic generator (xorshift64*), so the tests need no extra crate.
pub struct Rng(pub u64);

impl Rng {
    /// Uniform in [0, 1).
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545F4914F6CDD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

impl Rng {
    /// Components uniform in [-0.5, 0.5) m/s (z = 0 in 2D).
    pub fn velocity(&mut self, dim: u32) -> glam::DVec3 {
        glam::DVec3::new(
            self.next() - 0.5,
            self.next() - 0.5,
            if dim == 3 { self.next() - 0.5 } else { 0.0 },
        )
    }
}

/// Random velocities (Rng::velocity) for every particle.
pub fn random_velocities(v: &mut [glam::DVec3], rng: &mut Rng, dim: u32) {
    for v in v {
        *v = rng.velocity(dim);
    }
}

/// Writes random support radii in [0.8 h, setup.support_max] into pos.w with the setup's
/// positions (volume contraction: each particle its own rest density, contracted below the
/// sampled one and expanded above it), before `prepare`.
pub fn random_radii(
    ctx: &smelt::gpu::GpuContext,
    sim: &smelt::sim::Simulation,
    setup: &smelt::scene::Setup,
    rng: &mut Rng,
) {
    let pos: Vec<[f32; 4]> = setup
        .fluid_positions
        .iter()
        .map(|p| {
            let low = 0.8 * setup.h;
            let h = low + rng.next() * (setup.support_max - low);
            [p.x as f32, p.y as f32, p.z as f32, h as f32]
        })
        .collect();
    ctx.queue.write_buffer(
        sim.fields.buffer(smelt::sim::state::POS),
        0,
        bytemuck::cast_slice(&pos),
    );
}

/// Moves every particle by up to `size` / 2 (m) along each axis of the scene's plane or space.
pub fn jitter(x: &mut [glam::DVec3], rng: &mut Rng, dim: u32, size: f64) {
    for p in x {
        let z = if dim == 3 { rng.next() - 0.5 } else { 0.0 };
        *p += glam::DVec3::new(rng.next() - 0.5, rng.next() - 0.5, z) * size;
    }
}

/// The Jeske 2023 cohesion's coefficient for surface tension `gamma` (N/m) in a scene.
pub fn jeske_sigma(setup: &Setup, gamma: f64) -> f64 {
    let kernel = smelt::cpu::kernel::Kernel::new(setup.h, setup.dim);
    let volume = setup.mass / setup.rest_density;
    smelt::cpu::jeske2023::coefficient(gamma, &kernel, setup.radius, volume, setup.dim)
}

/// A fluid field of f32 scalars, in slot order, as f64.
pub fn scalars(sim: &mut smelt::sim::Simulation, name: &str) -> Vec<f64> {
    let values: Vec<f32> = sim.read_field(name).unwrap();
    values.iter().map(|&v| v as f64).collect()
}

/// A point of f32 components as f64.
pub fn d3(p: &[f32]) -> glam::DVec3 {
    glam::DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)
}

/// Of the largest entry of `want`: the largest difference of `got` from it, and that entry.
pub fn worst(got: &[glam::DVec3], want: &[glam::DVec3]) -> (f64, f64) {
    let largest = want.iter().fold(0.0f64, |m, w| m.max(w.length()));
    let diff = got
        .iter()
        .zip(want)
        .fold(0.0f64, |m, (g, w)| m.max((*g - *w).length()));
    (diff / largest, largest)
}

/// The xyz of GPU vectors, in f64.
pub fn vectors(v: &[[f32; 4]]) -> Vec<glam::DVec3> {
    v.iter().map(|v| d3(v)).collect()
}
