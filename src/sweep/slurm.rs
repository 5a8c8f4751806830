//! The sweep as a Slurm job array: one array task per point (`smelt sweep --point K`), a gather
//! job that waits for the array (`--dependency=afterany`, so failed points still get their
//! row) and builds the same table and montage as a local sweep, and a script that submits both.

use super::{Sweep, MANIFEST};
use crate::error::OutputError;
use std::path::{Path, PathBuf};

/// The files `smelt sweep --slurm` writes into the sweep's folder.
pub const ARRAY: &str = "sweep.sbatch";
pub const GATHER: &str = "gather.sbatch";
pub const SUBMIT: &str = "submit.sh";
/// Where the tasks' output goes (point-K.out, gather.out).
pub const LOGS: &str = "slurm";

/// Memory of one task (MiB): what a run holds besides its buffers (the driver, compiled
/// shaders: 130 MB measured on the software adapter), plus twice the GPU estimate (on the
/// software adapter the buffers are host memory, and frames and readbacks copy them; a 64 000
/// particle dam break with a 33 MB estimate peaked at 187 MB).
pub fn task_memory_mib(sweep: &Sweep) -> u64 {
    256 + (2 * sweep.memory_bytes).div_ceil(1 << 20)
}

/// Shell-quoted (single quotes).
fn quoted(p: &Path) -> String {
    format!("'{}'", p.display().to_string().replace('\'', "'\\''"))
}

/// Writes the batch scripts for `smelt` (the binary the tasks run, an absolute path) into
/// `dir` (absolute), which must hold the sweep's manifest; `adapter` is passed on to the runs.
pub fn write(
    sweep: &Sweep,
    dir: &Path,
    smelt: &Path,
    adapter: &str,
) -> Result<[PathBuf; 3], OutputError> {
    debug_assert!(dir.join(MANIFEST).is_file());
    let logs = dir.join(LOGS);
    std::fs::create_dir_all(&logs).map_err(|cause| OutputError::Folder {
        path: logs.clone(),
        cause,
    })?;
    let s = &sweep.slurm;
    let mut options = vec![
        format!("--job-name=smelt-{}", sweep.name),
        format!("--cpus-per-task={}", s.cpus.unwrap_or(2)),
        format!("--mem={}M", task_memory_mib(sweep)),
    ];
    if let Some(t) = &s.time {
        options.push(format!("--time={t}"));
    }
    if let Some(p) = &s.partition {
        options.push(format!("--partition={p}"));
    }
    if s.gpus > 0 {
        options.push(format!("--gres=gpu:{}", s.gpus));
    }
    options.extend(s.options.iter().cloned());
    let header = |extra: &[String]| {
        let mut lines = vec!["#!/bin/bash".to_string()];
        lines.extend(options.iter().chain(extra).map(|o| format!("#SBATCH {o}")));
        lines.join("\n")
    };
    let array = format!(
        "{}\n# one task per point of {}; written by smelt sweep --slurm. Submit from this folder\n# (submit.sh does): the log paths above are relative to it.\nset -euo pipefail\nexec {} sweep --point \"$SLURM_ARRAY_TASK_ID\" --out {} --adapter {adapter}\n",
        header(&[
            format!("--array=0-{}", sweep.points.len() - 1),
            format!("--output={LOGS}/point-%a.out"),
        ]),
        sweep.file.display(),
        quoted(smelt),
        quoted(dir),
    );
    let gather = format!(
        "{}\n# the table and montage of every point, once the array has ended\nset -euo pipefail\nexec {} sweep --gather {} --adapter {adapter}\n",
        header(&[format!("--output={LOGS}/gather.out")]),
        quoted(smelt),
        quoted(dir),
    );
    let submit = format!(
        "#!/bin/sh\n# Submits the job array of {} points and the gather job that waits for it.\nset -e\ncd {}\narray=$(sbatch --parsable {ARRAY})\narray=${{array%%;*}}\ngather=$(sbatch --parsable --dependency=afterany:$array {GATHER})\necho \"array job $array, gather job ${{gather%%;*}}: the table will be {}/sweep.csv\"\n",
        sweep.points.len(),
        quoted(dir),
        dir.display(),
    );
    let mut written = Vec::new();
    for (name, text) in [(ARRAY, array), (GATHER, gather), (SUBMIT, submit)] {
        let path = dir.join(name);
        crate::output::write_atomic(&path, text.as_bytes())?;
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755))
                .map_err(OutputError::io(&path))?;
        }
        written.push(path);
    }
    Ok(written.try_into().expect("three scripts"))
}
