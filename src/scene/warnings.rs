//! Warnings: what a valid scene may still do other than its user expects.

use super::schema::{FluidShape, HeatSource, Property};
use super::setup::Setup;

/// What a valid scene may still do other than its user expects, one line each (printed by
/// `smelt check` and at the start of `smelt run`): a heat source whose Gaussian is narrower
/// than 1.25 R (its standard deviation: r_q, or a Goldak semi-axis / sqrt 6) is sampled by few
/// particles, which then receive only part of its power (3D slab at R = 0.5 mm, 500 W: a
/// Goldak source of 1 mm semi-axes, sigma = 0.8 R, delivered 396 W; 1.25 mm, sigma = 1.02 R,
/// 483 W; 2 mm, sigma = 1.6 R, 500 W); a fluid box that fills a periodic length the
/// spacing 2R does not divide, whose lattice meets its images across the face off its spacing;
/// with volume contraction neighbour lists that may be too short; and steps longer than the
/// explicit viscosity's stable step.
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
    let spacing = 2.0 * setup.radius;
    let period = setup.period();
    for (i, body) in setup.scene.fluids.iter().enumerate() {
        let FluidShape::Box { min, max } = &body.shape else {
            continue;
        };
        for (a, axis) in ["x", "y", "z"].iter().enumerate().take(setup.dim as usize) {
            let fills = period[a] > 0.0
                && min[a] <= setup.domain_min[a] + setup.radius
                && max[a] >= setup.domain_max[a] - setup.radius;
            let rows = period[a] / spacing;
            if fills && (rows - rows.round()).abs() > 1e-6 * rows {
                out.push(format!(
                    "fluid[{i}]: it fills the periodic length along {axis} ({:.6e} m), which the \
                     spacing 2R = {spacing:.6e} m divides {rows:.3} times: across the face the \
                     particles meet their images off the spacing; make the length a multiple \
                     of 2R",
                    period[a]
                ));
            }
        }
    }
    if let Some(w) = neighbour_room(setup) {
        out.push(w);
    }
    if let Some(w) = explicit_viscosity(setup) {
        out.push(w);
    }
    out
}

/// The explicit Monaghan 2005 viscosity is stable up to about dt = 0.125 (2R)^2 / nu (Morris,
/// Fox & Zhu 1997; measured: a free 2D block at rest, R = 1 mm, nu = 1e-3 m^2/s, held still
/// at a fixed step of 0.15 (2R)^2 / nu and blew up from 0.175): a `time.dt_max` above it at
/// the largest nu = mu / rho0 the fluid's tables give may go unstable (the step is not capped,
/// so that `smelt bench stability` shows where the method fails). At the sampled R: with
/// volume contraction (2R_i)^2 / nu_i is the same in 2D and goes as rho0_i^(1/3) in 3D.
fn explicit_viscosity(setup: &Setup) -> Option<String> {
    if super::methods::chosen(&setup.scene, "viscosity") != Ok("monaghan2005") {
        return None;
    }
    let largest = |p: &Property, pick: fn(f64, f64) -> f64, start: f64| match p {
        Property::Constant(v) => *v,
        Property::Table(rows) => rows.iter().map(|r| r[1]).fold(start, pick),
    };
    let nu = setup
        .scene
        .fluids
        .iter()
        .map(|b| {
            let m = &setup.scene.materials[&b.material];
            largest(&m.viscosity, f64::max, 0.0) / largest(&m.density, f64::min, f64::INFINITY)
        })
        .fold(0.0, f64::max);
    let bound = 0.125 * (2.0 * setup.radius).powi(2) / nu;
    let dt_max = setup.scene.time.dt_max;
    (dt_max > bound).then(|| {
        format!(
            "viscosity.method = \"monaghan2005\" is explicit: at nu = {nu:.3e} m^2/s it is \
             stable up to about 0.125 (2R)^2 / nu = {bound:.3e} s, and time.dt_max is \
             {dt_max:.3e} s: a longer step may go unstable. Lower time.dt_max, or take \
             \"weiler2018\" (implicit, no such bound)"
        )
    })
}

/// With volume contraction: where particles of the smallest radius h meet ones of the largest,
/// a small particle reaches (h + h_max) / 2 into a lattice of its own spacing 2R, and may need
/// more list slots than `neighbours.capacity` (the run then stops, naming it).
fn neighbour_room(setup: &Setup) -> Option<String> {
    if !setup.variable_support {
        return None;
    }
    let reach = 0.5 * (setup.h + setup.support_max) / (2.0 * setup.radius);
    let n = reach.ceil() as i64;
    let zs: Vec<i64> = match setup.dim {
        3 => (-n..=n).collect(),
        _ => vec![0],
    };
    let mut count = 0;
    for i in -n..=n {
        for j in -n..=n {
            for k in &zs {
                let r2 = (i * i + j * j + k * k) as f64;
                count += (r2 > 0.0 && r2 < reach * reach) as u32;
            }
        }
    }
    // the fluid part padded to 4, and a wall's share of about a third as many
    let need = count.next_multiple_of(4) + count / 3;
    let capacity = setup.scene.neighbours.capacity;
    (need > capacity).then(|| {
        format!(
            "neighbours.capacity = {capacity}: where particles of support radius {:.3e} m meet \
             ones of {:.3e} m (volume contraction), a particle may need about {need} list \
             slots; a list that overflows stops the run. Raise the capacity",
            setup.h, setup.support_max
        )
    })
}
