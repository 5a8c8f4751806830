//! `smelt check`: a scene validated and its resolved parameters printed, without running it.

use super::AdapterArg;
use anyhow::Result;
use smelt::error::GpuError;
use smelt::scene;
use smelt::sim::MemoryEstimate;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct CheckArgs {
    scene: PathBuf,
    /// Override a scene value by its dotted path, e.g. --set particle_radius=0.016.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    #[command(flatten)]
    adapter: AdapterArg,
}

pub fn check_command(a: CheckArgs) -> Result<()> {
    let CheckArgs {
        scene,
        set,
        adapter,
    } = a;
    let parsed = scene::parse(&scene, &set)?;
    let ctx = match adapter.context() {
        Ok(ctx) => Some(ctx),
        // no adapter on this machine: the scene itself is still checked
        Err(e) if matches!(e.downcast_ref(), Some(GpuError::NoAdapter { .. })) => {
            println!("adapter check:      skipped ({e})");
            None
        }
        Err(e) => return Err(e),
    };
    if let Some(ctx) = &ctx {
        // sized from the shapes before any particle is sampled
        smelt::sim::precheck(ctx, &parsed)?;
    }
    let setup = scene::load(&scene, &set)?;
    print_check(&setup);
    for w in scene::warnings(&setup) {
        println!("warning:            {w}");
    }
    if let Some(ctx) = &ctx {
        println!(
            "adapter holds:      about {} fluid particles at neighbours.capacity = {} (one storage binding of neighbour lists)",
            smelt::sim::max_fluid_particles(ctx, setup.scene.neighbours.capacity),
            setup.scene.neighbours.capacity
        );
        // build the simulation's buffers once: proves the scene fits the adapter
        smelt::sim::Simulation::new(ctx, &setup)?;
        println!("fits the adapter:   {}", ctx.describe());
    }
    Ok(())
}

fn print_check(s: &scene::Setup) {
    let sc = &s.scene;
    let mem = MemoryEstimate::of(s);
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
    let edges: Vec<String> = (0..s.dim as usize)
        .map(|a| format!("{}", s.cell[a] as f32))
        .collect();
    let axes: Vec<&str> = ["x", "y", "z"]
        .iter()
        .zip(s.periodic)
        .filter(|(_, p)| *p)
        .map(|(a, _)| *a)
        .collect();
    println!(
        "grid:               {} x {} x {} cells of {} m{}",
        s.grid_dims[0],
        s.grid_dims[1],
        s.grid_dims[2],
        edges.join(" x "),
        if axes.is_empty() {
            String::new()
        } else {
            format!(", periodic along {}", axes.join(" and "))
        }
    );
    println!(
        "time step:          CFL factor {}, dt in [{:.3e}, {:.3e}] s, first dt {:.3e} s (CFL at the initial velocity: {})",
        sc.time.cfl_factor, sc.time.dt_min, sc.time.dt_max, s.first_dt(), dt_cfl
    );
    let t = &sc.time;
    println!(
        "step control:       {}",
        if !sc.flow.enabled {
            "none (no flow)".to_string()
        } else if t.control {
            format!(
                "a step whose constant-density, divergence-free or implicit viscosity solve does not converge is redone at {} of its dt (at most {} times); dt grows by a factor of at most {} per step, after solves converged within {} of their iteration limit",
                t.retry_factor, t.max_retries, t.growth, t.grow_below
            )
        } else {
            "off (time.control = false)".to_string()
        }
    );
    println!(
        "stages:             {} (schedule order)",
        s.schedule.methods.len()
    );
    for m in &s.schedule.methods {
        println!("  {}: {}", m.name(), m.describe());
    }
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
        println!(
            "heat inputs:        {} material table(s), {total_rows} rows over {first:.1}..{last:.1} K; \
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
        "GPU memory:         {:.1} MiB ({} B per fluid particle), by stage:",
        mem.total_bytes as f64 / 1048576.0,
        mem.fluid_bytes_per_particle
    );
    for (stage, bytes) in &mem.stages {
        println!("  {stage}: {:.2} MiB", *bytes as f64 / 1048576.0);
    }
}
