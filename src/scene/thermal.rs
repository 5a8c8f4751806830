//! The heat stage's inputs: materials, initial enthalpies, walls and heat sources, checked and
//! resolved from a scene with [heat].

use super::check::Check;
use super::materials::EnthalpyTable;
use super::schema::{Heat, HeatSolver, HeatSource, Material, Scene};
use super::setup::BodyRange;
use crate::error::SceneError;
use glam::DVec3;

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

impl ThermalSetup {
    /// Some wall conducts heat with a material of its own.
    pub fn conducting_walls(&self) -> bool {
        self.boundary_material.iter().any(Option::is_some)
    }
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

/// Checks the thermal inputs of a scene with [heat] and builds the enthalpy table.
pub(super) fn thermal_setup(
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
