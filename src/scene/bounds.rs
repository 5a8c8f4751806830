//! The bounding boxes of fluid and boundary shapes, checked, and how deep a wall's layers may
//! reach.

use super::check::Check;
use super::schema::{BoundaryShape, FluidShape};
use crate::error::SceneError;
use glam::DVec3;

/// How far a wall's layers may reach behind its surface before they meet or pass its middle
/// (m): obstacles and containers grow their layers inward and outward; None where nothing
/// bounds them.
pub(super) fn inward_room(shape: &BoundaryShape, dim: u32) -> Option<f64> {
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

pub(super) fn fluid_bounds(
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

pub(super) fn boundary_bounds(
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
    // the disc at each end reaches radius sqrt(1 - e_k^2) along axis k (e = the unit axis):
    // nothing along the cylinder's own axis
    let e = a.normalize();
    let reach = |k: f64| radius * (1.0 - k * k).max(0.0).sqrt();
    let r = DVec3::new(
        reach(e.x),
        reach(e.y),
        if dim == 3 { reach(e.z) } else { 0.0 },
    );
    Ok((b.min(b + a) - r, b.max(b + a) + r))
}
