//! The output contract (../shared/DESIGN.md "Outputs"): stats.csv, probes.csv, VTK frames,
//! run.json and checkpoints. Files other than the two CSVs (appended row by row, whole rows
//! only) are written to a temporary name and renamed, so they appear complete or not at all.

pub mod checkpoint;
pub mod csv;
pub mod probes;
pub mod vtk;

use crate::error::OutputError;
use std::path::Path;

/// Writes `bytes` to `path` through a temporary file and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let tmp = path.with_extension(format!(
        "{}.tmp",
        path.extension().and_then(|e| e.to_str()).unwrap_or("")
    ));
    std::fs::write(&tmp, bytes).map_err(OutputError::io(&tmp))?;
    std::fs::rename(&tmp, path).map_err(OutputError::io(path))
}
