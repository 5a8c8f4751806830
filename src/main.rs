//! The `smelt` command line: run | check | render | info | bench | sweep.

mod cli;

use anyhow::Result;
use clap::{Parser, Subcommand};
use cli::{bench, check, info, render, run, sweep};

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

#[derive(Subcommand)]
enum Command {
    /// Run a scene and write stats.csv, probes.csv, frames/ and run.json into --out.
    Run(run::RunArgs),
    /// Render a run's saved frames to PNG, with another field, range or camera if asked.
    Render(render::RenderArgs),
    /// Validate a scene and print the resolved parameters without running it.
    Check(check::CheckArgs),
    /// List the adapters wgpu can see and their limits.
    Info,
    /// Run the reference 3D dam break at three sizes and print the speed figures; or a suite:
    /// accuracy, scaling, stability, pairs, or all of them.
    Bench(bench::BenchArgs),
    /// A parameter study: a base scene and axes over its keys, one run per point, one table
    /// and one montage; locally or as a Slurm job array.
    Sweep(sweep::SweepArgs),
}

fn main() {
    if let Err(e) = real_main() {
        eprintln!("smelt: error: {e:#}");
        std::process::exit(1);
    }
}

fn real_main() -> Result<()> {
    match Cli::parse().command {
        Command::Run(args) => run::run_command(args),
        Command::Check(args) => check::check_command(args),
        Command::Render(args) => render::render_command(args),
        Command::Info => {
            info::info_command();
            Ok(())
        }
        Command::Bench(args) => bench::bench_command(args),
        Command::Sweep(args) => sweep::sweep_command(args),
    }
}
