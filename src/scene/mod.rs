//! Scenes: the TOML schema, loading with `--set` overrides, validation with errors that name
//! file, key and reason, and the resolved setup (particles sampled, derived quantities).

pub mod materials;
pub mod sampling;
pub mod schema;

use crate::error::SceneError;
use glam::DVec3;
pub use materials::{water, EnthalpyTable};
pub use schema::*;
use std::path::{Path, PathBuf};

/// A fluid body's particles: ids `start..end` (ids are the initial particle order).
#[derive(Clone, Debug, serde::Serialize)]
pub struct BodyRange {
    pub name: String,
    pub start: u32,
    pub end: u32,
}

/// A scene with everything derived that the simulation needs.
#[derive(Clone, Debug)]
pub struct Setup {
    pub file: PathBuf,
    pub scene: Scene,
    pub dim: u32,
    pub radius: f64,
    /// Support radius h = 4R (m).
    pub h: f64,
    /// Rest density rho0 of the fluid (kg/m^3).
    pub rest_density: f64,
    /// Fluid particle mass rho0 (2R)^d / (sum of W over the lattice of spacing 2R times (2R)^d)
    /// (kg): the sampled lattice starts at rest density.
    pub mass: f64,
    /// Kinematic viscosity mu / rho0 (m^2/s) of the first fluid body's material (a table's
    /// first row); with `viscosity_from_temperature` the viscosity stage takes mu(T) instead.
    pub kinematic_viscosity: f64,
    /// The viscosity stage takes each particle's mu(T) from its material's table (with [heat]:
    /// some fluid material has a viscosity table, or the fluid materials' viscosities differ).
    pub viscosity_from_temperature: bool,
    pub gravity: DVec3,
    pub domain_min: DVec3,
    pub domain_max: DVec3,
    pub fluid_positions: Vec<DVec3>,
    pub fluid_velocities: Vec<DVec3>,
    pub bodies: Vec<BodyRange>,
    pub boundary_positions: Vec<DVec3>,
    /// Per boundary particle: the slot of its body in `force_bodies`, u32::MAX if no force
    /// probe reads that body.
    pub boundary_force_slot: Vec<u32>,
    /// The boundary bodies that force probes read, by name, in slot order.
    pub force_bodies: Vec<String>,
    /// Neighbour grid: cells of size h over the domain.
    pub grid_dims: [u32; 3],
    /// With [heat]: what the thermal stage starts from.
    pub thermal: Option<ThermalSetup>,
}

/// The heat stage's inputs, resolved from the scene.
#[derive(Clone, Debug)]
pub struct ThermalSetup {
    /// The enthalpy table of each material, in order of first use by the fluid bodies, then
    /// by the conducting walls.
    pub tables: Vec<EnthalpyTable>,
    /// Per fluid particle (id order): its material, an index into `tables`.
    pub material: Vec<u32>,
    /// Initial specific enthalpy per fluid particle (J/kg), in id order.
    pub enthalpy: Vec<f64>,
    /// Per fluid particle: held at its initial temperature (prescribed-temperature body).
    pub held: Vec<bool>,
    /// Per boundary particle: its wall's fixed temperature (K), NaN for an insulated wall; a
    /// conducting wall's initial temperature.
    pub boundary_temperature: Vec<f64>,
    /// Per boundary particle: the index into `tables` of its wall's material if the wall
    /// conducts, None for a held or insulated wall.
    pub boundary_material: Vec<Option<u32>>,
    /// Per boundary particle of a conducting wall: its initial specific enthalpy (J/kg); 0
    /// for the others.
    pub boundary_enthalpy: Vec<f64>,
    /// The density of each table's material (kg/m^3): a conducting wall's particle holds the
    /// heat rho V_b h in its Akinci volume V_b.
    pub densities: Vec<f64>,
    /// The explicit solver's largest stable step (s).
    pub dt_limit: f64,
    /// The heat sources, resolved.
    pub sources: Vec<SourceSetup>,
}

/// A heat source as the GPU takes it (shaders/enthalpy_sources.wgsl `HeatSource`).
#[derive(Clone, Debug, PartialEq)]
pub struct SourceSetup {
    /// 0 Gaussian surface flux, 1 Goldak double ellipsoid.
    pub kind: u32,
    /// At t = 0 (m).
    pub position: DVec3,
    /// m/s.
    pub velocity: DVec3,
    /// Unit arc direction (Gaussian).
    pub direction: DVec3,
    /// Gaussian: power (W or W/m), r_q. Goldak: power, a_front, a_rear, b, c, f_front, f_rear.
    pub params: [f64; 7],
}

/// Default initial temperature of a fluid body with [heat] (K).
pub const DEFAULT_TEMPERATURE: f64 = 293.15;

/// Reads a scene file, applies `--set KEY=VALUE` overrides in order and validates the result.
pub fn load(file: &Path, overrides: &[String]) -> Result<Setup, SceneError> {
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
    resolve(file, scene).map_err(|e| from_command_line(e, overrides))
}

/// A value that an assignment on the command line set (the key itself or a table holding it;
/// the last such assignment) is named as such: `key `particle_radius`: must be a positive
/// number (got -1), set on the command line by particle_radius=-1`.
fn from_command_line(e: SceneError, overrides: &[String]) -> SceneError {
    let SceneError::Invalid { file, key, reason } = e else {
        return e;
    };
    // "fluid[0].shape.min" is the assignment path "fluid.0.shape.min"
    let path = key.replace('[', ".").replace(']', "");
    let reason = match overrides.iter().rev().find(|a| {
        let target = a.split('=').next().unwrap_or("").trim();
        path == target || path.starts_with(&format!("{target}."))
    }) {
        Some(a) => format!("{reason}, set on the command line by {}", a.trim()),
        None => reason,
    };
    SceneError::Invalid { file, key, reason }
}

/// What a valid scene may still do other than its user expects, one line each (printed by
/// `smelt check` and at the start of `smelt run`): a heat source whose Gaussian is narrower
/// than 1.25 R (its standard deviation: r_q, or a Goldak semi-axis / sqrt 6) is sampled by few
/// particles, which then receive only part of its power (3D slab at R = 0.5 mm, 500 W: a
/// Goldak source of 1 mm semi-axes, sigma = 0.8 R, delivered 396 W; 1.25 mm, sigma = 1.02 R,
/// 483 W; 2 mm, sigma = 1.6 R, 500 W).
pub fn warnings(setup: &Setup) -> Vec<String> {
    let limit = 1.25 * setup.radius;
    let mut out = Vec::new();
    for (i, source) in setup.scene.heat_sources.iter().enumerate() {
        let sigma = match source {
            HeatSource::GaussianSurface { radius, .. } => *radius,
            HeatSource::Goldak {
                a_front,
                a_rear,
                b,
                c,
                ..
            } => a_front.min(*a_rear).min(*b).min(*c) / 6f64.sqrt(),
        };
        if sigma < limit {
            out.push(format!(
                "heat_source[{i}]: its Gaussian's standard deviation, {sigma:.3e} m, is below \
                 1.25 R = {limit:.3e} m: few particles sample it and they receive only part of \
                 its power; use smaller particles or a wider source"
            ));
        }
    }
    out
}

/// The scene with each assignment applied in turn; each is checked as it is applied, so an
/// error names the assignment that caused it.
fn apply_overrides(mut table: toml::Table, overrides: &[String]) -> Result<Scene, SceneError> {
    let mut scene = None;
    for assignment in overrides {
        apply_override(&mut table, assignment)?;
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
fn parse_error(text: &str, e: &toml::de::Error) -> String {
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
    check_render(file, &scene.render, scene.heat.is_some())
        .map_err(|e| from_command_line(e, overrides))?;
    Ok(scene)
}

/// Checks the `[render]` table (`heat`: whether the scene has [heat]).
pub fn check_render(file: &Path, r: &Render, heat: bool) -> Result<(), SceneError> {
    let c = Check { file };
    if r.field.needs_heat() && !heat {
        return c.fail(
            "render.field",
            format!("`{}` exists only in a scene with [heat]", r.field.label().0),
        );
    }
    for (k, v) in ["width", "height"].iter().zip(r.size) {
        if !(16..=8192).contains(&v) {
            return c.fail(
                "render.size",
                format!("{k} must be 16 to 8192 pixels (got {v})"),
            );
        }
    }
    if !(1..=4).contains(&r.supersample) {
        return c.fail(
            "render.supersample",
            format!("must be 1 to 4 (got {})", r.supersample),
        );
    }
    if let Some([lo, hi]) = r.range {
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return c.fail(
                "render.range",
                format!("needs finite min < max (got [{lo}, {hi}])"),
            );
        }
    }
    if !(0.0..=25.0).contains(&r.range_clip_percent) {
        return c.fail(
            "render.range_clip_percent",
            format!("must be 0 to 25 % (got {})", r.range_clip_percent),
        );
    }
    if r.background.iter().any(|x| !(0.0..=1.0).contains(x)) {
        return c.fail("render.background", "components must be in 0..1");
    }
    let cam = &r.camera;
    for (key, v) in [
        ("render.camera.position", &cam.position),
        ("render.camera.target", &cam.target),
        ("render.camera.up", &cam.up),
    ] {
        if let Some(v) = v {
            c.vector3(key, v)?;
        }
    }
    if let (Some(p), Some(t)) = (&cam.position, &cam.target) {
        if sampling::vec(p) == sampling::vec(t) {
            return c.fail(
                "render.camera.target",
                "must differ from the camera position",
            );
        }
    }
    if let Some(up) = &cam.up {
        if sampling::vec(up).length() == 0.0 {
            return c.fail("render.camera.up", "must not be zero");
        }
    }
    if let Some(f) = cam.fov_deg {
        if !(1.0..=150.0).contains(&f) {
            return c.fail(
                "render.camera.fov_deg",
                format!("must be 1 to 150 (got {f})"),
            );
        }
    }
    if let Some(e) = cam.extent {
        c.positive("render.camera.extent", e)?;
    }
    if let Some(clip) = &r.clip {
        c.vector3("render.clip.point", &clip.point)?;
        if c.vector3("render.clip.normal", &clip.normal)?.length() == 0.0 {
            return c.fail("render.clip.normal", "must not be zero");
        }
    }
    Ok(())
}

struct Check<'a> {
    file: &'a Path,
}

impl Check<'_> {
    fn fail<T>(&self, key: impl Into<String>, reason: impl Into<String>) -> Result<T, SceneError> {
        Err(SceneError::Invalid {
            file: self.file.to_path_buf(),
            key: key.into(),
            reason: reason.into(),
        })
    }

    fn positive(&self, key: &str, v: f64) -> Result<(), SceneError> {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            self.fail(key, format!("must be a positive number (got {v})"))
        }
    }

    fn vector(&self, key: &str, v: &[f64], dim: u32) -> Result<DVec3, SceneError> {
        if v.len() != dim as usize {
            return self.fail(
                key,
                format!("needs {dim} components in a {dim}D scene (got {})", v.len()),
            );
        }
        if v.iter().any(|x| !x.is_finite()) {
            return self.fail(key, "components must be finite numbers");
        }
        Ok(sampling::vec(v))
    }

    /// A point or direction of the pictures' 3D view: three components in every scene (a 2D
    /// scene lies in the z = 0 plane).
    fn vector3(&self, key: &str, v: &[f64]) -> Result<DVec3, SceneError> {
        if v.len() != 3 {
            return self.fail(
                key,
                format!(
                    "needs 3 components, also in a 2D scene, which lies in the z = 0 plane (got {})",
                    v.len()
                ),
            );
        }
        self.vector(key, v, 3)
    }

    fn inside(
        &self,
        key: &str,
        lo: DVec3,
        hi: DVec3,
        dmin: DVec3,
        dmax: DVec3,
        dim: u32,
    ) -> Result<(), SceneError> {
        let n = dim as usize;
        let out = (0..n).any(|a| lo[a] < dmin[a] - 1e-9 || hi[a] > dmax[a] + 1e-9);
        if out {
            let f = |v: DVec3| format!("{:?}", &v.to_array()[..n]);
            return self.fail(
                key,
                format!(
                    "body spans {} .. {}, outside the domain {} .. {}",
                    f(lo),
                    f(hi),
                    f(dmin),
                    f(dmax)
                ),
            );
        }
        Ok(())
    }
}

fn resolve(file: &Path, mut scene: Scene) -> Result<Setup, SceneError> {
    let c = Check { file };
    let dim = scene.dimension;
    if dim != 2 && dim != 3 {
        return c.fail("dimension", format!("must be 2 or 3 (got {dim})"));
    }
    c.positive("particle_radius", scene.particle_radius)?;
    if !(scene.end_time.is_finite() && scene.end_time >= 0.0) {
        return c.fail(
            "end_time",
            format!(
                "must be a non-negative number of seconds (got {})",
                scene.end_time
            ),
        );
    }
    let radius = scene.particle_radius;
    let h = 4.0 * radius;
    let gravity = match &scene.gravity {
        Some(g) => c.vector("gravity", g, dim)?,
        None => DVec3::new(0.0, -9.81, 0.0),
    };
    let dmin = c.vector("domain.min", &scene.domain.min, dim)?;
    let dmax = c.vector("domain.max", &scene.domain.max, dim)?;
    for a in 0..dim as usize {
        if dmax[a] - dmin[a] < 2.0 * h {
            return c.fail(
                "domain.max",
                "must exceed domain.min by at least two support radii (8R) on every axis",
            );
        }
    }
    for (name, m) in materials::builtin() {
        scene.materials.entry(name.into()).or_insert(m);
    }
    for (name, m) in &scene.materials {
        let key = format!("materials.{name}.density");
        if let Property::Table(_) = m.density {
            return c.fail(
                key,
                "a table over temperature needs volume contraction (rho(T)), which this \
                 version does not model; give a constant (kg/m^3)",
            );
        }
        c.positive(&key, m.rest_density())?;
        match &m.viscosity {
            Property::Constant(v) if !(v.is_finite() && *v >= 0.0) => {
                return c.fail(
                    format!("materials.{name}.viscosity"),
                    format!("must be >= 0 Pa s (got {v})"),
                );
            }
            p => {
                if let (Property::Table(_), Some(problem)) = (p, p.problem()) {
                    return c.fail(format!("materials.{name}.viscosity"), problem);
                }
            }
        }
        if let Some(problem) = m.surface_tension.as_ref().and_then(Property::problem) {
            return c.fail(format!("materials.{name}.surface_tension"), problem);
        }
    }
    if scene.fluids.is_empty() {
        return c.fail("fluid", "the scene has no [[fluid]] body");
    }
    let mut fluid_positions = Vec::new();
    let mut fluid_velocities = Vec::new();
    let mut bodies = Vec::new();
    let mut material: Option<(String, Material)> = None;
    for (i, body) in scene.fluids.iter_mut().enumerate() {
        let key = format!("fluid[{i}]");
        if body.name.is_empty() {
            body.name = format!("fluid{i}");
        }
        let Some(m) = scene.materials.get(&body.material) else {
            return c.fail(
                format!("{key}.material"),
                format!("no material named `{}`", body.material),
            );
        };
        match &material {
            Some((first, fm))
                if fm.rest_density() != m.rest_density()
                    || (scene.heat.is_none() && fm.viscosity != m.viscosity) =>
            {
                return c.fail(
                    format!("{key}.material"),
                    format!("all fluid bodies must share one density (and without [heat] one viscosity) in this version (`{first}` and `{}`); their thermal properties may differ", body.material),
                );
            }
            None => material = Some((body.material.clone(), m.clone())),
            _ => {}
        }
        let (lo, hi) = fluid_bounds(&c, &key, &body.shape, dim)?;
        c.inside(&format!("{key}.shape"), lo, hi, dmin, dmax, dim)?;
        let v = match &body.velocity {
            Some(v) => c.vector(&format!("{key}.velocity"), v, dim)?,
            None => DVec3::ZERO,
        };
        let pts = sampling::sample_fluid(&body.shape, dim, radius);
        if pts.is_empty() {
            return c.fail(
                format!("{key}.shape"),
                format!("holds no particle at particle_radius = {radius} m"),
            );
        }
        let start = fluid_positions.len() as u32;
        fluid_velocities.extend(std::iter::repeat_n(v, pts.len()));
        fluid_positions.extend(pts);
        bodies.push(BodyRange {
            name: body.name.clone(),
            start,
            end: fluid_positions.len() as u32,
        });
    }
    let (material_name, material) = material.expect("at least one fluid");
    let viscous = scene.viscosity.method == ViscosityMethod::Monaghan2005;
    let fluid_viscosities: Vec<&Property> = scene
        .fluids
        .iter()
        .map(|b| &scene.materials[&b.material].viscosity)
        .collect();
    let varies = fluid_viscosities
        .iter()
        .any(|v| matches!(v, Property::Table(_)) || *v != fluid_viscosities[0]);
    if viscous && varies && scene.heat.is_none() {
        return c.fail(
            format!("materials.{material_name}.viscosity"),
            "a table over temperature needs [heat] (the particles' temperatures); without heat \
             give a constant, e.g. --set materials.<name>.viscosity=2.23e-3",
        );
    }
    let viscosity_from_temperature = viscous && varies;
    let first_viscosity = match &material.viscosity {
        Property::Constant(v) => *v,
        Property::Table(rows) => rows[0][1],
    };
    let gamma = scene.pressure.boundary_volume_scale;
    if !(gamma.is_finite() && gamma > 0.0 && gamma <= 20.0) {
        return c.fail(
            "pressure.boundary_volume_scale",
            format!("must be in (0, 20] (got {gamma})"),
        );
    }
    if gamma != 1.0 && scene.heat.is_some() {
        return c.fail(
            "pressure.boundary_volume_scale",
            format!(
                "{gamma} with [heat]: the heat stage (fluid-wall conduction, the free surface \
                 that takes heat sources and losses) is calibrated for walls at scale 1 only"
            ),
        );
    }
    let mut boundary_positions = Vec::new();
    // per boundary particle: the index of its body
    let mut boundary_body = Vec::new();
    let mut boundary_names = std::collections::HashSet::new();
    for (i, body) in scene.boundaries.iter_mut().enumerate() {
        let key = format!("boundary[{i}]");
        if body.name.is_empty() {
            body.name = format!("boundary{i}");
        }
        if !boundary_names.insert(body.name.clone()) {
            return c.fail(
                format!("{key}.name"),
                format!("`{}` names another boundary body too", body.name),
            );
        }
        let spacing = body.spacing.unwrap_or(2.0 * radius);
        c.positive(&format!("{key}.spacing"), spacing)?;
        if spacing > h {
            return c.fail(
                format!("{key}.spacing"),
                format!("{spacing} m leaves gaps wider than the support radius {h} m"),
            );
        }
        if body.layers == 0 {
            return c.fail(format!("{key}.layers"), "must be at least 1");
        }
        let offset = match body.offset {
            Some(offset) => offset,
            None if gamma == 1.0 => 1.2 * radius,
            None => match crate::cpu::akinci2012::rest_density_offset(
                dim,
                radius,
                spacing,
                body.layers,
                gamma,
            ) {
                Some(offset) => offset,
                None => {
                    return c.fail(
                        "pressure.boundary_volume_scale",
                        format!(
                            "{gamma} is too small for {key}: even with its layer on the \
                             surface the fluid in front of it stays below rest density"
                        ),
                    )
                }
            },
        };
        if !(offset.is_finite() && (0.0..h).contains(&offset)) {
            return c.fail(
                format!("{key}.offset"),
                format!("must be >= 0 and below the support radius {h} m (got {offset})"),
            );
        }
        // the resolved values, for `smelt check` and run.json
        body.spacing = Some(spacing);
        body.offset = Some(offset);
        boundary_bounds(&c, &key, &body.shape, dim)?;
        let depth = offset + (body.layers - 1) as f64 * spacing;
        if let Some(room) = inward_room(&body.shape, dim) {
            if depth >= room {
                return c.fail(
                    format!("{key}.layers"),
                    format!(
                        "{} layers reach {depth} m behind the surface, through the body \
                         ({room} m to its middle)",
                        body.layers
                    ),
                );
            }
        }
        let pts: Vec<DVec3> = (0..body.layers)
            .flat_map(|k| {
                sampling::sample_boundary(&body.shape, dim, spacing, offset + k as f64 * spacing)
            })
            .collect();
        let (lo, hi) = pts
            .iter()
            .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(a, b), p| {
                (a.min(*p), b.max(*p))
            });
        c.inside(&format!("{key}.shape"), lo, hi, dmin, dmax, dim)?;
        boundary_body.extend(std::iter::repeat_n(i, pts.len()));
        boundary_positions.extend(pts);
    }
    let p = &scene.pressure;
    c.positive("pressure.density_error_percent", p.density_error_percent)?;
    c.positive(
        "pressure.divergence_error_percent",
        p.divergence_error_percent,
    )?;
    if p.max_iterations == 0 {
        return c.fail("pressure.max_iterations", "must be at least 1");
    }
    if p.min_iterations > p.max_iterations {
        return c.fail(
            "pressure.min_iterations",
            format!(
                "must not exceed pressure.max_iterations = {} (got {})",
                p.max_iterations, p.min_iterations
            ),
        );
    }
    if p.divergence_max_iterations == 0 {
        return c.fail("pressure.divergence_max_iterations", "must be at least 1");
    }
    if !(0.0..=1.0).contains(&p.warm_start) {
        return c.fail(
            "pressure.warm_start",
            format!("must be a fraction in [0, 1] (got {})", p.warm_start),
        );
    }
    let t = &scene.time;
    c.positive("time.cfl_factor", t.cfl_factor)?;
    c.positive("time.dt_min", t.dt_min)?;
    c.positive("time.dt_max", t.dt_max)?;
    c.positive("time.dt_initial", t.dt_initial)?;
    if t.dt_min > t.dt_max {
        return c.fail(
            "time.dt_min",
            format!("{} s is above time.dt_max = {} s", t.dt_min, t.dt_max),
        );
    }
    let cap = scene.neighbours.capacity;
    if !(8..=4096).contains(&cap) || !cap.is_multiple_of(4) {
        return c.fail(
            "neighbours.capacity",
            format!("must be a multiple of 4 between 8 and 4096 (got {cap})"),
        );
    }
    check_render(file, &scene.render, scene.heat.is_some())?;
    c.positive("output.interval", scene.output.interval)?;
    if scene.output.checkpoint_every == 0 {
        return c.fail("output.checkpoint_every", "must be at least 1 step");
    }
    let mut names = std::collections::HashSet::new();
    // boundary bodies with a force probe, in the order of their first probe
    let mut force_bodies = Vec::new();
    for (i, probe) in scene.probes.iter().enumerate() {
        let key = format!("probe[{i}]");
        let name = probe.name();
        if name.is_empty() || name == "time" || name.contains([',', '"', '\n']) {
            return c.fail(
                format!("{key}.name"),
                format!("`{name}` is not a usable column name"),
            );
        }
        if !names.insert(name.to_string()) {
            return c.fail(
                format!("{key}.name"),
                format!("`{name}` is used by another probe"),
            );
        }
        let body = match probe {
            Probe::Extent { body, axis, .. } => {
                check_axis(&c, &key, *axis, dim)?;
                body
            }
            Probe::Total { body, .. } => body,
            Probe::Force { body, axis, .. } => {
                check_axis(&c, &key, *axis, dim)?;
                if !scene.flow.enabled {
                    return c.fail(
                        format!("{key}.type"),
                        "a force probe needs flow (flow.enabled = true): without it there is no pressure",
                    );
                }
                let Some(b) = scene.boundaries.iter().position(|w| &w.name == body) else {
                    return c.fail(
                        format!("{key}.body"),
                        format!("no boundary body named `{body}`"),
                    );
                };
                if !force_bodies.contains(&b) {
                    force_bodies.push(b);
                }
                &None
            }
            Probe::Field { point, field, .. } => {
                let p = c.vector(&format!("{key}.point"), point, dim)?;
                let n = dim as usize;
                if (0..n).any(|a| p[a] < dmin[a] || p[a] > dmax[a]) {
                    let f = |v: DVec3| format!("{:?}", &v.to_array()[..n]);
                    return c.fail(
                        format!("{key}.point"),
                        format!(
                            "{} lies outside the domain {} .. {}",
                            f(p),
                            f(dmin),
                            f(dmax)
                        ),
                    );
                }
                if field.needs_heat() && scene.heat.is_none() {
                    return c.fail(format!("{key}.field"), "exists only in a scene with [heat]");
                }
                &None
            }
            Probe::Crossing {
                from,
                to,
                field,
                value,
                ..
            } => {
                let a = c.vector(&format!("{key}.from"), from, dim)?;
                let b = c.vector(&format!("{key}.to"), to, dim)?;
                if (b - a).length() <= 0.0 {
                    return c.fail(format!("{key}.to"), "must differ from `from`");
                }
                if !value.is_finite() {
                    return c.fail(format!("{key}.value"), "must be a finite number");
                }
                if field.needs_heat() && scene.heat.is_none() {
                    return c.fail(format!("{key}.field"), "exists only in a scene with [heat]");
                }
                &None
            }
        };
        if let Some(b) = body {
            if !bodies.iter().any(|r| &r.name == b) {
                return c.fail(format!("{key}.body"), format!("no fluid body named `{b}`"));
            }
        }
    }
    if scene.heat.is_none() {
        // thermal settings of a scene without heat would be silently ignored
        if !scene.heat_sources.is_empty() {
            return c.fail("heat_source", "heat sources need [heat]");
        }
        for (i, b) in scene.fluids.iter().enumerate() {
            if b.temperature.is_some() {
                return c.fail(
                    format!("fluid[{i}].temperature"),
                    "temperatures need [heat]",
                );
            }
            if b.hold_temperature {
                return c.fail(
                    format!("fluid[{i}].hold_temperature"),
                    "holding a temperature needs [heat]",
                );
            }
        }
        for (i, b) in scene.boundaries.iter().enumerate() {
            if b.temperature.is_some() {
                return c.fail(
                    format!("boundary[{i}].temperature"),
                    "temperatures need [heat]",
                );
            }
            if b.material.is_some() {
                return c.fail(
                    format!("boundary[{i}].material"),
                    "a wall's material is for heat conduction: it needs [heat]",
                );
            }
        }
    }
    let thermal = match &scene.heat {
        Some(heat) => Some(thermal_setup(&c, &scene, heat, &bodies, &boundary_body, h)?),
        None => None,
    };
    let cells = |a: usize| (((dmax[a] - dmin[a]) / h).ceil() as u32).max(1);
    let grid_dims = [cells(0), cells(1), if dim == 3 { cells(2) } else { 1 }];
    let setup = Setup {
        file: file.to_path_buf(),
        dim,
        radius,
        h,
        rest_density: material.rest_density(),
        mass: material.rest_density() * (2.0 * radius).powi(dim as i32)
            / crate::cpu::kernel::Kernel::new(h, dim).lattice_sum(dim, 2.0 * radius),
        kinematic_viscosity: first_viscosity / material.rest_density(),
        viscosity_from_temperature,
        gravity,
        domain_min: dmin,
        domain_max: dmax,
        fluid_positions,
        fluid_velocities,
        bodies,
        boundary_force_slot: boundary_body
            .iter()
            .map(|b| {
                force_bodies
                    .iter()
                    .position(|f| f == b)
                    .map_or(u32::MAX, |s| s as u32)
            })
            .collect(),
        force_bodies: force_bodies
            .iter()
            .map(|&b| scene.boundaries[b].name.clone())
            .collect(),
        boundary_positions,
        grid_dims,
        thermal,
        scene,
    };
    // a body launched so fast that even dt_min breaks the CFL bound would stop at step 1
    let dt_min = setup.scene.time.dt_min;
    if let Some(cfl) = setup.initial_cfl_dt().filter(|&cfl| cfl < dt_min) {
        return c.fail(
            "time.dt_min",
            format!(
                "{dt_min} s is above the CFL bound {cfl:.3e} s of the fastest initial velocity: \
                 the run would stop at its first step; lower time.dt_min"
            ),
        );
    }
    Ok(setup)
}

/// The CFL bound on a step (s): cfl_factor * 0.4 * 2R / v at the speed v (m/s).
pub fn cfl_bound(cfl_factor: f64, radius: f64, speed: f64) -> f64 {
    cfl_factor * 0.4 * 2.0 * radius / speed
}

impl Setup {
    /// The CFL bound on the first step (s) at the fluid's initial velocity; None where nothing
    /// moves (at rest, or flow.enabled = false, which holds the fluid still).
    pub fn initial_cfl_dt(&self) -> Option<f64> {
        if !self.scene.flow.enabled {
            return None;
        }
        let v0 = self
            .fluid_velocities
            .iter()
            .map(|v| v.length())
            .fold(0.0, f64::max);
        (v0 > 0.0).then(|| cfl_bound(self.scene.time.cfl_factor, self.radius, v0))
    }

    /// The first time step (s): time.dt_initial, no longer than the CFL bound at the fluid's
    /// initial velocity (a body launched fast starts within it), clamped to [dt_min, dt_max],
    /// and no longer than the explicit heat solver's stable step.
    pub fn first_dt(&self) -> f64 {
        let t = &self.scene.time;
        let cfl = self.initial_cfl_dt().unwrap_or(f64::INFINITY);
        let dt_heat = self.thermal.as_ref().map_or(f64::INFINITY, |t| t.dt_limit);
        t.dt_initial.min(cfl).clamp(t.dt_min, t.dt_max).min(dt_heat)
    }
}

/// A probe's axis exists in the scene's dimension.
fn check_axis(c: &Check, key: &str, axis: Axis, dim: u32) -> Result<(), SceneError> {
    if dim == 2 && axis == Axis::Z {
        return c.fail(format!("{key}.axis"), "a 2D scene has no z axis");
    }
    Ok(())
}

/// Checks the thermal inputs of a scene with [heat] and builds the enthalpy table.
/// The thermal properties of a material that a scene with [heat] uses.
fn check_thermal_material(c: &Check, name: &str, m: &Material) -> Result<(), SceneError> {
    let key = |field: &str| format!("materials.{name}.{field}");
    for (field, p) in [
        ("heat_capacity", &m.heat_capacity),
        ("conductivity", &m.conductivity),
    ] {
        match p {
            None => {
                return c.fail(key(field), "is required when the scene has [heat]");
            }
            Some(p) => {
                if let Some(problem) = p.problem() {
                    return c.fail(key(field), problem);
                }
            }
        }
    }
    if !(m.latent_heat.is_finite() && m.latent_heat >= 0.0) {
        return c.fail(
            key("latent_heat"),
            format!("must be >= 0 J/kg (got {})", m.latent_heat),
        );
    }
    match (m.solidus, m.liquidus) {
        (Some(s), Some(l)) => {
            c.positive(&key("solidus"), s)?;
            if !(l.is_finite() && l > s) {
                return c.fail(
                    key("solidus"),
                    format!("the solidus {s} K must lie below the liquidus {l} K"),
                );
            }
        }
        (None, None) if m.latent_heat == 0.0 => {}
        (None, None) => {
            return c.fail(
                key("latent_heat"),
                "needs a solidus and a liquidus to be released over",
            );
        }
        (Some(_), None) => return c.fail(key("liquidus"), "is required with a solidus"),
        (None, Some(_)) => return c.fail(key("solidus"), "is required with a liquidus"),
    }
    Ok(())
}

fn thermal_setup(
    c: &Check,
    scene: &Scene,
    heat: &Heat,
    bodies: &[BodyRange],
    boundary_body: &[usize],
    h: f64,
) -> Result<ThermalSetup, SceneError> {
    // the materials of the fluid bodies, then of the conducting walls, in order of first use
    let mut names: Vec<&str> = Vec::new();
    for body in &scene.fluids {
        if !names.contains(&body.material.as_str()) {
            names.push(&body.material);
        }
    }
    for (i, body) in scene.boundaries.iter().enumerate() {
        if let Some(m) = &body.material {
            if !scene.materials.contains_key(m) {
                return c.fail(
                    format!("boundary[{i}].material"),
                    format!("no material named `{m}`"),
                );
            }
            if !names.contains(&m.as_str()) {
                names.push(m);
            }
        }
    }
    for name in &names {
        check_thermal_material(c, name, &scene.materials[*name])?;
    }
    c.positive("heat.explicit_dt_factor", heat.explicit_dt_factor)?;
    c.positive("heat.tolerance", heat.tolerance)?;
    if heat.max_iterations == 0 {
        return c.fail("heat.max_iterations", "must be at least 1");
    }
    if heat.check_every == 0 {
        return c.fail("heat.check_every", "must be at least 1");
    }
    let mut temps = Vec::new();
    for (i, body) in scene.fluids.iter().enumerate() {
        let t = body.temperature.unwrap_or(DEFAULT_TEMPERATURE);
        c.positive(&format!("fluid[{i}].temperature"), t)?;
        temps.push(t);
    }
    // per wall: its temperature (NaN: insulated) and the table of its material if it conducts
    let mut walls = Vec::new();
    for (i, body) in scene.boundaries.iter().enumerate() {
        let t = match (&body.material, body.temperature) {
            (Some(_), t) => t.unwrap_or(DEFAULT_TEMPERATURE),
            (None, Some(t)) => t,
            (None, None) => f64::NAN,
        };
        if t.is_finite() || body.temperature.is_some() {
            c.positive(&format!("boundary[{i}].temperature"), t)?;
            temps.push(t);
        }
        let table = body
            .material
            .as_ref()
            .map(|m| names.iter().position(|n| n == m).expect("listed") as u32);
        walls.push((t, table));
    }
    let lo = temps.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = temps.iter().copied().fold(0.0, f64::max);
    let tables: Vec<EnthalpyTable> = names
        .iter()
        .map(|n| EnthalpyTable::new(&scene.materials[*n], lo, hi.max(lo + 1.0)))
        .collect();
    let mut enthalpy = Vec::new();
    let mut held = Vec::new();
    let mut material = Vec::new();
    for (body, range) in scene.fluids.iter().zip(bodies) {
        let t = body.temperature.unwrap_or(DEFAULT_TEMPERATURE);
        let n = (range.end - range.start) as usize;
        let k = names
            .iter()
            .position(|m| *m == body.material)
            .expect("listed");
        enthalpy.extend(std::iter::repeat_n(tables[k].enthalpy(t), n));
        held.extend(std::iter::repeat_n(body.hold_temperature, n));
        material.extend(std::iter::repeat_n(k as u32, n));
    }
    let boundary_temperature: Vec<f64> = boundary_body.iter().map(|&b| walls[b].0).collect();
    let boundary_material: Vec<Option<u32>> = boundary_body.iter().map(|&b| walls[b].1).collect();
    let boundary_enthalpy = boundary_body
        .iter()
        .map(|&b| match walls[b] {
            (t, Some(k)) => tables[k as usize].enthalpy(t),
            _ => 0.0,
        })
        .collect();
    let densities = names
        .iter()
        .map(|n| scene.materials[*n].rest_density())
        .collect();
    // the most restrictive material sets the explicit step
    let dt_limit = match heat.solver {
        HeatSolver::Explicit => names
            .iter()
            .zip(&tables)
            .map(|(n, t)| {
                let m = &scene.materials[*n];
                let (cp_min, lambda_max) = t.extremes(m);
                heat.explicit_dt_factor * m.rest_density() * cp_min * h * h / lambda_max
            })
            .fold(f64::INFINITY, f64::min),
        HeatSolver::Implicit => f64::INFINITY,
    };
    if dt_limit < scene.time.dt_min {
        return c.fail(
            "time.dt_min",
            format!(
                "{} s is above the explicit heat solver's stable step {dt_limit:.3e} s \
                 (heat.explicit_dt_factor rho0 cp_min h^2 / lambda_max)",
                scene.time.dt_min
            ),
        );
    }
    c.positive("heat.ambient", heat.ambient)?;
    if !(heat.convection.is_finite() && heat.convection >= 0.0) {
        return c.fail(
            "heat.convection",
            format!("must be >= 0 W/(m^2 K) (got {})", heat.convection),
        );
    }
    if !(0.0..=1.0).contains(&heat.emissivity) {
        return c.fail(
            "heat.emissivity",
            format!("must be 0 to 1 (got {})", heat.emissivity),
        );
    }
    let dim = scene.dimension;
    let mut sources = Vec::new();
    for (i, src) in scene.heat_sources.iter().enumerate() {
        let key = |f: &str| format!("heat_source[{i}].{f}");
        let vel = |v: &Option<Vec<f64>>| match v {
            Some(v) => c.vector(&key("velocity"), v, dim),
            None => Ok(DVec3::ZERO),
        };
        sources.push(match src {
            HeatSource::GaussianSurface {
                efficiency,
                voltage,
                current,
                radius,
                position,
                velocity,
                direction,
            } => {
                if !(0.0..=1.0).contains(efficiency) {
                    return c.fail(
                        key("efficiency"),
                        format!("must be 0 to 1 (got {efficiency})"),
                    );
                }
                c.positive(&key("voltage"), *voltage)?;
                c.positive(&key("current"), *current)?;
                c.positive(&key("radius"), *radius)?;
                let d = match direction {
                    Some(d) => c.vector(&key("direction"), d, dim)?,
                    None => -DVec3::Y,
                };
                if d.length() == 0.0 {
                    return c.fail(key("direction"), "must not be zero");
                }
                SourceSetup {
                    kind: 0,
                    position: c.vector(&key("position"), position, dim)?,
                    velocity: vel(velocity)?,
                    direction: d.normalize(),
                    params: [
                        efficiency * voltage * current,
                        *radius,
                        0.0,
                        0.0,
                        0.0,
                        0.0,
                        0.0,
                    ],
                }
            }
            HeatSource::Goldak {
                power,
                position,
                velocity,
                a_front,
                a_rear,
                b,
                c: cz,
                f_front,
                f_rear,
            } => {
                if dim != 3 {
                    return c.fail(key("type"), "the Goldak double ellipsoid is a 3D source");
                }
                c.positive(&key("power"), *power)?;
                for (f, v) in [
                    ("a_front", a_front),
                    ("a_rear", a_rear),
                    ("b", b),
                    ("c", cz),
                ] {
                    c.positive(&key(f), *v)?;
                }
                let v = vel(velocity)?;
                if v.y != 0.0 || v.z != 0.0 || v.x < 0.0 {
                    return c.fail(
                        key("velocity"),
                        "the ellipsoid's front faces +x: travel along +x (or stand still)",
                    );
                }
                if (f_front + f_rear - 2.0).abs() > 1e-6 || *f_front <= 0.0 || *f_rear <= 0.0 {
                    return c.fail(
                        key("f_front"),
                        format!("f_front + f_rear must be 2, both > 0 (got {f_front} + {f_rear})"),
                    );
                }
                SourceSetup {
                    kind: 1,
                    position: c.vector(&key("position"), position, dim)?,
                    velocity: v,
                    direction: DVec3::X,
                    params: [*power, *a_front, *a_rear, *b, *cz, *f_front, *f_rear],
                }
            }
        });
    }
    Ok(ThermalSetup {
        tables,
        material,
        enthalpy,
        held,
        boundary_temperature,
        boundary_material,
        boundary_enthalpy,
        densities,
        dt_limit,
        sources,
    })
}

/// How far a wall's layers may reach behind its surface before they meet or pass its middle
/// (m): obstacles and containers grow their layers inward and outward; None where nothing
/// bounds them.
fn inward_room(shape: &BoundaryShape, dim: u32) -> Option<f64> {
    match shape {
        BoundaryShape::Box {
            min,
            max,
            inside: false,
            ..
        } => (0..dim as usize)
            .map(|a| 0.5 * (max[a] - min[a]))
            .reduce(f64::min),
        BoundaryShape::Sphere {
            radius,
            inside: false,
            ..
        } => Some(*radius),
        BoundaryShape::Cylinder {
            axis,
            radius,
            caps,
            inside: false,
            ..
        } => {
            let length = axis.iter().map(|a| a * a).sum::<f64>().sqrt();
            Some(if *caps {
                radius.min(0.5 * length)
            } else {
                *radius
            })
        }
        _ => None,
    }
}

fn fluid_bounds(
    c: &Check,
    key: &str,
    shape: &FluidShape,
    dim: u32,
) -> Result<(DVec3, DVec3), SceneError> {
    match shape {
        FluidShape::Box { min, max } => {
            let lo = c.vector(&format!("{key}.shape.min"), min, dim)?;
            let hi = c.vector(&format!("{key}.shape.max"), max, dim)?;
            if (0..dim as usize).any(|a| hi[a] <= lo[a]) {
                return c.fail(
                    format!("{key}.shape.max"),
                    "must be above shape.min on every axis",
                );
            }
            Ok((lo, hi))
        }
        FluidShape::Sphere { center, radius } => {
            let p = c.vector(&format!("{key}.shape.center"), center, dim)?;
            c.positive(&format!("{key}.shape.radius"), *radius)?;
            let r = DVec3::new(*radius, *radius, if dim == 3 { *radius } else { 0.0 });
            Ok((p - r, p + r))
        }
        FluidShape::Cylinder { base, axis, radius } => {
            cylinder_bounds(c, key, base, axis, *radius, dim)
        }
    }
}

fn boundary_bounds(
    c: &Check,
    key: &str,
    shape: &BoundaryShape,
    dim: u32,
) -> Result<(DVec3, DVec3), SceneError> {
    match shape {
        BoundaryShape::Box { min, max, .. } => fluid_bounds(
            c,
            key,
            &FluidShape::Box {
                min: min.clone(),
                max: max.clone(),
            },
            dim,
        ),
        BoundaryShape::Sphere { center, radius, .. } => fluid_bounds(
            c,
            key,
            &FluidShape::Sphere {
                center: center.clone(),
                radius: *radius,
            },
            dim,
        ),
        BoundaryShape::Plane {
            point,
            normal,
            size,
        } => {
            let p = c.vector(&format!("{key}.shape.point"), point, dim)?;
            let n = c.vector(&format!("{key}.shape.normal"), normal, dim)?;
            if n.length() < 1e-12 {
                return c.fail(format!("{key}.shape.normal"), "must not be zero");
            }
            if size.len() != dim as usize - 1 {
                return c.fail(
                    format!("{key}.shape.size"),
                    format!("needs {} value(s) in a {dim}D scene", dim - 1),
                );
            }
            for s in size {
                c.positive(&format!("{key}.shape.size"), *s)?;
            }
            let half = size.iter().cloned().fold(0.0, f64::max) * 0.5;
            let e = DVec3::new(half, half, if dim == 3 { half } else { 0.0 });
            Ok((p - e, p + e))
        }
        BoundaryShape::Cylinder {
            base, axis, radius, ..
        } => {
            if dim == 2 {
                return c.fail(
                    format!("{key}.shape"),
                    "a cylinder wall needs a 3D scene; use two planes in 2D",
                );
            }
            cylinder_bounds(c, key, base, axis, *radius, dim)
        }
    }
}

fn cylinder_bounds(
    c: &Check,
    key: &str,
    base: &[f64],
    axis: &[f64],
    radius: f64,
    dim: u32,
) -> Result<(DVec3, DVec3), SceneError> {
    let b = c.vector(&format!("{key}.shape.base"), base, dim)?;
    let a = c.vector(&format!("{key}.shape.axis"), axis, dim)?;
    if a.length() < 1e-12 {
        return c.fail(format!("{key}.shape.axis"), "must not be zero");
    }
    c.positive(&format!("{key}.shape.radius"), radius)?;
    let r = DVec3::new(radius, radius, if dim == 3 { radius } else { 0.0 });
    Ok((b.min(b + a) - r, b.max(b + a) + r))
}
