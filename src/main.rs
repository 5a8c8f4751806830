//! The `smelt` command line: run | check | render | info | bench.

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use smelt::error::GpuError;
use smelt::gpu::{context, AdapterChoice, GpuContext};
use smelt::run::{run, RunOptions};
use smelt::scene;
use smelt::sim::MemoryEstimate;
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "smelt",
    version,
    about = "GPU SPH for melt flow and solidification"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(clap::Args, Clone)]
struct AdapterArg {
    /// auto: a GPU if there is one, else the software adapter; default from SMELT_ADAPTER.
    #[arg(long, value_enum)]
    adapter: Option<AdapterChoice>,
}

impl AdapterArg {
    fn context(&self) -> Result<GpuContext> {
        let choice = match self.adapter {
            Some(c) => c,
            None => AdapterChoice::from_env()?,
        };
        Ok(GpuContext::new(choice)?)
    }
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene and write stats.csv, probes.csv, frames/ and run.json into --out.
    Run {
        scene: PathBuf,
        /// Output folder. Default: out/<scene name>.
        #[arg(long)]
        out: Option<PathBuf>,
        /// End time instead of the scene's end_time (s, > 0). The run stops after the first
        /// step that reaches it (the last step is not shortened).
        #[arg(long, value_parser = positive_time)]
        until: Option<f64>,
        /// Continue from the checkpoint in --out.
        #[arg(long)]
        resume: bool,
        /// Override a scene value by its dotted path, e.g. --set particle_radius=0.016.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// No progress output.
        #[arg(long)]
        quiet: bool,
        /// Write a PNG picture beside every frame (the scene's [render] table), drawn from the
        /// GPU buffers.
        #[arg(long)]
        render: bool,
        #[command(flatten)]
        adapter: AdapterArg,
    },
    /// Render a run's saved frames to PNG, with another field, range or camera if asked.
    Render(RenderArgs),
    /// Validate a scene and print the resolved parameters without running it.
    Check {
        scene: PathBuf,
        /// Override a scene value by its dotted path, e.g. --set particle_radius=0.016.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        #[command(flatten)]
        adapter: AdapterArg,
    },
    /// List the adapters wgpu can see and their limits.
    Info,
    /// Run the reference 3D dam break at three sizes and print the speed figures; or a suite:
    /// accuracy, scaling, stability, pairs, or all of them.
    Bench {
        #[command(subcommand)]
        suite: Option<BenchSuite>,
        #[arg(long, default_value = "scenes/bench/dam_break_3d.toml")]
        scene: PathBuf,
        /// Particle radii (m), separated by commas: `--radii 0.025,0.016`.
        #[arg(long, value_delimiter = ',', value_parser = positive_radius, default_values_t = vec![0.025, 0.016, 0.0125])]
        radii: Vec<f64>,
        /// Simulated time per size (s, > 0). Default: the scene's end_time.
        #[arg(long, value_parser = positive_time)]
        until: Option<f64>,
        /// Folder for the runs' outputs and bench.json.
        #[arg(long, default_value = "out/bench")]
        out: PathBuf,
        /// Time offscreen pictures of this many particles at 1920x1080 (supersampling 1x1 and
        /// 2x2) instead.
        #[arg(long, value_name = "PARTICLES")]
        render: Option<u32>,
        #[command(flatten)]
        adapter: AdapterArg,
    },
}

#[derive(Subcommand)]
enum BenchSuite {
    /// Each validation case over a ladder of resolutions and solver tolerances: its error
    /// against the reference, and the cost. Writes accuracy.csv, accuracy_<case>.png, accuracy.md.
    Accuracy {
        /// Cases by name (default: all): hydrostatic_2d, hydrostatic_3d, dam_break_2d,
        /// semi_infinite_conduction_2d, stefan_2d.
        cases: Vec<String>,
        #[command(flatten)]
        common: SuiteArgs,
    },
    /// The 3D dam break over particle counts: ms/step and particle updates/s against N with
    /// the fitted growth exponent, GPU ms per stage. Writes scaling.csv and charts.
    Scaling {
        #[arg(long, default_value = "scenes/bench/dam_break_3d.toml")]
        scene: PathBuf,
        #[command(flatten)]
        common: SuiteArgs,
    },
    /// The registered stability sweeps (method x parameter x fixed dt): a stable/unstable map
    /// per method. Writes stability.csv and stability_<sweep>_<n>.png.
    Stability {
        /// Sweeps by name (default: all): viscosity, heat, pressure.
        sweeps: Vec<String>,
        #[command(flatten)]
        common: SuiteArgs,
    },
    /// One pass over the neighbours (a DFSPH Jacobi-type sum, 8000 particles on a jittered
    /// lattice, 1000 with --quick) read five ways: per-particle lists, indices only, vec4 lists, union lists per
    /// 8 particles, textures; each checked against a CPU sum. Writes pairs.csv and pairs.md.
    Pairs {
        #[command(flatten)]
        common: SuiteArgs,
    },
    /// accuracy, scaling, stability and pairs in turn, into DIR/accuracy, DIR/scaling,
    /// DIR/stability, DIR/pairs (the README's figures: `smelt bench all --out benches/results`).
    All {
        #[arg(long, default_value = "scenes/bench/dam_break_3d.toml")]
        scene: PathBuf,
        #[command(flatten)]
        common: SuiteArgs,
    },
}

#[derive(clap::Args, Clone)]
struct SuiteArgs {
    /// Sizes for a quick check (CI): coarse, short, few runs. The README's figures come from
    /// the full mode.
    #[arg(long)]
    quick: bool,
    /// Folder for the results (CSV, charts, summary); the runs go to its runs/. Default:
    /// out/bench/<suite>.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Where the validation cases' scenes and reference data are.
    #[arg(long, default_value = "scenes/validation")]
    cases_dir: PathBuf,
    #[command(flatten)]
    adapter: AdapterArg,
}

impl SuiteArgs {
    fn out(&self, suite: &str) -> Result<PathBuf> {
        let out = self
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("out/bench").join(suite));
        std::fs::create_dir_all(&out)
            .with_context(|| format!("cannot create {}", out.display()))?;
        Ok(out)
    }
}

/// Picks registered entries by name (all when none are named).
fn pick<'a, T>(
    all: &'a [T],
    names: &[String],
    name: fn(&T) -> &str,
    what: &str,
) -> Result<Vec<&'a T>> {
    if names.is_empty() {
        return Ok(all.iter().collect());
    }
    names
        .iter()
        .map(|n| {
            all.iter().find(|c| name(c) == n).ok_or_else(|| {
                let known: Vec<&str> = all.iter().map(name).collect();
                anyhow::anyhow!("no {what} `{n}`; known: {}", known.join(", "))
            })
        })
        .collect()
}

fn bench_suite(suite: BenchSuite) -> Result<()> {
    use smelt::bench::{self, accuracy, stability};
    let mut written = Vec::new();
    match suite {
        BenchSuite::Accuracy { cases, common } => {
            let picked = pick(accuracy::CASES, &cases, |c| c.name, "case")?;
            let ctx = common.adapter.context()?;
            let out = common.out("accuracy")?;
            let mut rows = Vec::new();
            for case in picked {
                eprintln!("accuracy: {} ...", case.name);
                rows.extend(accuracy::run_case(
                    &ctx,
                    &common.cases_dir,
                    case,
                    common.quick,
                    &out,
                )?);
            }
            written.extend(accuracy::write(&out, &rows, &ctx.describe())?);
        }
        BenchSuite::Scaling { scene, common } => {
            let ctx = common.adapter.context()?;
            let out = common.out("scaling")?;
            let (radii, until) = if common.quick {
                (&bench::QUICK_SCALING_RADII[..], bench::QUICK_SCALING_UNTIL)
            } else {
                (&bench::SCALING_RADII[..], bench::SCALING_UNTIL)
            };
            let rows = bench::dam_break(&ctx, &scene, radii, Some(until), &out.join("runs"))?;
            let (b, _) = bench::growth(&rows);
            println!("{}", bench::table(&rows, &ctx.describe()));
            println!("ms per step grows as N^{b:.3}");
            written.extend(bench::write_scaling(&out, &rows, &ctx.describe())?);
        }
        BenchSuite::All { scene, common } => {
            let root = common
                .out
                .clone()
                .unwrap_or_else(|| PathBuf::from("out/bench"));
            let inside = |name: &str| SuiteArgs {
                out: Some(root.join(name)),
                ..common.clone()
            };
            bench_suite(BenchSuite::Accuracy {
                cases: Vec::new(),
                common: inside("accuracy"),
            })?;
            bench_suite(BenchSuite::Scaling {
                scene,
                common: inside("scaling"),
            })?;
            bench_suite(BenchSuite::Stability {
                sweeps: Vec::new(),
                common: inside("stability"),
            })?;
            bench_suite(BenchSuite::Pairs {
                common: inside("pairs"),
            })?;
        }
        BenchSuite::Pairs { common } => {
            use smelt::bench::pairs;
            let ctx = common.adapter.context()?;
            let out = common.out("pairs")?;
            // 10^3 or 20^3 particles, 3 or 15 timed submissions of 20 passes
            let (side, repeats) = if common.quick { (10, 3) } else { (20, 15) };
            let rows = pairs::run(&ctx, side, repeats)?;
            println!("{}", pairs::table(&rows, &ctx.describe()));
            written.extend(pairs::write(&out, &rows, &ctx.describe())?);
            if let Some(bad) = rows.iter().find(|r| r.max_error > pairs::TOLERANCE) {
                anyhow::bail!(
                    "bench pairs: variant {} deviates from the CPU sum by {:.2e} (tolerance {:.0e})",
                    bad.variant,
                    bad.max_error,
                    pairs::TOLERANCE
                );
            }
        }
        BenchSuite::Stability { sweeps, common } => {
            let picked = pick(stability::SWEEPS, &sweeps, |s| s.name, "sweep")?;
            let ctx = common.adapter.context()?;
            let out = common.out("stability")?;
            let mut rows = Vec::new();
            for sweep in picked {
                eprintln!("stability: {} ...", sweep.name);
                rows.extend(stability::run_sweep(
                    &ctx,
                    &common.cases_dir,
                    sweep,
                    common.quick,
                    &out,
                )?);
            }
            written.extend(stability::write(&out, &rows, &ctx.describe())?);
        }
    }
    for w in written {
        println!("{}", w.display());
    }
    Ok(())
}

#[derive(clap::Args)]
#[command(group(clap::ArgGroup::new("sequence").args(["montage", "gif"])))]
struct RenderArgs {
    /// Run folders (several with --montage).
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    /// Frame index: 0 is the first, -1 (the default) the last.
    #[arg(long, allow_hyphen_values = true, conflicts_with_all = ["all", "montage", "gif"])]
    frame: Option<i64>,
    /// Every frame, into the --out folder.
    #[arg(long, conflicts_with_all = ["montage", "gif"])]
    all: bool,
    /// velocity | pressure | density | temperature | liquid_fraction (default: the scene's
    /// render.field).
    #[arg(long)]
    field: Option<String>,
    /// viridis | inferno | coolwarm.
    #[arg(long)]
    colormap: Option<String>,
    /// Colour range MIN:MAX in the field's unit.
    #[arg(long, value_name = "MIN:MAX", allow_hyphen_values = true)]
    range: Option<String>,
    /// A camera value, e.g. --camera position=4,3,5 --camera target=1,0.5,0.5 (keys: position,
    /// target, up, fov_deg, extent).
    #[arg(long, value_name = "KEY=VALUE")]
    camera: Vec<String>,
    /// Picture size WxH (pixels).
    #[arg(long, value_name = "WxH")]
    size: Option<String>,
    /// Output PNG (a folder with --all). Default: DIR/render/.
    #[arg(long)]
    out: Option<PathBuf>,
    /// One picture of several frames or runs side by side, labelled.
    #[arg(long)]
    montage: bool,
    /// Frame indices for --montage (default: the last frame of each run) or --gif (default: all).
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        requires = "sequence"
    )]
    frames: Vec<i64>,
    /// Montage columns. Default: about square.
    #[arg(long, requires = "montage")]
    columns: Option<u32>,
    /// An animated GIF of every frame (or of --frames), looping. Default file: DIR/render/run.gif.
    #[arg(long)]
    gif: bool,
    /// GIF frames per second (1 to 100).
    #[arg(long, default_value_t = 10.0)]
    fps: f64,
    /// Any render value by its path, e.g. --set render.clip.normal=[0,0,1].
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    #[command(flatten)]
    adapter: AdapterArg,
}

impl RenderArgs {
    /// The flags as `render.*` assignments, checked with the scene.
    fn overrides(&self) -> Result<Vec<String>> {
        let mut o = Vec::new();
        if let Some(f) = &self.field {
            o.push(format!("render.field=\"{f}\""));
        }
        if let Some(c) = &self.colormap {
            o.push(format!("render.colormap=\"{c}\""));
        }
        if let Some(r) = &self.range {
            let (lo, hi) = r
                .split_once(':')
                .with_context(|| format!("--range {r}: expected MIN:MAX"))?;
            o.push(format!("render.range=[{lo}, {hi}]"));
        }
        if let Some(sz) = &self.size {
            let (w, h) = sz
                .split_once(['x', 'X'])
                .with_context(|| format!("--size {sz}: expected WxH, e.g. 1920x1080"))?;
            o.push(format!("render.size=[{w}, {h}]"));
        }
        for c in &self.camera {
            let (k, v) = c
                .split_once('=')
                .with_context(|| format!("--camera {c}: expected KEY=VALUE"))?;
            let value = if v.contains(',') {
                format!("[{v}]")
            } else {
                v.to_string()
            };
            o.push(format!("render.camera.{k}={value}"));
        }
        o.extend(self.set.iter().cloned());
        Ok(o)
    }
}

/// A frame index (negative from the end) into `n` frames.
fn frame_index(i: i64, n: usize, dir: &std::path::Path) -> Result<usize> {
    let k = if i < 0 { n as i64 + i } else { i };
    if k < 0 || k >= n as i64 {
        anyhow::bail!(
            "{}: frame {i} does not exist (the run has {n} frames, 0..{})",
            dir.display(),
            n - 1
        );
    }
    Ok(k as usize)
}

fn render_command(a: RenderArgs) -> Result<()> {
    use smelt::render::{montage, write_png, SavedRun};
    let overrides = a.overrides()?;
    let ctx = a.adapter.context()?;
    let runs = a
        .dirs
        .iter()
        .map(|d| SavedRun::open(d, &overrides))
        .collect::<Result<Vec<_>, _>>()?;
    let default_dir = a.dirs[0].join("render");
    let mut written = Vec::new();
    if a.gif {
        if runs.len() > 1 {
            anyhow::bail!("--gif takes one run folder");
        }
        if !(1.0..=100.0).contains(&a.fps) {
            anyhow::bail!("--fps {}: give 1 to 100 frames per second", a.fps);
        }
        let run = &runs[0];
        let mut renderer = run.renderer(&ctx)?;
        let boundary = run.boundary(&ctx, &renderer)?;
        let picks: Vec<usize> = if a.frames.is_empty() {
            (0..run.frames.len()).collect()
        } else {
            a.frames
                .iter()
                .map(|&i| frame_index(i, run.frames.len(), &run.dir))
                .collect::<Result<_>>()?
        };
        let out = a.out.clone().unwrap_or(default_dir.join("run.gif"));
        create_parent(&out)?;
        let pictures = picks
            .into_iter()
            .map(|k| run.render(&ctx, &mut renderer, boundary.as_ref(), k));
        smelt::render::write_gif(&out, a.fps, pictures)?;
        written.push(out);
    } else if a.montage {
        let mut tiles = Vec::new();
        for run in &runs {
            let mut renderer = run.renderer(&ctx)?;
            let boundary = run.boundary(&ctx, &renderer)?;
            let picks = if a.frames.is_empty() {
                vec![-1]
            } else {
                a.frames.clone()
            };
            for i in picks {
                let k = frame_index(i, run.frames.len(), &run.dir)?;
                let img = run.render(&ctx, &mut renderer, boundary.as_ref(), k)?;
                let name = run
                    .dir
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default();
                // each picture carries its time already (render::finish)
                tiles.push((img, name));
            }
        }
        let columns = a
            .columns
            .unwrap_or((tiles.len() as f64).sqrt().ceil() as u32);
        let img = montage(&tiles, columns, runs[0].scene.render.background);
        let out = a.out.clone().unwrap_or(default_dir.join("montage.png"));
        create_parent(&out)?;
        write_png(&out, &img)?;
        written.push(out);
    } else {
        if runs.len() > 1 {
            anyhow::bail!("several run folders need --montage");
        }
        let run = &runs[0];
        let mut renderer = run.renderer(&ctx)?;
        let boundary = run.boundary(&ctx, &renderer)?;
        let picks: Vec<usize> = if a.all {
            (0..run.frames.len()).collect()
        } else {
            vec![frame_index(
                a.frame.unwrap_or(-1),
                run.frames.len(),
                &run.dir,
            )?]
        };
        for k in picks {
            let img = run.render(&ctx, &mut renderer, boundary.as_ref(), k)?;
            let file = run.frames[k].1.replace(".vtp", ".png");
            let out = match (&a.out, a.all) {
                (Some(dir), true) => dir.join(&file),
                (Some(f), false) => f.clone(),
                (None, _) => default_dir.join(&file),
            };
            create_parent(&out)?;
            write_png(&out, &img)?;
            written.push(out);
        }
    }
    for w in &written {
        println!("{}", w.display());
    }
    Ok(())
}

fn create_parent(path: &std::path::Path) -> Result<()> {
    if let Some(p) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(p).with_context(|| format!("cannot create {}", p.display()))?;
    }
    Ok(())
}

fn main() {
    if let Err(e) = real_main() {
        eprintln!("smelt: error: {e:#}");
        std::process::exit(1);
    }
}

/// A finite number above 0 on the command line, in the unit named.
fn positive(s: &str, unit: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(v) => Err(format!("must be finite and above 0 {unit} (got {v})")),
        Err(e) => Err(format!("not a number ({unit}): {e}")),
    }
}

/// A simulated time (s).
fn positive_time(s: &str) -> Result<f64, String> {
    positive(s, "s")
}

/// A particle radius (m).
fn positive_radius(s: &str) -> Result<f64, String> {
    positive(s, "m")
}

fn real_main() -> Result<()> {
    match Cli::parse().command {
        Command::Run {
            scene,
            out,
            until,
            resume,
            set,
            quiet,
            render,
            adapter,
        } => {
            let setup = scene::load(&scene, &set)?;
            for w in scene::warnings(&setup) {
                eprintln!("smelt: warning: {w}");
            }
            let out = out.unwrap_or_else(|| PathBuf::from("out").join(&setup.scene.name));
            if resume {
                // before the adapter starts: nothing to resume is said at once
                smelt::run::resume_checkpoint(&out)?;
            }
            let ctx = adapter.context()?;
            if !quiet {
                eprintln!(
                    "smelt: {} on {}: {} fluid + {} boundary particles, until t = {} s -> {}",
                    setup.scene.name,
                    ctx.describe(),
                    setup.fluid_positions.len(),
                    setup.boundary_positions.len(),
                    until.unwrap_or(setup.scene.end_time),
                    out.display()
                );
            }
            let opts = RunOptions {
                out: out.clone(),
                until,
                resume,
                quiet,
                overrides: set,
                render,
            };
            let s = match run(&ctx, &setup, &opts) {
                Ok(s) => s,
                // an unstable run has written its outputs up to the last good state
                Err(e @ smelt::error::Error::Sim(_)) => {
                    return Err(e)
                        .with_context(|| format!("run stopped; outputs kept in {}", out.display()))
                }
                Err(e) => return Err(e.into()),
            };
            if !quiet {
                eprintln!(
                    "smelt: done: {} steps to t = {:.4} s in {:.1} s ({:.1} ms/step, {:.2} pressure + {:.2} divergence iterations/step)",
                    s.steps,
                    s.time,
                    s.wall_s,
                    s.wall_s * 1e3 / s.steps.max(1) as f64,
                    s.mean_pressure_iterations,
                    s.mean_divergence_iterations
                );
            }
        }
        Command::Check {
            scene,
            set,
            adapter,
        } => {
            let setup = scene::load(&scene, &set)?;
            print_check(&setup);
            for w in scene::warnings(&setup) {
                println!("warning:            {w}");
            }
            match adapter.context() {
                Ok(ctx) => {
                    // build the simulation's buffers once: proves the scene fits the adapter
                    smelt::sim::Simulation::new(&ctx, &setup)?;
                    println!("fits the adapter:   {}", ctx.describe());
                }
                // no adapter on this machine: the scene itself was still checked
                Err(e) if matches!(e.downcast_ref(), Some(GpuError::NoAdapter { .. })) => {
                    println!("adapter check:      skipped ({e})")
                }
                Err(e) => return Err(e),
            }
        }
        Command::Render(args) => render_command(args)?,
        Command::Info => {
            let adapters = context::list_adapters();
            if adapters.is_empty() {
                println!("no adapters; install a Vulkan driver or mesa-vulkan-drivers (software)");
            }
            for a in adapters {
                let i = a.get_info();
                let l = a.limits();
                println!(
                    "{} ({:?}, {:?}), driver {} {}",
                    i.name, i.backend, i.device_type, i.driver, i.driver_info
                );
                println!(
                    "  max_storage_buffer_binding_size {} MiB, max_buffer_size {} MiB, storage buffers/stage {}, \
                     workgroups/dim {}, invocations/workgroup {}, timestamps {}, early depth test {}",
                    l.max_storage_buffer_binding_size >> 20,
                    l.max_buffer_size >> 20,
                    l.max_storage_buffers_per_shader_stage,
                    l.max_compute_workgroups_per_dimension,
                    l.max_compute_invocations_per_workgroup,
                    a.features().contains(wgpu::Features::TIMESTAMP_QUERY),
                    a.features().contains(wgpu::Features::SHADER_EARLY_DEPTH_TEST)
                );
            }
        }
        Command::Bench {
            suite: Some(suite), ..
        } => bench_suite(suite)?,
        Command::Bench {
            suite: None,
            scene,
            radii,
            until,
            out,
            render,
            adapter,
        } => {
            let ctx = adapter.context()?;
            if let Some(n) = render {
                for ss in [1, 2] {
                    let b = smelt::bench::render(&ctx, n, [1920, 1080], ss, 5)?;
                    println!(
                        "{} particles at {}x{} (supersampling {ss}x{ss}) on {}: {:.0} ms per picture, \
                         {:.0} ms with PNG encoding; {} drawn after culling \
                         ({:.0} ms per picture with all drawn)",
                        b.particles,
                        b.width,
                        b.height,
                        ctx.describe(),
                        b.ms_per_picture,
                        b.ms_per_png,
                        b.drawn,
                        b.ms_per_picture_unculled
                    );
                }
                return Ok(());
            }
            let rows = smelt::bench::dam_break(&ctx, &scene, &radii, until, &out)?;
            println!("{}", smelt::bench::table(&rows, &ctx.describe()));
            let json = serde_json::json!({ "adapter": ctx.describe(), "rows": rows });
            std::fs::write(out.join("bench.json"), serde_json::to_string_pretty(&json)?)?;
            let stages = smelt::bench::write_stages(&out, &rows, &ctx.describe())?;
            println!("{}", stages.display());
        }
    }
    Ok(())
}

fn print_check(s: &scene::Setup) {
    let sc = &s.scene;
    let cells: u32 = s.grid_dims.iter().product();
    let mem = MemoryEstimate::new(
        s.fluid_positions.len() as u64,
        s.boundary_positions.len() as u64,
        cells as u64,
        sc.neighbours.capacity,
        smelt::sim::step::stage_bytes_per_particle(s),
    );
    let dt_cfl = match s.initial_cfl_dt() {
        Some(dt) => format!("{dt:.3e} s"),
        None => "no bound, the fluid starts at rest".into(),
    };
    println!("scene:              {} ({})", sc.name, s.file.display());
    println!("dimension:          {}", s.dim);
    println!(
        "fluid particles:    {} in {} {}",
        s.fluid_positions.len(),
        s.bodies.len(),
        if s.bodies.len() == 1 {
            "body"
        } else {
            "bodies"
        }
    );
    println!("boundary particles: {}", s.boundary_positions.len());
    for b in &sc.boundaries {
        let (spacing, offset) = (b.spacing.unwrap_or(f64::NAN), b.offset.unwrap_or(f64::NAN));
        println!(
            "  {}: spacing {spacing:.4e} m, layer {offset:.4e} m ({:.3} R) behind the surface, {} layer{}",
            b.name,
            offset / s.radius,
            b.layers,
            if b.layers == 1 { "" } else { "s" }
        );
    }
    println!(
        "particle radius R:  {} m, support radius h = 4R = {} m",
        s.radius, s.h
    );
    println!(
        "rest density:       {} kg/m^3, particle mass {:.6e} kg",
        s.rest_density, s.mass
    );
    if s.viscosity_from_temperature {
        println!(
            "viscosity:          {:?}, nu = mu(T) / rho0 from the material tables",
            sc.viscosity.method
        );
    } else {
        println!(
            "viscosity:          {:?}, nu = {:.3e} m^2/s",
            sc.viscosity.method, s.kinematic_viscosity
        );
    }
    println!(
        "grid:               {} x {} x {} cells of {} m",
        s.grid_dims[0], s.grid_dims[1], s.grid_dims[2], s.h
    );
    println!(
        "time step:          CFL factor {}, dt in [{:.3e}, {:.3e}] s, first dt {:.3e} s (CFL at the initial velocity: {})",
        sc.time.cfl_factor, sc.time.dt_min, sc.time.dt_max, s.first_dt(), dt_cfl
    );
    println!(
        "DFSPH:              density error {} %, divergence error {} %, iterations {}..{}, warm start {}, initial relaxation {}, boundary volume scale {}",
        sc.pressure.density_error_percent,
        sc.pressure.divergence_error_percent,
        sc.pressure.min_iterations,
        sc.pressure.max_iterations,
        sc.pressure.warm_start,
        sc.pressure.initial_relaxation,
        sc.pressure.boundary_volume_scale
    );
    if !sc.flow.enabled {
        println!("flow:               off (particles stay where they are)");
    }
    if let Some(t) = &s.thermal {
        let rows = &t.tables[0].rows;
        let first = rows.first().map_or(0.0, |r| r[0]);
        let last = rows.last().map_or(0.0, |r| r[0]);
        let total_rows: usize = t.tables.iter().map(|t| t.rows.len()).sum();
        let held = t.held.iter().filter(|h| **h).count();
        let conducting = t.boundary_material.iter().filter(|m| m.is_some()).count();
        let held_walls = t
            .boundary_temperature
            .iter()
            .filter(|x| x.is_finite())
            .count()
            - conducting;
        let solver = match sc.heat.as_ref().map(|h| h.solver) {
            Some(scene::HeatSolver::Implicit) => "implicit (Jacobi), no step limit".to_string(),
            _ => format!("explicit, stable dt <= {:.3e} s", t.dt_limit),
        };
        println!(
            "heat:               {solver}; {} material table(s), {total_rows} rows over {first:.1}..{last:.1} K; \
             {held} held particles, {held_walls} boundary particles at a fixed temperature, \
             {conducting} in conducting walls, {} heat source(s)",
            t.tables.len(),
            t.sources.len()
        );
    }
    println!(
        "end time:           {} s, output every {} s",
        sc.end_time, sc.output.interval
    );
    println!(
        "GPU memory:         {:.1} MiB ({} B per fluid particle, boundary {:.1} MiB, grid {:.1} MiB)",
        mem.total_bytes as f64 / 1048576.0,
        mem.fluid_bytes_per_particle,
        mem.boundary_bytes as f64 / 1048576.0,
        mem.grid_bytes as f64 / 1048576.0
    );
}
