//! Parameter studies (`smelt sweep`): a base scene and axes over its keys, expanded into points,
//! each a run with its own `--set` assignments in a folder named after its values. Every point
//! is checked as a scene before any runs (`Sweep::load`); `point` runs one (locally, or as a
//! Slurm array task), `table` gathers the runs into one CSV and one montage, `slurm` writes the
//! job-array scripts. Docs: docs/commands.md, "smelt sweep".

pub mod point;
pub mod schema;
pub mod slurm;
pub mod table;

use crate::error::SceneError;
use crate::scene::{self, Check};
use schema::{AxisFile, Combine, MontageFile, SlurmFile, Spacing, SweepFile, TableFile};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The manifest a sweep writes into its folder, read by `smelt sweep --gather`.
pub const MANIFEST: &str = "sweep.json";
/// The table of the runs.
pub const TABLE: &str = "sweep.csv";
/// The montage of the runs' last frames.
pub const MONTAGE: &str = "montage.png";

/// A checked sweep: its points, and what to gather from their runs.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Sweep {
    /// The sweep file.
    pub file: PathBuf,
    pub name: String,
    /// The base scene (as a path from the working directory).
    pub scene: PathBuf,
    /// Assignments of every point, before its own.
    pub set: Vec<String>,
    pub until: Option<f64>,
    pub axes: Vec<Axis>,
    pub combine: Combine,
    pub points: Vec<Point>,
    pub table: TableFile,
    pub montage: MontageFile,
    pub slurm: SlurmFile,
    /// The largest GPU memory estimate of any point (bytes), for the Slurm tasks' memory.
    pub memory_bytes: u64,
    /// The largest fluid particle count of any point.
    pub max_particles: usize,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Axis {
    pub key: String,
    pub label: String,
    /// Each value as TOML text (`0.02`, `"implicit"`, `[1.0, 0.0]`).
    pub values: Vec<String>,
    /// Each value as labels and the table show it (`implicit`).
    pub shown: Vec<String>,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Point {
    pub index: usize,
    /// This point's value of each axis, as TOML text.
    pub values: Vec<String>,
    /// `label=value` per axis, separated by spaces.
    pub label: String,
    /// Its run's folder inside the sweep's.
    pub folder: String,
    /// Its scene as resolved (what run.json records under `scene`): a run of another scene in
    /// the folder (the base scene edited since) is not this point's.
    pub scene: serde_json::Value,
}

impl Sweep {
    /// The sweep file parsed, its axes expanded and every point checked as a scene (particles
    /// sampled, methods planned), so that a bad value at any point is refused before a run
    /// starts, naming the point and the key.
    pub fn load(file: &Path) -> Result<Sweep, SceneError> {
        let text = std::fs::read_to_string(file).map_err(|cause| SceneError::Read {
            file: file.to_path_buf(),
            cause,
        })?;
        let f: SweepFile = toml::from_str(&text).map_err(|e| SceneError::Parse {
            file: file.to_path_buf(),
            message: scene::parse_error(&text, &e),
        })?;
        let c = Check { file };
        let axes = axes(&c, &f.axes)?;
        if let Some(t) = f.until {
            c.positive("until", t)?;
        }
        for (k, a) in f.set.iter().enumerate() {
            if !a.contains('=') {
                return c.fail(format!("set[{k}]"), format!("`{a}` is not KEY=VALUE"));
            }
        }
        for &n in &f.montage.size {
            if !(16..=8192).contains(&n) {
                return c.fail(
                    "montage.size",
                    format!("each side 16 to 8192 pixels (got {n})"),
                );
            }
        }
        if f.montage.columns == Some(0) {
            return c.fail("montage.columns", "must be at least 1");
        }
        if let Some(cpus) = f.slurm.cpus {
            if !(1..=1024).contains(&cpus) {
                return c.fail("slurm.cpus", format!("1 to 1024 (got {cpus})"));
            }
        }
        let points = points(&c, &axes, f.combine)?;
        // absolute, so that array tasks started elsewhere find it
        let scene = file.parent().unwrap_or(Path::new("")).join(&f.scene);
        let scene = std::path::absolute(&scene).unwrap_or(scene);
        let name = if f.name.is_empty() {
            file.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default()
        } else {
            f.name.clone()
        };
        if name.is_empty() || sanitised(&name) != name {
            return c.fail(
                "name",
                format!("`{name}` names a folder: letters, digits and ._=+- only"),
            );
        }
        let mut sweep = Sweep {
            file: std::path::absolute(file).unwrap_or(file.to_path_buf()),
            name,
            scene,
            set: f.set.clone(),
            until: f.until,
            axes,
            combine: f.combine,
            points,
            table: f.table.clone(),
            montage: f.montage.clone(),
            slurm: f.slurm.clone(),
            memory_bytes: 0,
            max_particles: 0,
        };
        sweep.check_points()?;
        Ok(sweep)
    }

    /// The assignments of one point: the sweep's own, then the point's values.
    pub fn overrides(&self, p: &Point) -> Vec<String> {
        self.set
            .iter()
            .cloned()
            .chain(
                self.axes
                    .iter()
                    .zip(&p.values)
                    .map(|(a, v)| format!("{}={v}", a.key)),
            )
            .collect()
    }

    /// Tiles per row of the montage.
    pub fn columns(&self) -> u32 {
        if let Some(c) = self.montage.columns {
            return c;
        }
        match self.axes.last() {
            Some(last) if self.axes.len() > 1 && self.combine == Combine::Product => {
                last.values.len() as u32
            }
            _ => (self.points.len() as f64).sqrt().ceil() as u32,
        }
    }

    /// Each point as a scene, and the table's columns against what its runs will write.
    fn check_points(&mut self) -> Result<(), SceneError> {
        let file = self.file.clone();
        let c = Check { file: &file };
        for k in 0..self.points.len() {
            let p = &self.points[k];
            let axes = &self.axes;
            let at = |e: SceneError| {
                // an assignment the scene refuses: name the sweep's key that made it
                let origin = match &e {
                    SceneError::Override { assignment, .. } => {
                        let key = assignment.split('=').next().unwrap_or("").trim();
                        match axes.iter().position(|a| a.key == key) {
                            Some(k) => format!("axis[{k}].key `{key}`: "),
                            None => "set: ".to_string(),
                        }
                    }
                    _ => String::new(),
                };
                SceneError::Point {
                    file: file.clone(),
                    point: format!("{} ({})", p.index, p.label),
                    reason: format!("{origin}{e}"),
                }
            };
            let setup =
                scene::load_from(&self.scene, &self.overrides(p), "in the sweep").map_err(at)?;
            let schedule = crate::sim::schedule::Schedule::new(&setup).map_err(at)?;
            let mut stats: Vec<&str> = crate::run::STATS_HEADER.to_vec();
            for m in &schedule.methods {
                stats.extend(m.columns(&setup));
            }
            for s in &self.table.stats {
                if !stats.contains(&s.as_str()) {
                    return c.fail(
                        "table.stats",
                        format!(
                            "stats.csv of point {} ({}) has no column `{s}`; it has {}",
                            p.index,
                            p.label,
                            stats.join(", ")
                        ),
                    );
                }
            }
            let probes: Vec<&str> = setup.scene.probes.iter().map(|q| q.name()).collect();
            if self.table.probes.is_none() {
                // the default: every probe of the first point's scene
                self.table.probes = Some(probes.iter().map(|s| s.to_string()).collect());
            }
            for s in self.table.probes.iter().flatten() {
                if !probes.contains(&s.as_str()) {
                    return c.fail(
                        "table.probes",
                        format!(
                            "the scene of point {} ({}) has no probe `{s}`; it has {}",
                            p.index,
                            p.label,
                            if probes.is_empty() {
                                "none".to_string()
                            } else {
                                probes.join(", ")
                            }
                        ),
                    );
                }
            }
            if k == 0 {
                // the tiles' render settings, checked on the first point's scene
                scene::override_render(&file, &setup.scene, &self.montage.set)
                    .map_err(|e| c.error("montage.set", e.to_string()))?;
            }
            self.memory_bytes = self
                .memory_bytes
                .max(crate::sim::MemoryEstimate::of(&setup).total_bytes);
            self.max_particles = self.max_particles.max(setup.fluid_positions.len());
            self.points[k].scene = serde_json::to_value(&setup.scene).expect("a scene serialises");
        }
        Ok(())
    }
}

/// The axes with their values as TOML text, each checked.
fn axes(c: &Check, files: &[AxisFile]) -> Result<Vec<Axis>, SceneError> {
    if files.is_empty() {
        return c.fail("axis", "a sweep needs at least one [[axis]]");
    }
    let mut axes: Vec<Axis> = Vec::new();
    for (k, a) in files.iter().enumerate() {
        let key = |name: &str| format!("axis[{k}].{name}");
        if a.key.is_empty() || a.key.split('.').any(|p| p.is_empty()) {
            return c.fail(key("key"), format!("`{}` is not a dotted key path", a.key));
        }
        let values = match (&a.values, &a.lin, &a.log) {
            (Some(v), None, None) => v.clone(),
            (None, Some(s), None) => spaced(c, &key("lin"), s, false)?,
            (None, None, Some(s)) => spaced(c, &key("log"), s, true)?,
            _ => return c.fail(key("values"), "give exactly one of values, lin and log"),
        };
        if values.is_empty() {
            return c.fail(key("values"), "an axis needs at least one value");
        }
        let label = a
            .label
            .clone()
            .unwrap_or_else(|| a.key.rsplit('.').next().unwrap_or(&a.key).to_string());
        if label.is_empty() {
            return c.fail(key("label"), "must not be empty");
        }
        if let Some(other) = axes.iter().find(|o| o.label == label || o.key == a.key) {
            return c.fail(
                key("label"),
                format!(
                    "`{label}` ({}) is also the label or key of the axis of `{}`: give each axis its own `label` and key",
                    a.key, other.key
                ),
            );
        }
        let text: Vec<String> = values.iter().map(value_text).collect();
        if let Some(k) = (1..text.len()).find(|&k| text[..k].contains(&text[k])) {
            return c.fail(
                key("values"),
                format!("the value {} is there twice (entry {k})", text[k]),
            );
        }
        axes.push(Axis {
            key: a.key.clone(),
            label,
            shown: values.iter().map(shown).collect(),
            values: text,
        });
    }
    Ok(axes)
}

/// `count` values from `from` to `to`, evenly in value or in log, rounded to 12 significant
/// digits (0.1 + 0.2 is written 0.3).
fn spaced(c: &Check, key: &str, s: &Spacing, log: bool) -> Result<Vec<toml::Value>, SceneError> {
    if !(1..=1000).contains(&s.count) {
        return c.fail(
            format!("{key}.count"),
            format!("1 to 1000 (got {})", s.count),
        );
    }
    let number = |name: &str, v: &toml::Value| match v {
        toml::Value::Integer(i) => Ok(*i as f64),
        toml::Value::Float(x) if x.is_finite() => Ok(*x),
        _ => c.fail(
            format!("{key}.{name}"),
            format!("must be a finite number (got {v})"),
        ),
    };
    let (from, to) = (number("from", &s.from)?, number("to", &s.to)?);
    if s.count == 1 && from != to {
        return c.fail(
            format!("{key}.count"),
            "one value leaves `to` out: give count >= 2, or from = to",
        );
    }
    if log && !(from > 0.0 && to > 0.0) {
        return c.fail(
            key.to_string(),
            format!("a log spacing needs both ends above 0 (got {from} and {to})"),
        );
    }
    let integers = !log && s.from.is_integer() && s.to.is_integer();
    let n = s.count as f64;
    Ok((0..s.count)
        .map(|i| {
            let t = if s.count == 1 {
                0.0
            } else {
                i as f64 / (n - 1.0)
            };
            let x = if log {
                from * (to / from).powf(t)
            } else {
                from + (to - from) * t
            };
            if integers {
                toml::Value::Integer(x.round() as i64)
            } else {
                toml::Value::Float(format!("{x:.11e}").parse().expect("a formatted float"))
            }
        })
        .collect())
}

/// A value as `--set` takes it: TOML text.
fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(x) => format!("{x:?}"),
        other => other.to_string(),
    }
}

/// The points: every combination (the first axis slowest) or the axes zipped.
fn points(c: &Check, axes: &[Axis], combine: Combine) -> Result<Vec<Point>, SceneError> {
    let picks: Vec<Vec<usize>> = match combine {
        Combine::Zip => {
            let n = axes[0].values.len();
            if let Some((k, a)) = axes.iter().enumerate().find(|(_, a)| a.values.len() != n) {
                return c.fail(
                    format!("axis[{k}].values"),
                    format!(
                        "combine = \"zip\" needs axes of equal length: `{}` has {} values, `{}` {n}",
                        a.key,
                        a.values.len(),
                        axes[0].key
                    ),
                );
            }
            (0..n).map(|i| vec![i; axes.len()]).collect()
        }
        Combine::Product => {
            let mut picks = vec![Vec::new()];
            for a in axes {
                picks = picks
                    .into_iter()
                    .flat_map(|p| {
                        (0..a.values.len()).map(move |i| {
                            let mut q = p.clone();
                            q.push(i);
                            q
                        })
                    })
                    .collect();
            }
            picks
        }
    };
    const MAX_POINTS: usize = 100_000;
    if picks.len() > MAX_POINTS {
        return c.fail(
            "axis",
            format!("{} points; at most {MAX_POINTS}", picks.len()),
        );
    }
    let width = (picks.len().max(1) - 1).to_string().len().max(3);
    Ok(picks
        .into_iter()
        .enumerate()
        .map(|(index, pick)| {
            let values: Vec<String> = pick
                .iter()
                .zip(axes)
                .map(|(&i, a)| a.values[i].clone())
                .collect();
            let parts: Vec<String> = pick
                .iter()
                .zip(axes)
                .map(|(&i, a)| format!("{}={}", a.label, a.shown[i]))
                .collect();
            let folder = format!("{index:0width$}_{}", sanitised(&parts.join("_")));
            Point {
                index,
                values,
                label: parts.join(" "),
                folder,
                scene: serde_json::Value::Null,
            }
        })
        .collect())
}

/// A value as a person reads it: a string as its text, other values as TOML, on one line.
fn shown(v: &toml::Value) -> String {
    let text = match v {
        toml::Value::String(s) => s.clone(),
        other => value_text(other),
    };
    text.chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect()
}

/// A folder name: letters, digits and `._=+-`; anything else becomes `_`, at most 120 characters.
fn sanitised(s: &str) -> String {
    s.chars()
        .map(|ch| {
            if ch.is_ascii_alphanumeric() || "._=+-".contains(ch) {
                ch
            } else {
                '_'
            }
        })
        .take(120)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(key: &str, values: &[&str]) -> Axis {
        Axis {
            key: key.into(),
            label: key.rsplit('.').next().unwrap().into(),
            values: values.iter().map(|v| v.to_string()).collect(),
            shown: values
                .iter()
                .map(|v| v.trim_matches('"').to_string())
                .collect(),
        }
    }

    #[test]
    fn product_runs_the_first_axis_slowest_and_zip_pairs() {
        let c = Check {
            file: Path::new("s.toml"),
        };
        let axes = [
            axis("particle_radius", &["0.02", "0.01"]),
            axis("heat.solver", &["\"explicit\"", "\"implicit\""]),
        ];
        let p = points(&c, &axes, Combine::Product).unwrap();
        let labels: Vec<&str> = p.iter().map(|p| p.label.as_str()).collect();
        assert_eq!(
            labels,
            [
                "particle_radius=0.02 solver=explicit",
                "particle_radius=0.02 solver=implicit",
                "particle_radius=0.01 solver=explicit",
                "particle_radius=0.01 solver=implicit"
            ]
        );
        assert_eq!(p[3].folder, "003_particle_radius=0.01_solver=implicit");
        let z = points(&c, &axes, Combine::Zip).unwrap();
        assert_eq!(z.len(), 2);
        assert_eq!(z[1].values, ["0.01", "\"implicit\""]);
        let short = [axis("a", &["1"]), axis("b", &["1", "2"])];
        let e = points(&c, &short, Combine::Zip).unwrap_err().to_string();
        assert!(
            e.contains("axis[1].values") && e.contains("equal length"),
            "{e}"
        );
    }

    #[test]
    fn spacings_include_both_ends_without_float_noise() {
        let c = Check {
            file: Path::new("s.toml"),
        };
        let s = |from: toml::Value, to: toml::Value, count| Spacing { from, to, count };
        let lin = spaced(&c, "lin", &s(0.1.into(), 0.3.into(), 3), false).unwrap();
        let text: Vec<String> = lin.iter().map(value_text).collect();
        assert_eq!(text, ["0.1", "0.2", "0.3"]);
        let log = spaced(&c, "log", &s(1e-3.into(), 1e-1.into(), 3), true).unwrap();
        let text: Vec<String> = log.iter().map(value_text).collect();
        assert_eq!(text, ["0.001", "0.01", "0.1"]);
        let ints = spaced(&c, "lin", &s(10.into(), 40.into(), 4), false).unwrap();
        let text: Vec<String> = ints.iter().map(value_text).collect();
        assert_eq!(text, ["10", "20", "30", "40"]);
        let e = spaced(&c, "axis[0].log", &s(0.into(), 1.into(), 2), true).unwrap_err();
        assert!(e.to_string().contains("above 0"), "{e}");
        let e = spaced(&c, "axis[0].lin", &s(0.into(), 1.into(), 0), false).unwrap_err();
        assert!(e.to_string().contains("axis[0].lin.count"), "{e}");
        let e = spaced(&c, "axis[0].lin", &s(0.into(), 1.into(), 1), false).unwrap_err();
        assert!(e.to_string().contains("leaves `to` out"), "{e}");
    }

    #[test]
    fn folder_names_keep_only_safe_characters() {
        assert_eq!(sanitised("velocity=[1, 0]/x"), "velocity=_1__0__x");
    }
}
