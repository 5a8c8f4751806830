//! `smelt sweep`: a parameter study run locally (`--jobs N` points at once, each a child
//! `smelt sweep --point K`), or written as a Slurm job array (`--slurm`); `--gather DIR`
//! builds the table and montage from the runs.

use super::AdapterArg;
use anyhow::{bail, Context, Result};
use smelt::gpu::GpuContext;
use smelt::sweep::{point, slurm, table, Sweep, MANIFEST};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

#[derive(clap::Args)]
pub struct SweepArgs {
    /// The sweep file (TOML; docs/commands.md, "smelt sweep"). --point and --gather read
    /// the sweep from its folder instead.
    #[arg(required_unless_present_any = ["point", "gather"], conflicts_with_all = ["point", "gather"])]
    file: Option<PathBuf>,
    /// The sweep's folder: one run folder per point, sweep.csv, montage.png. Default:
    /// out/sweeps/<name>.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Points run at once. Default: 1 on the software adapter (one run already uses every
    /// core); on a GPU as many as the host's free memory holds, at most 4.
    #[arg(long, conflicts_with_all = ["slurm", "point", "gather"], value_parser = clap::value_parser!(u32).range(1..=256))]
    jobs: Option<u32>,
    /// Write a Slurm job array (one task per point) and a gather job into the folder, and
    /// the script that submits both, instead of running.
    #[arg(long, conflicts_with_all = ["point", "gather"])]
    slurm: bool,
    /// Run point K of the sweep in --out (what each local job and each array task runs).
    #[arg(long, value_name = "K", requires = "out")]
    point: Option<usize>,
    /// Build the table and montage of the sweep in DIR from its runs.
    #[arg(long, value_name = "DIR", conflicts_with = "out")]
    gather: Option<PathBuf>,
    #[command(flatten)]
    adapter: AdapterArg,
}

pub fn sweep_command(a: SweepArgs) -> Result<()> {
    if let Some(dir) = &a.gather {
        let sweep = manifest(dir)?;
        return gather(&a.adapter.context()?, &sweep, dir);
    }
    if let Some(k) = a.point {
        let dir = a.out.as_deref().expect("clap: --point requires --out");
        return run_point(&a, &manifest(dir)?, dir, k);
    }
    let file = a
        .file
        .as_deref()
        .expect("clap: a file without --point or --gather");
    let sweep = Sweep::load(file)?;
    let dir = a
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join("sweeps").join(&sweep.name));
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let dir = std::path::absolute(&dir)?;
    let json = serde_json::to_string_pretty(&sweep).expect("a sweep serialises");
    smelt::output::write_atomic(&dir.join(MANIFEST), json.as_bytes())?;
    if a.slurm {
        let adapter = match (a.adapter.choice()?, sweep.slurm.gpus) {
            (smelt::gpu::AdapterChoice::Auto, g) if g > 0 => "gpu",
            (c, _) => c.name(),
        };
        let exe = std::env::current_exe().context("the smelt binary's path")?;
        let [_, _, submit] = slurm::write(&sweep, &dir, &exe, adapter)?;
        println!(
            "{} points, {} MiB per task; submit with: {}",
            sweep.points.len(),
            slurm::task_memory_mib(&sweep),
            submit.display()
        );
        return Ok(());
    }
    let ctx = a.adapter.context()?;
    let jobs = match a.jobs {
        Some(n) => n as usize,
        None => default_jobs(&ctx, &sweep),
    };
    // the table and montage of an earlier call would not match the runs until the end
    for stale in [smelt::sweep::TABLE, smelt::sweep::MONTAGE] {
        let path = dir.join(stale);
        if path.is_file() {
            std::fs::remove_file(&path)
                .with_context(|| format!("cannot remove {}", path.display()))?;
        }
    }
    let failed = run_local(&a, &sweep, &dir, jobs)?;
    gather(&ctx, &sweep, &dir)?;
    if failed > 0 {
        bail!(
            "{failed} point(s) failed (status failed in the table, their sweep.log says why); running the sweep again retries them"
        );
    }
    Ok(())
}

/// The sweep a folder's manifest holds.
fn manifest(dir: &Path) -> Result<Sweep> {
    let path = dir.join(MANIFEST);
    let text = std::fs::read_to_string(&path).with_context(|| {
        format!(
            "cannot read {}: is {} a sweep's folder?",
            path.display(),
            dir.display()
        )
    })?;
    serde_json::from_str(&text).with_context(|| format!("{}: not a sweep manifest", path.display()))
}

/// One run at a time on the software adapter; on a GPU as many as the host's available
/// memory holds at the task estimate, at most 4 (wgpu does not tell the GPU's own memory).
fn default_jobs(ctx: &GpuContext, sweep: &Sweep) -> usize {
    if ctx.info.device_type == wgpu::DeviceType::Cpu {
        return 1;
    }
    let available_mib = smelt::sim::host_available_bytes().map(|b| b >> 20);
    match available_mib {
        Some(m) => ((m / slurm::task_memory_mib(sweep)) as usize).clamp(1, 4),
        None => 1,
    }
}

/// Every point not done yet, `jobs` at a time, each a child process whose output goes to
/// its folder's sweep.log; how many failed.
fn run_local(a: &SweepArgs, sweep: &Sweep, dir: &Path, jobs: usize) -> Result<usize> {
    let exe = std::env::current_exe().context("the smelt binary's path")?;
    let adapter = a.adapter.choice()?.name();
    let mut todo: Vec<usize> = Vec::new();
    for p in &sweep.points {
        match point::start(sweep, dir, p) {
            point::Start::Done => eprintln!("smelt: point {} ({}): done before", p.index, p.label),
            _ => todo.push(p.index),
        }
    }
    eprintln!(
        "smelt: sweep {}: {} points, {} to run, {jobs} at a time -> {}",
        sweep.name,
        sweep.points.len(),
        todo.len(),
        dir.display()
    );
    let mut running: Vec<(usize, Child, Instant)> = Vec::new();
    let mut failed = Vec::new();
    let mut next = todo.into_iter();
    loop {
        while running.len() < jobs {
            let Some(k) = next.next() else { break };
            let run_dir = point::folder(dir, &sweep.points[k]);
            std::fs::create_dir_all(&run_dir)
                .with_context(|| format!("cannot create {}", run_dir.display()))?;
            let log = run_dir.join("sweep.log");
            let child = Command::new(&exe)
                .arg("sweep")
                .arg("--point")
                .arg(k.to_string())
                .arg("--out")
                .arg(dir)
                .arg("--adapter")
                .arg(adapter)
                .stdout(Stdio::null())
                .stderr(
                    std::fs::File::create(&log)
                        .with_context(|| format!("cannot create {}", log.display()))?,
                )
                .spawn()
                .context("cannot start smelt for a point")?;
            running.push((k, child, Instant::now()));
        }
        if running.is_empty() {
            break;
        }
        std::thread::sleep(Duration::from_millis(100));
        let mut i = 0;
        while i < running.len() {
            let (k, child, started) = &mut running[i];
            if let Some(status) = child.try_wait()? {
                let p = &sweep.points[*k];
                let log = point::folder(dir, p).join("sweep.log");
                if status.success() {
                    eprintln!(
                        "smelt: point {} ({}): {} in {:.1} s",
                        p.index,
                        p.label,
                        point::run_json(dir, p)
                            .and_then(|j| j["summary"]["status"].as_str().map(String::from))
                            .unwrap_or_else(|| "no run.json".into()),
                        started.elapsed().as_secs_f64()
                    );
                } else {
                    eprintln!(
                        "smelt: point {} ({}): failed ({status}); see {}",
                        p.index,
                        p.label,
                        log.display()
                    );
                    failed.push(p.index);
                }
                running.swap_remove(i);
            } else {
                i += 1;
            }
        }
    }
    if !failed.is_empty() {
        eprintln!("smelt: the points that failed: {failed:?}");
    }
    Ok(failed.len())
}

/// One point in this process. An unstable run is a result (its run.json and table row say
/// so), not a failure of the point.
fn run_point(a: &SweepArgs, sweep: &Sweep, dir: &Path, k: usize) -> Result<()> {
    let Some(p) = sweep.points.get(k) else {
        bail!(
            "--point {k}: the sweep in {} has {} points (0 to {})",
            dir.display(),
            sweep.points.len(),
            sweep.points.len().saturating_sub(1)
        );
    };
    let ctx = a.adapter.context()?;
    eprintln!("smelt: point {k} ({}) on {}", p.label, ctx.describe());
    match point::run_point(&ctx, sweep, dir, k) {
        Ok(None) => eprintln!("smelt: point {k}: done before"),
        Ok(Some(s)) => eprintln!(
            "smelt: point {k}: {} steps to t = {:.4} s in {:.1} s",
            s.steps, s.time, s.wall_s
        ),
        Err(smelt::error::Error::Sim(e)) => eprintln!("smelt: point {k}: {e}"),
        Err(e) => return Err(e.into()),
    }
    Ok(())
}

/// The table and the montage.
fn gather(ctx: &GpuContext, sweep: &Sweep, dir: &Path) -> Result<()> {
    println!("{}", table::write_table(sweep, dir)?.display());
    println!("{}", table::write_montage(ctx, sweep, dir)?.display());
    Ok(())
}
