//! Loading a scene file: TOML parsing, `--set KEY=VALUE` overrides, errors that name the
//! assignment or the place in the file.

use super::materials;
use super::render::check_render;
use super::resolve::resolve;
use super::schema::Scene;
use super::setup::Setup;
use crate::error::SceneError;
use std::path::Path;

/// Reads a scene file, applies `--set KEY=VALUE` overrides in order and validates the result.
pub fn load(file: &Path, overrides: &[String]) -> Result<Setup, SceneError> {
    load_from(file, overrides, "on the command line")
}

/// `load` with overrides that came from `origin` ("on the command line", "in the sweep"),
/// as an error about a value they set says.
pub fn load_from(file: &Path, overrides: &[String], origin: &str) -> Result<Setup, SceneError> {
    let scene = parse(file, overrides)?;
    resolve(file, scene).map_err(|e| named_origin(e, overrides, origin))
}

/// The scene file with its overrides applied, parsed but not resolved: no particle sampled
/// (so that a scene can be sized against an adapter first, `sim::budget::precheck`).
pub fn parse(file: &Path, overrides: &[String]) -> Result<Scene, SceneError> {
    let text = std::fs::read_to_string(file).map_err(|cause| SceneError::Read {
        file: file.to_path_buf(),
        cause,
    })?;
    let mut scene: Scene = toml::from_str(&text).map_err(|e| SceneError::Parse {
        file: file.to_path_buf(),
        message: parse_error(&text, &e),
    })?;
    if !overrides.is_empty() {
        scene = apply_overrides(toml::from_str(&text).expect("parsed above"), overrides)?;
    }
    if scene.name.is_empty() {
        scene.name = file
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
    }
    Ok(scene)
}

/// A value that an assignment set (the key itself or a table holding it; the last such
/// assignment) is named as such: `key `particle_radius`: must be a positive number (got -1),
/// set on the command line by particle_radius=-1`.
fn named_origin(e: SceneError, overrides: &[String], origin: &str) -> SceneError {
    let SceneError::Invalid { file, key, reason } = e else {
        return e;
    };
    // "fluid[0].shape.min" is the assignment path "fluid.0.shape.min"
    let path = key.replace('[', ".").replace(']', "");
    let reason = match overrides.iter().rev().find(|a| {
        let target = a.split('=').next().unwrap_or("").trim();
        path == target || path.starts_with(&format!("{target}."))
    }) {
        Some(a) => format!("{reason}, set {origin} by {}", a.trim()),
        None => reason,
    };
    SceneError::Invalid { file, key, reason }
}

/// The scene with each assignment applied in turn; each is checked as it is applied, so an
/// error names the assignment that caused it. The scene's `render.range` is in its own
/// field's unit: an assignment that changes `render.field` drops it unless another gives one
/// (the picture then takes its frames' range).
fn apply_overrides(mut table: toml::Table, overrides: &[String]) -> Result<Scene, SceneError> {
    let key = |a: &String| a.split('=').next().map(str::trim).map(String::from);
    let ranged = overrides
        .iter()
        .any(|a| key(a).as_deref() == Some("render.range"));
    let field = |t: &toml::Table| t.get("render").and_then(|r| r.get("field")).cloned();
    let mut scene = None;
    for assignment in overrides {
        let before = field(&table);
        apply_override(&mut table, assignment)?;
        if !ranged && field(&table) != before {
            if let Some(toml::Value::Table(render)) = table.get_mut("render") {
                render.remove("range");
            }
        }
        scene = Some(toml::Value::Table(table.clone()).try_into().map_err(
            |e: toml::de::Error| SceneError::Override {
                assignment: assignment.clone(),
                reason: one_line(e.message()),
            },
        )?);
    }
    Ok(scene.expect("at least one assignment"))
}

/// "line 4, column 12 (`end_time = "soon"`): invalid type: string "soon", expected f64": the
/// place, the line as written (it names the key) and toml's reason, on one line (toml's own
/// text spreads a source excerpt with a caret over several).
pub fn parse_error(text: &str, e: &toml::de::Error) -> String {
    let message = one_line(e.message());
    let Some(span) = e.span() else {
        return message;
    };
    let start = span.start.min(text.len());
    let line_start = text[..start].rfind('\n').map_or(0, |k| k + 1);
    let line_end = text[start..].find('\n').map_or(text.len(), |k| start + k);
    let line = text[..start].matches('\n').count() + 1;
    let column = text[line_start..start].chars().count() + 1;
    let source = text[line_start..line_end].trim();
    if source.is_empty() {
        format!("line {line}, column {column}: {message}")
    } else {
        format!("line {line}, column {column} (`{source}`): {message}")
    }
}

/// toml's messages may span several lines; keep them readable in one.
fn one_line(msg: &str) -> String {
    msg.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && *l != "|")
        .collect::<Vec<_>>()
        .join(" ")
}

/// Sets the value at a dotted path (`time.cfl_factor`, `fluid.0.velocity`); the value is TOML
/// (`0.016`, `[1, 0, 0]`, `"water"`), a bare word counts as a string.
fn apply_override(table: &mut toml::Table, assignment: &str) -> Result<(), SceneError> {
    let err = |reason: String| SceneError::Override {
        assignment: assignment.into(),
        reason,
    };
    let (key, raw) = assignment
        .split_once('=')
        .ok_or_else(|| err("expected KEY=VALUE".into()))?;
    let (key, raw) = (key.trim(), raw.trim());
    let value = match toml::from_str::<toml::Table>(&format!("v = {raw}")) {
        Ok(mut t) => t.remove("v").expect("key v"),
        Err(_) => toml::Value::String(raw.to_string()),
    };
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(err(format!("`{key}` is not a dotted key path")));
    }
    // one property of a built-in material the file does not define
    // (`--set materials.water.viscosity=2e-3`): start from the built-in's other values
    if let ["materials", name, _, ..] = parts[..] {
        let materials = table
            .entry("materials")
            .or_insert_with(|| toml::Value::Table(Default::default()));
        if let toml::Value::Table(m) = materials {
            if !m.contains_key(name) {
                if let Some((_, builtin)) =
                    materials::builtin().into_iter().find(|(n, _)| *n == name)
                {
                    let value = toml::Value::try_from(builtin).expect("a material serialises");
                    m.insert(name.to_string(), value);
                }
            }
        }
    }
    let mut root = toml::Value::Table(std::mem::take(table));
    let result = set_path(&mut root, &parts, value).map_err(err);
    if let toml::Value::Table(t) = root {
        *table = t;
    }
    result
}

/// Walks tables by key and lists by index (`fluid.0`), creating missing tables.
fn set_path(node: &mut toml::Value, parts: &[&str], value: toml::Value) -> Result<(), String> {
    let Some((first, rest)) = parts.split_first() else {
        *node = value;
        return Ok(());
    };
    match node {
        toml::Value::Table(t) => {
            let child = t
                .entry(first.to_string())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            set_path(child, rest, value)
        }
        toml::Value::Array(items) => {
            let len = items.len();
            let index: usize = first
                .parse()
                .map_err(|_| format!("a list must be indexed by number, not `{first}`"))?;
            let child = items
                .get_mut(index)
                .ok_or_else(|| format!("the list has {len} entries, no index {index}"))?;
            set_path(child, rest, value)
        }
        _ => Err(format!("cannot descend into a value at `{first}`")),
    }
}

/// A scene already resolved once (from run.json), with `render.*` overrides applied and
/// checked like the file itself; `file` names where the scene came from in errors.
pub fn override_render(
    file: &Path,
    scene: &Scene,
    overrides: &[String],
) -> Result<Scene, SceneError> {
    if let Some(a) = overrides
        .iter()
        .find(|a| !a.trim_start().starts_with("render."))
    {
        return Err(SceneError::Override {
            assignment: a.clone(),
            reason: "a saved run can only change `render.*` values".into(),
        });
    }
    let scene = if overrides.is_empty() {
        scene.clone()
    } else {
        let table = match toml::Value::try_from(scene) {
            Ok(toml::Value::Table(t)) => t,
            _ => unreachable!("a scene serialises to a table"),
        };
        apply_overrides(table, overrides)?
    };
    check_render(file, &scene).map_err(|e| named_origin(e, overrides, "on the command line"))?;
    Ok(scene)
}
