//! The run loop shared by `smelt run`, the benchmarks and the tests: steps, stats.csv rows,
//! probes and frames at output times, checkpoints, resume, and the final run.json.

use crate::error::{Error, OutputError};
use crate::gpu::GpuContext;
use crate::output::{
    checkpoint,
    csv::{self, num, CsvFile},
    probes, vtk, write_atomic,
};
use crate::render::LiveRender;
use crate::scene::Setup;
use crate::sim::control::StepCounts;
use crate::sim::stats::{Cell, StepReport};
use crate::sim::{boundary, budget, thermal::enthalpy, MemoryEstimate, Simulation};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    pub out: PathBuf,
    /// End time instead of the scene's (s).
    pub until: Option<f64>,
    pub resume: bool,
    /// No progress output.
    pub quiet: bool,
    /// The `--set` assignments, recorded in run.json.
    pub overrides: Vec<String>,
    /// A PNG picture beside every frame, drawn from the live GPU buffers.
    pub render: bool,
}

/// What a finished (or stopped) run reports.
#[derive(Clone, Debug, serde::Serialize)]
pub struct RunSummary {
    pub status: String,
    pub diagnosis: Option<String>,
    pub steps: u64,
    pub time: f64,
    pub wall_s: f64,
    pub fluid_particles: u32,
    pub boundary_particles: u32,
    pub mean_pressure_iterations: f64,
    pub mean_divergence_iterations: f64,
    /// What the step control did (sim::control).
    pub step_control: StepCounts,
    pub stage_ms: std::collections::BTreeMap<String, f64>,
}

/// The one stage reported where the adapter has no timestamp queries.
pub const HOST_STAGE: &str = "step (host timing)";

pub const STATS_HEADER: &[&str] = &[
    "step",
    "time_s",
    "dt_s",
    "particles",
    "kinetic_energy_J",
    "density_error_avg_percent",
    "density_error_max_percent",
    "divergence_error_percent",
    "pressure_iterations",
    "divergence_iterations",
    "retries",
    "converged",
    "volume_m3",
    "v_max_m_s",
    "wall_ms",
];

fn stats_row(r: &StepReport) -> Vec<String> {
    let mut row = vec![
        r.step.to_string(),
        csv::time(r.time),
        num(r.dt),
        r.particles.to_string(),
        num(r.kinetic_energy),
        num(100.0 * r.density_error),
        num(100.0 * r.density_error_max),
        num(100.0 * r.divergence_error),
        r.pressure_iterations.to_string(),
        r.divergence_iterations.to_string(),
        r.retries.to_string(),
        (r.converged as u8).to_string(),
        num(r.volume),
        num(r.v_max),
        format!("{:.3}", r.wall_ms),
    ];
    row.extend(r.columns.iter().map(|(_, c)| match c {
        Cell::Int(v) => v.to_string(),
        Cell::Real(v) => num(*v),
    }));
    row
}

/// FNV-1a of the resolved scene without its end time: what a checkpoint must match.
pub fn fingerprint(setup: &Setup) -> String {
    let mut scene = setup.scene.clone();
    scene.end_time = 0.0;
    let text = serde_json::to_string(&scene).expect("scene serialises");
    let mut h: u64 = 0xcbf29ce484222325;
    for b in text.bytes() {
        h = (h ^ b as u64).wrapping_mul(0x100000001b3);
    }
    format!("{h:016x}")
}

struct Outputs {
    stats: CsvFile,
    probes: CsvFile,
    frames: Vec<(f64, String)>,
    next_output: u64,
    /// Time of the last probes.csv row (s); None before the first in this process.
    last_row: Option<f64>,
    /// Pressure and divergence iterations summed over the run's steps so far.
    iterations: [u64; 2],
    step_control: StepCounts,
}

pub fn run(ctx: &GpuContext, setup: &Setup, opts: &RunOptions) -> Result<RunSummary, Error> {
    let out = &opts.out;
    let end = opts.until.unwrap_or(setup.scene.end_time);
    let ck_path = checkpoint_path(out);
    let resumed = if opts.resume {
        let layout: Vec<(String, u64, u64)> = budget::fields(setup, &setup.schedule)
            .iter()
            .filter(|f| f.checkpoint)
            .map(|f| (f.name.to_string(), f.entries, f.stride))
            .collect();
        let (header, state) = checkpoint::read(&resume_checkpoint(out)?, &layout)?;
        if header.fingerprint != fingerprint(setup)
            || header.particles as usize != setup.fluid_positions.len()
        {
            return Err(OutputError::Checkpoint {
                path: ck_path,
                reason: "was written for a different scene (or different --set values); run without --resume".into(),
            }
            .into());
        }
        if header.clock.time >= end - 1e-12 {
            // nothing left to run: leave every output as the finished run wrote it
            if !opts.quiet {
                eprintln!(
                    "smelt: {} already holds the run to t = {:.4} s (end time {end} s); nothing to do, outputs unchanged",
                    out.display(),
                    header.clock.time
                );
            }
            let steps = header.clock.step.max(1) as f64;
            let mean = |k: usize| header.iterations[k] as f64 / steps;
            return Ok(RunSummary {
                status: "completed".into(),
                diagnosis: None,
                steps: header.clock.step,
                time: header.clock.time,
                wall_s: header.wall_s,
                fluid_particles: header.particles,
                boundary_particles: setup.boundary_positions.len() as u32,
                mean_pressure_iterations: mean(0),
                mean_divergence_iterations: mean(1),
                step_control: header.step_control,
                stage_ms: header.stage_ms,
            });
        }
        Some((header, state))
    } else {
        None
    };
    let frames_dir = out.join("frames");
    std::fs::create_dir_all(&frames_dir).map_err(|cause| OutputError::Folder {
        path: frames_dir.clone(),
        cause,
    })?;
    let mut sim = Simulation::new(ctx, setup)?;
    write_boundary(&mut sim, &frames_dir, vtk::BOUNDARY_FILE)?;
    let mut frames = Frames {
        every: setup.scene.output.frame_every as u64,
        live: if opts.render {
            Some(LiveRender::new(ctx, setup, &sim)?)
        } else {
            None
        },
        dir: frames_dir,
    };
    let interval = setup.scene.output.interval;
    let probe_header: Vec<String> = std::iter::once("time_s".to_string())
        .chain(setup.scene.probes.iter().map(|p| p.name().to_string()))
        .collect();
    let stats_header: Vec<String> = STATS_HEADER
        .iter()
        .chain(&sim.columns)
        .map(|s| s.to_string())
        .collect();
    let mut wall_before = 0.0;
    let mut o = if let Some((header, state)) = resumed {
        sim.restore_state(&state, &header.clock)
            .map_err(|reason| OutputError::Checkpoint {
                path: ck_path.clone(),
                reason: format!(
                    "holds a stage state this scene cannot take ({reason}); run without --resume"
                ),
            })?;
        sim.timer.totals_ms = header.stage_ms.clone();
        wall_before = header.wall_s;
        Outputs {
            stats: CsvFile::open(
                &out.join("stats.csv"),
                &stats_header,
                Some(header.stats_rows),
            )?,
            probes: CsvFile::open(
                &out.join("probes.csv"),
                &probe_header,
                Some(header.probe_rows),
            )?,
            frames: header.frames,
            next_output: header.next_output,
            last_row: None,
            iterations: header.iterations,
            step_control: header.step_control,
        }
    } else {
        let mut o = Outputs {
            stats: CsvFile::open(&out.join("stats.csv"), &stats_header, None)?,
            probes: CsvFile::open(&out.join("probes.csv"), &probe_header, None)?,
            frames: Vec::new(),
            next_output: 0,
            last_row: None,
            iterations: [0, 0],
            step_control: StepCounts::default(),
        };
        // only once the simulation stands and its files are open: a run that cannot start
        // leaves the earlier run's frames; its run.json goes too, so that a run stopped before
        // its end leaves none that describes the earlier run
        remove_previous_frames(&frames.dir, opts.quiet)?;
        let earlier = out.join("run.json");
        if earlier.is_file() {
            std::fs::remove_file(&earlier).map_err(OutputError::io(&earlier))?;
        }
        sim.prepare()?;
        output_time(&mut sim, setup, &mut o, &mut frames)?;
        o
    };
    let started = Instant::now();
    let progress = Progress::new(opts.quiet, end);
    let mut steps_run = 0u64;
    let mut failure = None;
    while sim.time < end - 1e-12 {
        let step_started = Instant::now();
        let report = match sim.step() {
            Ok(r) => r,
            Err(e) => {
                failure = Some(e);
                break;
            }
        };
        steps_run += 1;
        if !sim.timer.enabled() {
            // no timestamp queries: the whole step, timed on the host (it ends in a readback)
            *sim.timer.totals_ms.entry(HOST_STAGE.into()).or_default() +=
                step_started.elapsed().as_secs_f64() * 1e3;
        }
        o.iterations[0] += report.pressure_iterations as u64;
        o.iterations[1] += report.divergence_iterations as u64;
        o.step_control.add(report.retries, report.converged);
        o.stats.row(&stats_row(&report))?;
        if sim.time >= o.next_output as f64 * interval - 1e-12 {
            output_time(&mut sim, setup, &mut o, &mut frames)?;
        }
        if sim.step % setup.scene.output.checkpoint_every == 0 {
            write_checkpoint(
                &mut sim,
                setup,
                &mut o,
                &ck_path,
                wall_before + started.elapsed().as_secs_f64(),
            )?;
        }
        progress.update(&report, end, steps_run, started);
    }
    progress.finish();
    let wall = wall_before + started.elapsed().as_secs_f64();
    let (status, diagnosis) = match &failure {
        None => {
            // the checkpoint comes first, so that a resumed run starts without the extra row
            write_checkpoint(&mut sim, setup, &mut o, &ck_path, wall)?;
            if o.last_row.is_none_or(|t| t < sim.time - 1e-12)
                && frames.every > 0
                && o.probes.rows > 0
            {
                // the end time falls between output times: write the final state too
                output_time(&mut sim, setup, &mut o, &mut frames)?;
                o.probes.flush()?;
            }
            ("completed".to_string(), None)
        }
        Some(e) => {
            // keep the last good state: the start of the failed step
            let frame = sim.read_frame(true)?;
            vtk::write_frame(&frames.dir.join(vtk::LAST_GOOD_FILE), &frame)?;
            o.stats.flush()?;
            o.probes.flush()?;
            ("unstable".to_string(), Some(e.to_string()))
        }
    };
    // means over the whole run, resumed parts included
    let n = sim.step.max(1) as f64;
    let summary = RunSummary {
        status,
        diagnosis,
        steps: sim.step,
        time: sim.time,
        wall_s: wall,
        fluid_particles: sim.n(),
        boundary_particles: sim.n_boundary(),
        mean_pressure_iterations: o.iterations[0] as f64 / n,
        mean_divergence_iterations: o.iterations[1] as f64 / n,
        step_control: o.step_control,
        stage_ms: sim.timer.totals_ms.clone(),
    };
    write_run_json(ctx, setup, opts, &summary, &out.join("run.json"))?;
    match failure {
        Some(e) => Err(e),
        None => Ok(summary),
    }
}

fn checkpoint_path(out: &Path) -> PathBuf {
    out.join("checkpoint.bin")
}

/// The checkpoint a `--resume` continues from, or the error that there is none (before
/// anything is created).
pub fn resume_checkpoint(out: &Path) -> Result<PathBuf, Error> {
    let path = checkpoint_path(out);
    if path.is_file() {
        Ok(path)
    } else {
        Err(OutputError::Checkpoint {
            path,
            reason: "not found: there is no run to resume in this folder; run without --resume to start one".into(),
        }
        .into())
    }
}

/// A fresh run replaces the one before it in the same folder: stats.csv, probes.csv and the
/// checkpoint are rewritten anyway (run.json is removed at the start), so the frames smelt
/// wrote for the earlier run go too, and the pictures `smelt render` made of them in render/,
/// or a shorter run would leave a folder that mixes two runs. Only smelt's own names are
/// touched (frame_NNNNN.vtp/.png, walls_NNNNN.vtp, boundary_NNNNN.vtp, the .pvd collections,
/// last_good.vtp; in render/ frame_NNNNN.png, montage.png, run.gif).
fn remove_previous_frames(dir: &Path, quiet: bool) -> Result<(), Error> {
    let ours = |name: &str| {
        let numbered = |prefix: &str, ext: &str| {
            name.strip_prefix(prefix)
                .and_then(|r| r.strip_suffix(ext))
                .is_some_and(|n| n.len() >= 5 && n.bytes().all(|b| b.is_ascii_digit()))
        };
        numbered("frame_", ".vtp")
            || numbered("frame_", ".png")
            || numbered("walls_", ".vtp")
            || numbered("boundary_", ".vtp")
            || [
                vtk::FRAMES_COLLECTION,
                vtk::WALLS_COLLECTION,
                vtk::BOUNDARY_COLLECTION,
                vtk::LAST_GOOD_FILE,
            ]
            .contains(&name)
    };
    let removed = remove_matching(dir, ours)?;
    let render = dir.parent().map(|d| d.join("render"));
    let pictures = match render {
        Some(render) if render.is_dir() => remove_matching(&render, |name| {
            ["montage.png", "run.gif"].contains(&name)
                || name
                    .strip_prefix("frame_")
                    .and_then(|r| r.strip_suffix(".png"))
                    .is_some_and(|n| n.len() >= 5 && n.bytes().all(|b| b.is_ascii_digit()))
        })?,
        _ => 0,
    };
    if removed + pictures > 0 && !quiet {
        eprintln!(
            "smelt: {} held an earlier run: its {removed} frame files and {pictures} pictures \
             are removed",
            dir.parent().unwrap_or(dir).display()
        );
    }
    Ok(())
}

/// Removes the files in `dir` whose names `ours` picks; how many.
fn remove_matching(dir: &Path, ours: impl Fn(&str) -> bool) -> Result<usize, Error> {
    let entries = std::fs::read_dir(dir).map_err(OutputError::io(dir))?;
    let mut removed = 0;
    for entry in entries {
        let path = entry.map_err(OutputError::io(dir))?.path();
        if path.is_file() && path.file_name().and_then(|n| n.to_str()).is_some_and(&ours) {
            std::fs::remove_file(&path).map_err(OutputError::io(&path))?;
            removed += 1;
        }
    }
    Ok(removed)
}

/// The boundary particles as the GPU holds them (grid order), with their Akinci volume (m^3),
/// for ParaView and `smelt render`: written once beside the frames as `name`
/// (vtk::BOUNDARY_FILE), and with a moving body beside every frame.
fn write_boundary(sim: &mut Simulation, frames_dir: &Path, name: &str) -> Result<(), Error> {
    let data: Vec<[f32; 4]> = sim.read_field(boundary::akinci2012::POS)?;
    let pos: Vec<[f32; 3]> = data.iter().map(|p| [p[0], p[1], p[2]]).collect();
    let volume: Vec<f32> = data.iter().map(|p| p[3]).collect();
    vtk::write_points(
        &frames_dir.join(name),
        &pos,
        &[("volume", "Float32", 1, bytemuck::cast_slice(&volume))],
    )?;
    Ok(())
}

/// With conducting walls, each frame's wall particles (grid order) with their temperature (K;
/// -1 on an insulated wall), specific enthalpy (J/kg; 0 unless the wall conducts), liquid
/// fraction and whether it conducts (1 or 0), beside the fluid's frame.
fn write_walls(sim: &mut Simulation, frames_dir: &Path, name: &str) -> Result<(), Error> {
    let p: Vec<[f32; 4]> = sim.read_field(boundary::akinci2012::POS)?;
    let s: Vec<[f32; 4]> = sim.read_field(enthalpy::WALL_THERMAL)?;
    let h: Vec<f32> = sim.read_field(enthalpy::WALL_ENTHALPY)?;
    let points: Vec<[f32; 3]> = p.iter().map(|p| [p[0], p[1], p[2]]).collect();
    let column = |k: usize| s.iter().map(|s| s[k]).collect::<Vec<f32>>();
    let (t, f) = (column(0), column(2));
    let conducts: Vec<f32> = s.iter().map(|s| (s[3] as u32 & 1) as f32).collect();
    let volume: Vec<f32> = p.iter().map(|p| p[3]).collect();
    vtk::write_points(
        &frames_dir.join(name),
        &points,
        &[
            ("volume", "Float32", 1, bytemuck::cast_slice(&volume)),
            ("temperature", "Float32", 1, bytemuck::cast_slice(&t)),
            ("enthalpy", "Float32", 1, bytemuck::cast_slice(&h)),
            ("liquid_fraction", "Float32", 1, bytemuck::cast_slice(&f)),
            ("conducts", "Float32", 1, bytemuck::cast_slice(&conducts)),
        ],
    )?;
    Ok(())
}

/// Where and how often frames are written, and their pictures.
struct Frames {
    dir: PathBuf,
    /// A frame every this many output times; 0 writes none.
    every: u64,
    live: Option<LiveRender>,
}

fn output_time(
    sim: &mut Simulation,
    setup: &Setup,
    o: &mut Outputs,
    frames: &mut Frames,
) -> Result<(), Error> {
    let frame = sim.read_frame(false)?;
    let values = probes::evaluate(setup, &frame);
    let interval = setup.scene.output.interval;
    // the final state of a run that ends between output times neither uses up the next output
    // time nor restarts the force probes' mean (a resumed run still writes both)
    let scheduled = frame.time >= o.next_output as f64 * interval - 1e-12;
    if scheduled {
        // force probes report the mean over each output interval
        sim.output_written();
    }
    let row: Vec<String> = std::iter::once(csv::time(frame.time))
        .chain(values.into_iter().map(num))
        .collect();
    o.probes.row(&row)?;
    o.last_row = Some(frame.time);
    if frames.every > 0 && o.next_output.is_multiple_of(frames.every) {
        let name = format!("frame_{:05}.vtp", o.frames.len());
        vtk::write_frame(&frames.dir.join(&name), &frame)?;
        if let Some(live) = &mut frames.live {
            let png = frames.dir.join(name.replace(".vtp", ".png"));
            crate::render::write_png(&png, &live.render(sim.ctx(), frame.time)?)?;
        }
        if setup.thermal.as_ref().is_some_and(|t| t.conducting_walls()) {
            write_walls(sim, &frames.dir, &vtk::walls_name(&name))?;
            let walls: Vec<(f64, String)> = o
                .frames
                .iter()
                .chain(std::iter::once(&(frame.time, name.clone())))
                .map(|(t, f)| (*t, vtk::walls_name(f)))
                .collect();
            vtk::write_collection(&frames.dir.join(vtk::WALLS_COLLECTION), &walls)?;
        }
        if setup.moving_boundary() {
            write_boundary(sim, &frames.dir, &vtk::boundary_name(&name))?;
            let boundary: Vec<(f64, String)> = o
                .frames
                .iter()
                .chain(std::iter::once(&(frame.time, name.clone())))
                .map(|(t, f)| (*t, vtk::boundary_name(f)))
                .collect();
            vtk::write_collection(&frames.dir.join(vtk::BOUNDARY_COLLECTION), &boundary)?;
        }
        o.frames.push((frame.time, name));
        vtk::write_collection(&frames.dir.join(vtk::FRAMES_COLLECTION), &o.frames)?;
    }
    o.stats.flush()?;
    o.probes.flush()?;
    if scheduled {
        o.next_output += 1;
    }
    // skip output times a long step jumped over
    while (o.next_output as f64) * interval < frame.time - 1e-12 {
        o.next_output += 1;
    }
    Ok(())
}

fn write_checkpoint(
    sim: &mut Simulation,
    setup: &Setup,
    o: &mut Outputs,
    path: &Path,
    wall_s: f64,
) -> Result<(), Error> {
    o.stats.flush()?;
    o.probes.flush()?;
    let state = sim.save_state()?;
    let header = checkpoint::Header {
        fingerprint: fingerprint(setup),
        particles: sim.n(),
        clock: sim.clock(),
        stats_rows: o.stats.rows,
        probe_rows: o.probes.rows,
        next_output: o.next_output,
        frames: o.frames.clone(),
        stage_ms: sim.timer.totals_ms.clone(),
        wall_s,
        iterations: o.iterations,
        step_control: o.step_control,
        // from the state
        arrays: Vec::new(),
        stages: Default::default(),
    };
    checkpoint::write(path, &header, &state)?;
    Ok(())
}

fn write_run_json(
    ctx: &GpuContext,
    setup: &Setup,
    opts: &RunOptions,
    s: &RunSummary,
    path: &Path,
) -> Result<(), Error> {
    let memory = MemoryEstimate::of(setup);
    let per_step: std::collections::BTreeMap<&String, f64> = s
        .stage_ms
        .iter()
        .map(|(k, v)| (k, v / s.steps.max(1) as f64))
        .collect();
    let json = serde_json::json!({
        "scene_file": setup.file,
        "adapter": {
            "name": ctx.info.name,
            "backend": format!("{:?}", ctx.info.backend),
            "device_type": format!("{:?}", ctx.info.device_type),
            "driver": ctx.info.driver,
            "driver_info": ctx.info.driver_info,
            "timestamps": ctx.timestamps,
        },
        "overrides": opts.overrides,
        // --until, when given: the end time of this run instead of the scene's end_time
        "until_s": opts.until,
        "resumed": opts.resume,
        "summary": s,
        "stage_ms_per_step": per_step,
        "stage_timing": if ctx.timestamps {
            "GPU timestamp queries, one pair per compute pass"
        } else {
            "host, whole steps (the adapter has no timestamp queries)"
        },
        "memory": memory,
        "derived": {
            "support_radius_m": setup.h,
            "particle_mass_kg": setup.mass,
            "rest_density_kg_m3": setup.rest_density,
            "grid_cells": setup.grid_dims,
            // what optional scene fields left out (null under "scene") came to
            "gravity_m_s2": &setup.gravity.to_array()[..setup.dim as usize],
            "first_dt_s": setup.first_dt(),
        },
        "scene": setup.scene,
    });
    write_atomic(
        path,
        serde_json::to_string_pretty(&json)
            .expect("json")
            .as_bytes(),
    )?;
    Ok(())
}

/// Progress on stderr: a bar (simulated time / end time, steps per second, dt, solver
/// iterations, ETA) on a terminal; a plain line every 10 s otherwise (CI logs); nothing when quiet.
struct Progress {
    bar: Option<indicatif::ProgressBar>,
    quiet: bool,
    last: std::cell::Cell<Instant>,
}

impl Progress {
    fn new(quiet: bool, end: f64) -> Progress {
        let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
            // position in microseconds of simulated time
            let bar = indicatif::ProgressBar::new((end * 1e6).round() as u64);
            bar.set_style(
                indicatif::ProgressStyle::with_template(
                    "{bar:30.cyan/blue} {percent:>3}%  {msg}  ETA {eta}",
                )
                .expect("a valid template")
                .progress_chars("=> "),
            );
            bar
        });
        Progress {
            bar,
            quiet,
            last: std::cell::Cell::new(Instant::now()),
        }
    }

    fn update(&self, r: &StepReport, end: f64, steps: u64, started: Instant) {
        // the bar redraws at most every 0.2 s, the log line every 10 s
        let every = if self.bar.is_some() { 0.2 } else { 10.0 };
        if self.quiet || self.last.get().elapsed().as_secs_f64() < every {
            return;
        }
        self.last.set(Instant::now());
        let elapsed = started.elapsed().as_secs_f64();
        let rate = steps as f64 / elapsed.max(1e-9);
        let status = format!(
            "t {:.4}/{:.4} s  step {}  dt {:.2e} s  iterations {} pressure + {} divergence  {:.1} steps/s",
            r.time, end, r.step, r.dt, r.pressure_iterations, r.divergence_iterations, rate
        );
        if let Some(bar) = &self.bar {
            bar.set_position((r.time.min(end) * 1e6).round() as u64);
            bar.set_message(status);
            return;
        }
        let eta = if r.time > 0.0 {
            elapsed / r.time.min(end) * (end - r.time).max(0.0)
        } else {
            0.0
        };
        eprintln!("{status}  ETA {eta:.0} s");
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            // the closing "done:" line follows on a line of its own
            bar.finish_and_clear();
        }
    }
}
