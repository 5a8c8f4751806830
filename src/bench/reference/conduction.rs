//! What the conduction cases share: the constant thermal properties of a material, the
//! middle rows of a body, erfc.

use crate::scene::Setup;
use crate::sim::FrameData;

/// The particles of fluid body `index` on its middle rows (the central 40 % of its extent in
/// y), as (x, y, index into the frame).
pub(super) fn middle_rows(
    setup: &Setup,
    frame: &FrameData,
    index: usize,
) -> Result<Vec<usize>, String> {
    let body = setup
        .bodies
        .get(index)
        .ok_or("the case needs two fluid bodies")?;
    let range = body.start as usize..body.end as usize;
    let ys = || range.clone().map(|i| frame.pos[i][1] as f64);
    let lo = ys().fold(f64::INFINITY, f64::min);
    let hi = ys().fold(f64::NEG_INFINITY, f64::max);
    let (a, b) = (lo + 0.3 * (hi - lo), hi - 0.3 * (hi - lo));
    Ok(range
        .filter(|&i| (a..=b).contains(&(frame.pos[i][1] as f64)))
        .collect())
}

/// Constant thermal properties of the first fluid body's material: (rho cp, lambda, latent
/// heat, solidus).
pub(super) fn constants(setup: &Setup) -> Result<(f64, f64, f64, Option<f64>), String> {
    let body = setup.scene.fluids.first().ok_or("no fluid")?;
    material_constants(setup, &body.material)
}

/// (rho cp, lambda, latent heat, solidus) of material `name`, whose cp and lambda must be
/// constants.
pub(super) fn material_constants(
    setup: &Setup,
    name: &str,
) -> Result<(f64, f64, f64, Option<f64>), String> {
    use crate::scene::Property;
    let m = setup
        .scene
        .materials
        .get(name)
        .ok_or(format!("no material `{name}`"))?;
    match (&m.heat_capacity, &m.conductivity) {
        (Some(Property::Constant(cp)), Some(Property::Constant(l))) => {
            Ok((m.rest_density() * cp, *l, m.latent_heat, m.solidus))
        }
        _ => Err("the case needs a constant heat capacity and conductivity".into()),
    }
}

/// erfc by the Abramowitz & Stegun 7.1.26 rational approximation (|error| < 1.5e-7).
pub fn erfc(x: f64) -> f64 {
    let t = 1.0 / (1.0 + 0.3275911 * x.abs());
    let poly = t
        * (0.254829592
            + t * (-0.284496736 + t * (1.421413741 + t * (-1.453152027 + t * 1.061405429))));
    let e = poly * (-x * x).exp();
    if x >= 0.0 {
        e
    } else {
        2.0 - e
    }
}
