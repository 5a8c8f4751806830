//! Surface tension models (`[surface_tension] method = "..."`), adding to `accel` in the
//! `Forces` slot like the viscosity stages: the implicit Jeske 2023 and its explicit baseline
//! Akinci 2013, and the Marangoni stress from gamma(T). Their coefficient is each fluid material's `surface_tension` (N/m) (`gamma`),
//! mapped to the model's own coefficient by its calibration.
pub mod akinci2013;
pub mod jeske2023;
pub mod marangoni;

use crate::error::SceneError;
use crate::gpu::GpuContext;
use crate::scene::{Check, Property, Setup};
use crate::sim::fields::Fields;

/// The fluid's surface tension: gamma_ref (N/m), the largest any fluid material has, and
/// whether it varies (a table over temperature, or materials that differ: each particle's
/// gamma(T) then, which needs [heat]).
pub fn gamma(setup: &Setup) -> Result<(f64, bool), SceneError> {
    let c = Check { file: &setup.file };
    let mut values: Vec<(String, &Property)> = Vec::new();
    for body in &setup.scene.fluids {
        let key = format!("materials.{}.surface_tension", body.material);
        let Some(gamma) = &setup.scene.materials[&body.material].surface_tension else {
            return c.fail(
                key,
                "needed by [surface_tension]: the material's surface tension in N/m \
                 (water: 0.0728), or a table [[T, gamma], ...] with [heat]",
            );
        };
        if let Property::Constant(g) = gamma {
            if !(g.is_finite() && *g > 0.0) {
                return c.fail(key, format!("must be > 0 (got {g})"));
            }
        }
        values.push((key, gamma));
    }
    let varies = values
        .iter()
        .any(|(_, g)| matches!(g, Property::Table(_)) || *g != values[0].1);
    if let (true, None) = (varies, &setup.scene.heat) {
        let (key, _) = values
            .iter()
            .find(|(_, g)| matches!(g, Property::Table(_)) || *g != values[0].1)
            .expect("one varies");
        return c.fail(
            key.clone(),
            "a surface tension over temperature, or one that differs between the fluid's \
             materials, needs [heat] (each particle's gamma(T)); without heat give one constant",
        );
    }
    let largest = values
        .iter()
        .map(|(_, g)| match g {
            Property::Constant(v) => *v,
            Property::Table(rows) => rows.iter().map(|r| r[1]).fold(0.0, f64::max),
        })
        .fold(0.0, f64::max);
    Ok((largest, varies))
}

/// Each boundary body's adhesion coefficient on the cohesion's scale: its `adhesion` (N/m)
/// times the model's coefficient `model` for the fluid's surface tension `gamma`, over gamma.
pub fn wall_coefficients(setup: &Setup, model: f64, gamma: f64) -> Vec<f64> {
    setup
        .scene
        .boundaries
        .iter()
        .map(|b| b.adhesion * model / gamma)
        .collect()
}

/// Each wall's adhesion coefficient (per boundary body, `per_body`), written per boundary
/// particle into the field `name` (before the boundary sort).
pub fn write_adhesion(
    ctx: &GpuContext,
    setup: &Setup,
    fields: &Fields,
    name: &str,
    per_body: &[f64],
) {
    let values: Vec<f32> = setup
        .boundary_body
        .iter()
        .map(|&b| per_body[b as usize] as f32)
        .collect();
    ctx.queue
        .write_buffer(fields.buffer(name), 0, bytemuck::cast_slice(&values));
}
