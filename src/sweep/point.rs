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
    /// Its folder holds a finished run (completed, or stopped unstable) of the same
    /// assignments and end time.
    Done,
    /// Its folder holds a checkpoint and no finished run.
    Resume,
    Fresh,
}

/// A point's run folder inside the sweep's.
pub fn folder(dir: &Path, p: &Point) -> PathBuf {
    dir.join(&p.folder)
}

/// What the point's folder holds.
pub fn start(sweep: &Sweep, dir: &Path, p: &Point) -> Start {
    let run = folder(dir, p);
    if let Some(json) = std::fs::read_to_string(run.join("run.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
    {
        let finished = matches!(
            json["summary"]["status"].as_str(),
            Some("completed" | "unstable")
        );
        let same = json["overrides"] == serde_json::json!(sweep.overrides(p))
            && json["until_s"] == serde_json::json!(sweep.until);
        if finished && same {
            return Start::Done;
        }
    }
    if run.join("checkpoint.bin").is_file() {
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
