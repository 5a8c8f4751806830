//! `smelt run`: a scene from its start (or its checkpoint) to its end time.

use super::{positive_time, AdapterArg};
use anyhow::{Context, Result};
use smelt::run::{run, RunOptions};
use smelt::scene;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct RunArgs {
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
}

pub fn run_command(a: RunArgs) -> Result<()> {
    let RunArgs {
        scene,
        out,
        until,
        resume,
        set,
        quiet,
        render,
        adapter,
    } = a;
    let parsed = scene::parse(&scene, &set)?;
    let out = out.unwrap_or_else(|| PathBuf::from("out").join(&parsed.name));
    if resume {
        // before the adapter starts: nothing to resume is said at once
        smelt::run::resume_checkpoint(&out)?;
    }
    let ctx = adapter.context()?;
    // sized from the shapes before any particle is sampled
    smelt::sim::precheck(&ctx, &parsed)?;
    let setup = scene::load(&scene, &set)?;
    for w in scene::warnings(&setup) {
        eprintln!("smelt: warning: {w}");
    }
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
        let c = &s.step_control;
        if c.retries > 0 {
            eprintln!(
                "smelt: {} step(s) redone at a smaller dt ({} attempts) because a solve (pressure, \
                 divergence or implicit viscosity) did not converge (stats.csv, column retries)",
                c.retried_steps, c.retries
            );
        }
        if c.unconverged_steps > 0 {
            eprintln!(
                "smelt: warning: {} step(s) ended with a solve above its tolerance (stats.csv, \
                 column converged = 0): raise pressure.max_iterations, \
                 pressure.divergence_max_iterations or viscosity.max_iterations, or \
                 time.max_retries with time.control = true, or lower time.dt_max or time.dt_min",
                c.unconverged_steps
            );
        }
    }
    Ok(())
}
