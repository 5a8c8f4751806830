//! The `smelt` command line: run | check | info | bench.

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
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
        /// End time instead of the scene's end_time (s).
        #[arg(long)]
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
        #[command(flatten)]
        adapter: AdapterArg,
    },
    /// Validate a scene and print the resolved parameters without running it.
    Check {
        scene: PathBuf,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        #[command(flatten)]
        adapter: AdapterArg,
    },
    /// List the adapters wgpu can see and their limits.
    Info,
    /// Run the reference 3D dam break at three sizes and print the speed figures.
    Bench {
        #[arg(long, default_value = "scenes/bench/dam_break_3d.toml")]
        scene: PathBuf,
        /// Particle radii (m).
        #[arg(long, value_delimiter = ',', default_values_t = vec![0.025, 0.016, 0.0125])]
        radii: Vec<f64>,
        /// Simulated time per size (s). Default: the scene's end_time.
        #[arg(long)]
        until: Option<f64>,
        /// Folder for the runs' outputs and bench.json.
        #[arg(long, default_value = "out/bench")]
        out: PathBuf,
        #[command(flatten)]
        adapter: AdapterArg,
    },
}

fn main() {
    if let Err(e) = real_main() {
        eprintln!("smelt: error: {e:#}");
        std::process::exit(1);
    }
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
            adapter,
        } => {
            let setup = scene::load(&scene, &set)?;
            let out = out.unwrap_or_else(|| PathBuf::from("out").join(&setup.scene.name));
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
            };
            let s = run(&ctx, &setup, &opts)
                .with_context(|| format!("run stopped; outputs kept in {}", out.display()))?;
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
            match adapter.context() {
                Ok(ctx) => {
                    // build the simulation's buffers once: proves the scene fits the adapter
                    smelt::sim::Simulation::new(&ctx, &setup)?;
                    println!("fits the adapter:   {}", ctx.describe());
                }
                Err(e) => println!("adapter check:      skipped ({e})"),
            }
        }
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
                     workgroups/dim {}, invocations/workgroup {}, timestamps {}",
                    l.max_storage_buffer_binding_size >> 20,
                    l.max_buffer_size >> 20,
                    l.max_storage_buffers_per_shader_stage,
                    l.max_compute_workgroups_per_dimension,
                    l.max_compute_invocations_per_workgroup,
                    a.features().contains(wgpu::Features::TIMESTAMP_QUERY)
                );
            }
        }
        Command::Bench {
            scene,
            radii,
            until,
            out,
            adapter,
        } => {
            let ctx = adapter.context()?;
            let rows = smelt::bench::dam_break(&ctx, &scene, &radii, until, &out)?;
            println!("{}", smelt::bench::table(&rows, &ctx.describe()));
            let json = serde_json::json!({ "adapter": ctx.describe(), "rows": rows });
            std::fs::write(out.join("bench.json"), serde_json::to_string_pretty(&json)?)?;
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
    );
    let v0 = s
        .fluid_velocities
        .iter()
        .map(|v| v.length())
        .fold(0.0, f64::max);
    let dt_cfl = sc.time.cfl_factor * 0.4 * 2.0 * s.radius / v0.max(1e-9);
    println!("scene:              {} ({})", sc.name, s.file.display());
    println!("dimension:          {}", s.dim);
    println!(
        "fluid particles:    {} in {} bodies",
        s.fluid_positions.len(),
        s.bodies.len()
    );
    println!("boundary particles: {}", s.boundary_positions.len());
    println!(
        "particle radius R:  {} m, support radius h = 4R = {} m",
        s.radius, s.h
    );
    println!(
        "rest density:       {} kg/m^3, particle mass {:.6e} kg",
        s.rest_density, s.mass
    );
    println!(
        "viscosity:          {:?}, nu = {:.3e} m^2/s",
        sc.viscosity.method, s.kinematic_viscosity
    );
    println!(
        "grid:               {} x {} x {} cells of {} m",
        s.grid_dims[0], s.grid_dims[1], s.grid_dims[2], s.h
    );
    println!(
        "time step:          CFL factor {}, dt in [{:.3e}, {:.3e}] s, first dt {:.3e} s (CFL at the initial velocity: {:.3e} s)",
        sc.time.cfl_factor, sc.time.dt_min, sc.time.dt_max, sc.time.dt_initial.clamp(sc.time.dt_min, sc.time.dt_max), dt_cfl
    );
    println!(
        "DFSPH:              density error {} %, divergence error {} %, iterations {}..{}",
        sc.pressure.density_error_percent,
        sc.pressure.divergence_error_percent,
        sc.pressure.min_iterations,
        sc.pressure.max_iterations
    );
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
