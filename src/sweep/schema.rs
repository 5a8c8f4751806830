//! The sweep file format (TOML). Unknown keys are refused with their name and line.

use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// A parameter study: a base scene and axes over its keys.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// The base scene, a path relative to the sweep file. Required.
    pub scene: PathBuf,
    /// The study's name (the default output folder is out/sweeps/NAME). Default: the sweep
    /// file's name without extension.
    #[serde(default)]
    pub name: String,
    /// How the axes combine into points: "product" (every combination, the first axis
    /// slowest) or "zip" (the i-th values of every axis together; all axes equally long).
    /// Default "product".
    #[serde(default)]
    pub combine: Combine,
    /// Assignments applied to every point before its own, as `smelt run --set`
    /// (`"time.dt_max=0.002"`). Default: none.
    #[serde(default)]
    pub set: Vec<String>,
    /// Every run ends at the first step that reaches this time (s, above 0), as
    /// `smelt run --until`. Default: the scene's end_time.
    #[serde(default)]
    pub until: Option<f64>,
    /// The axes, at least one (`[[axis]]`).
    #[serde(default, rename = "axis")]
    pub axes: Vec<AxisFile>,
    /// What the table holds besides the parameters.
    #[serde(default)]
    pub table: TableFile,
    /// The montage of the runs' last frames.
    #[serde(default)]
    pub montage: MontageFile,
    /// Resources of each job-array task (`smelt sweep --slurm`).
    #[serde(default)]
    pub slurm: SlurmFile,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Combine {
    #[default]
    Product,
    Zip,
}

/// One axis: a scene key and its values, given as a list or spaced between two ends.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisFile {
    /// A scene key as `--set` names it (`particle_radius`, `fluid.0.temperature`,
    /// `pressure.density_error_percent`). Required.
    pub key: String,
    /// Its name in folder names, the table's header and the montage. Default: the key's last
    /// part (`temperature` for `fluid.0.temperature`).
    #[serde(default)]
    pub label: Option<String>,
    /// The values, any TOML values the key takes (`[0.02, 0.01]`, `["explicit", "implicit"]`).
    /// Exactly one of `values`, `lin` and `log`.
    #[serde(default)]
    pub values: Option<Vec<toml::Value>>,
    /// `count` values evenly spaced from `from` to `to`, both included (integers if both ends
    /// are integers).
    #[serde(default)]
    pub lin: Option<Spacing>,
    /// `count` values spaced evenly in log from `from` to `to`, both included (both above 0).
    #[serde(default)]
    pub log: Option<Spacing>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spacing {
    /// First value. Required.
    pub from: toml::Value,
    /// Last value. Required.
    pub to: toml::Value,
    /// How many values, 1 to 1000 (1: `from` alone). Required.
    pub count: u32,
}

#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TableFile {
    /// stats.csv columns whose last row goes into the table (`["pressure_iterations",
    /// "density_error_avg_percent"]`). Default: none (the table always has status, steps,
    /// time_s and wall_s).
    #[serde(default)]
    pub stats: Vec<String>,
    /// probes.csv columns (probe names) whose last row goes into the table. Default: every
    /// probe of the scene.
    #[serde(default)]
    pub probes: Option<Vec<String>>,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct MontageFile {
    /// Each tile's size in pixels (width, height; 16 to 8192). Default [640, 360].
    pub size: [u32; 2],
    /// `render.*` assignments for the tiles, as `smelt render --set` (`"render.range=[0,5]"`,
    /// one colour range for every run). Default: none (each run's `[render]` table).
    pub set: Vec<String>,
    /// Tiles per row. Default: the last axis's length for a product of two or more axes
    /// (one row per value of the axes before it), else about the square root of the count.
    pub columns: Option<u32>,
}

impl Default for MontageFile {
    fn default() -> Self {
        MontageFile {
            size: [640, 360],
            set: Vec::new(),
            columns: None,
        }
    }
}

#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SlurmFile {
    /// `--time` of each task (`"01:00:00"`). Default: the partition's limit.
    #[serde(default)]
    pub time: Option<String>,
    /// `--partition`. Default: the cluster's default partition.
    #[serde(default)]
    pub partition: Option<String>,
    /// `--cpus-per-task`, 1 to 1024. Default 2.
    #[serde(default)]
    pub cpus: Option<u32>,
    /// GPUs per task (`--gres=gpu:N`); 0 runs on the software adapter. Default 0.
    #[serde(default)]
    pub gpus: u32,
    /// Further `#SBATCH` options, each as written after `#SBATCH` (`"--account=weld"`).
    /// Default: none.
    #[serde(default)]
    pub options: Vec<String>,
}
