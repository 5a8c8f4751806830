//! One point of a sweep, run in this process (`smelt sweep FILE --point K`, which the local
//! sweep starts once per point and a Slurm array task runs): skipped when its folder holds a
//! finished run of the same assignments, resumed from its checkpoint when it was interrupted,
//! else run from its start.

use super::{Point, Sweep};
use crate::error::{Error, OutputError};
use crate::gpu::GpuContext;
use crate::run::{run, RunOptions, RunSummary};
use std::path::{Path, PathBuf};

/// How a point's run begins.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Start {
    /// Its folder holds a finished run (completed, or stopped unstable) of the same scene,
    /// assignments and end time.
    Done,
    /// Its folder holds a checkpoint and no run.json (a run of it was interrupted), or a
    /// completed run of it that ended before the sweep's end time.
    Resume,
    /// Nothing, or another run (other settings, the base scene edited since, another end
    /// time): it runs from its start, replacing that.
    Fresh,
}

/// A point's run folder inside the sweep's.
pub fn folder(dir: &Path, p: &Point) -> PathBuf {
    dir.join(&p.folder)
}

/// The run.json in a point's folder, if it has one that parses.
pub fn run_json(dir: &Path, p: &Point) -> Option<serde_json::Value> {
    std::fs::read_to_string(folder(dir, p).join("run.json"))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
}

/// Whether a run.json is this point's: its scene as resolved, assignments and end time.
pub fn is_this_points(sweep: &Sweep, p: &Point, json: &serde_json::Value) -> bool {
    same_run(sweep, p, json) && json["until_s"] == serde_json::json!(sweep.until)
}

/// The same scene as resolved and assignments, whatever the end time.
fn same_run(sweep: &Sweep, p: &Point, json: &serde_json::Value) -> bool {
    json["overrides"] == serde_json::json!(sweep.overrides(p)) && json["scene"] == p.scene
}

/// What the point's folder holds. A completed run of this point that ended before the
/// sweep's end time (run with a smaller --until) is resumed; one that went past it starts
/// again.
pub fn start(sweep: &Sweep, dir: &Path, p: &Point) -> Start {
    if let Some(json) = run_json(dir, p) {
        let status = json["summary"]["status"].as_str();
        let finished = matches!(status, Some("completed" | "unstable"));
        let end = sweep
            .until
            .or(p.scene["end_time"].as_f64())
            .unwrap_or(f64::MAX);
        let short = status == Some("completed")
            && json["summary"]["time"].as_f64().is_some_and(|t| t < end)
            && folder(dir, p).join("checkpoint.bin").is_file();
        return if finished && is_this_points(sweep, p, &json) {
            Start::Done
        } else if short && same_run(sweep, p, &json) {
            Start::Resume
        } else {
            Start::Fresh
        };
    }
    if folder(dir, p).join("checkpoint.bin").is_file() {
        Start::Resume
    } else {
        Start::Fresh
    }
}

/// Runs point `index` unless it is done; None when it was. A checkpoint another scene wrote
/// (the sweep file changed since) is not resumed: the run starts again.
pub fn run_point(
    ctx: &GpuContext,
    sweep: &Sweep,
    dir: &Path,
    index: usize,
) -> Result<Option<RunSummary>, Error> {
    let p = &sweep.points[index];
    let how = start(sweep, dir, p);
    if how == Start::Done {
        return Ok(None);
    }
    let overrides = sweep.overrides(p);
    let setup = crate::scene::load(&sweep.scene, &overrides)?;
    let mut opts = RunOptions {
        out: folder(dir, p),
        until: sweep.until,
        resume: how == Start::Resume,
        quiet: false,
        overrides,
        render: false,
    };
    match run(ctx, &setup, &opts) {
        Err(Error::Output(OutputError::Checkpoint { reason, .. })) if opts.resume => {
            eprintln!(
                "smelt: point {index}: the checkpoint is not this point's ({reason}); starting again"
            );
            opts.resume = false;
            run(ctx, &setup, &opts).map(Some)
        }
        // a checkpoint at the end time whose run.json is gone: resuming has nothing to do
        // and writes none, so the run is repeated to give the point its run.json
        Ok(_) if opts.resume && !opts.out.join("run.json").is_file() => {
            opts.resume = false;
            run(ctx, &setup, &opts).map(Some)
        }
        other => other.map(Some),
    }
}
