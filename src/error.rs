//! Error types, one enum per layer. `anyhow` is used only in `main.rs` and the tests.

use std::path::PathBuf;
use thiserror::Error;

/// A scene file (or a `--set` override) that cannot be run as written.
#[derive(Debug, Error)]
pub enum SceneError {
    #[error("{file}: cannot read: {cause}")]
    Read {
        file: PathBuf,
        cause: std::io::Error,
    },
    /// TOML syntax, an unknown key or a wrong type; `message` names the key and line.
    #[error("{file}: {message}")]
    Parse { file: PathBuf, message: String },
    /// A value that parses but is not usable.
    #[error("{file}: key `{key}`: {reason}")]
    Invalid {
        file: PathBuf,
        key: String,
        reason: String,
    },
    #[error("--set {assignment}: {reason}")]
    Override { assignment: String, reason: String },
    /// One point of a sweep (`smelt sweep`) that its scene refuses.
    #[error("{file}: point {point}: {reason}")]
    Point {
        file: PathBuf,
        point: String,
        reason: String,
    },
}

/// Adapter, device or resource problems.
#[derive(Debug, Error)]
pub enum GpuError {
    #[error("no graphics adapter found{hint}")]
    NoAdapter { hint: String },
    #[error("environment variable SMELT_ADAPTER={value} is not one of auto, gpu, software")]
    Choice { value: String },
    #[error("cannot open device on {adapter}: {reason}")]
    Device { adapter: String, reason: String },
    #[error(
        "{what} needs {needed} {unit} but the adapter {adapter} allows {limit} ({limit_name}); {hint}"
    )]
    Limit {
        what: String,
        needed: u64,
        limit: u64,
        /// What `needed` and `limit` count ("bytes", "workgroups", ...).
        unit: &'static str,
        limit_name: &'static str,
        adapter: String,
        hint: String,
    },
    #[error("reading results back from the GPU failed: {0}")]
    Readback(String),
}

/// A run that stopped because the simulation became invalid.
#[derive(Debug, Error)]
pub enum SimError {
    #[error("unstable at step {step} (t = {time:.6} s): {diagnosis}")]
    Unstable {
        step: u64,
        time: f64,
        diagnosis: String,
    },
}

/// Files the run writes.
#[derive(Debug, Error)]
pub enum OutputError {
    #[error("{path}: {cause}")]
    Io {
        path: PathBuf,
        cause: std::io::Error,
    },
    #[error("{path}: cannot create the output folder: {cause}")]
    Folder {
        path: PathBuf,
        cause: std::io::Error,
    },
    #[error("{path}: {reason}")]
    Checkpoint { path: PathBuf, reason: String },
    /// A saved run's file (run.json, a frame) that cannot be used.
    #[error("{path}: {reason}")]
    Saved { path: PathBuf, reason: String },
}

impl OutputError {
    pub fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> OutputError {
        let path = path.into();
        move |cause| OutputError::Io { path, cause }
    }
}

/// Any error of the library, for callers that handle them alike.
#[derive(Debug, Error)]
pub enum Error {
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error(transparent)]
    Gpu(#[from] GpuError),
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error(transparent)]
    Output(#[from] OutputError),
}
