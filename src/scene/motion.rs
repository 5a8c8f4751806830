//! A boundary body's prescribed rigid motion (`[[boundary]] motion`), checked and resolved, and
//! its closed form: where each of its particles is at time t and how fast it moves. The GPU's
//! transform (shaders/boundary_rigid_motion.wgsl) takes R(w t) and c + v t from here, in f64.

use super::check::Check;
use super::schema::{BoundaryShape, Motion};
use crate::error::SceneError;
use glam::{DMat3, DVec3};

/// A moving boundary body's motion: x(t) = c + v t + R(w t) (x(0) - c).
#[derive(Clone, Debug, PartialEq)]
pub struct RigidMotion {
    /// The body's name.
    pub body: String,
    /// v (m/s).
    pub velocity: DVec3,
    /// w (rad/s).
    pub angular_velocity: DVec3,
    /// c at t = 0 (m).
    pub center: DVec3,
}

impl RigidMotion {
    /// R(w t): the rotation by |w| t about w.
    pub fn rotation(&self, t: f64) -> DMat3 {
        let angle = self.angular_velocity.length() * t;
        if angle == 0.0 {
            return DMat3::IDENTITY;
        }
        DMat3::from_axis_angle(self.angular_velocity.normalize(), angle)
    }

    /// The centre at time t (m): c + v t.
    pub fn center_at(&self, t: f64) -> DVec3 {
        self.center + self.velocity * t
    }

    /// Where the particle that started at `x0` is at time t (m), not wrapped into a periodic
    /// domain.
    pub fn position(&self, x0: DVec3, t: f64) -> DVec3 {
        self.center_at(t) + self.rotation(t) * (x0 - self.center)
    }

    /// The velocity of the particle that started at `x0`, at time t (m/s): v + w x (x - c(t)).
    pub fn velocity_of(&self, x0: DVec3, t: f64) -> DVec3 {
        self.velocity
            + self
                .angular_velocity
                .cross(self.rotation(t) * (x0 - self.center))
    }
}

/// The centre of a boundary shape (m): the default centre of its rotation.
fn shape_center(shape: &BoundaryShape, dim: u32) -> DVec3 {
    let v =
        |a: &[f64]| DVec3::from_array(std::array::from_fn(|k| a.get(k).copied().unwrap_or(0.0)));
    let c = match shape {
        BoundaryShape::Box { min, max, .. } => 0.5 * (v(min) + v(max)),
        BoundaryShape::Plane { point, .. } => v(point),
        BoundaryShape::Sphere { center, .. } => v(center),
        BoundaryShape::Cylinder { base, axis, .. } => v(base) + 0.5 * v(axis),
    };
    if dim == 2 {
        c.truncate().extend(0.0)
    } else {
        c
    }
}

/// The body's motion resolved (key: `boundary[i]`), its path checked against the domain along
/// the non-periodic axes until `end_time`: its particles `points` (at t = 0) stay inside
/// [dmin, dmax].
#[allow(clippy::too_many_arguments)]
pub(super) fn resolve_motion(
    c: &Check,
    key: &str,
    name: &str,
    motion: &Motion,
    shape: &BoundaryShape,
    points: &[DVec3],
    dim: u32,
    end_time: f64,
    (dmin, dmax): (DVec3, DVec3),
    periodic: [bool; 3],
) -> Result<RigidMotion, SceneError> {
    let velocity = match &motion.velocity {
        Some(v) => c.vector(&format!("{key}.motion.velocity"), v, dim)?,
        None => DVec3::ZERO,
    };
    let angular_key = format!("{key}.motion.angular_velocity");
    let angular_velocity = match (&motion.angular_velocity, dim) {
        (None, _) => DVec3::ZERO,
        (Some(w), 2) => {
            if w.len() != 1 {
                return c.fail(
                    angular_key,
                    format!(
                        "needs one value in a 2D scene (rad/s about z; got {})",
                        w.len()
                    ),
                );
            }
            if !w[0].is_finite() {
                return c.fail(angular_key, format!("must be finite (got {})", w[0]));
            }
            DVec3::new(0.0, 0.0, w[0])
        }
        (Some(w), _) => c.vector3(&angular_key, w)?,
    };
    let center = match &motion.center {
        Some(p) => c.vector(&format!("{key}.motion.center"), p, dim)?,
        None => shape_center(shape, dim),
    };
    let m = RigidMotion {
        body: name.to_string(),
        velocity,
        angular_velocity,
        center,
    };
    // the path lies within the hull of the start's and the end's bounds: exact for a
    // translation; a rotation's particles stay within their largest distance r from c
    let n = dim as usize;
    let reach = points
        .iter()
        .map(|p| (*p - center).length())
        .fold(0.0, f64::max);
    let bounds = |t: f64| -> (DVec3, DVec3) {
        if angular_velocity == DVec3::ZERO {
            let shift = velocity * t;
            points
                .iter()
                .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), p| {
                    (lo.min(*p + shift), hi.max(*p + shift))
                })
        } else {
            let r = DVec3::new(reach, reach, if dim == 3 { reach } else { 0.0 });
            (m.center_at(t) - r, m.center_at(t) + r)
        }
    };
    for t in [0.0, end_time] {
        let (lo, hi) = bounds(t);
        let out =
            (0..n).any(|a| !periodic[a] && (lo[a] < dmin[a] - 1e-9 || hi[a] > dmax[a] + 1e-9));
        if out {
            let f = |v: DVec3| format!("{:?}", &v.to_array()[..n]);
            return c.fail(
                format!("{key}.motion"),
                format!(
                    "the body's path reaches {} .. {} by t = {t} s, outside the domain {} .. {} \
                     (only a periodic axis wraps): enlarge [domain], or slow or shorten the motion",
                    f(lo),
                    f(hi),
                    f(dmin),
                    f(dmax)
                ),
            );
        }
    }
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A quarter turn about z carries (1, 0) to (0, 1) around the origin, moving at w r along
    /// the tangent; a translation adds v t and v.
    #[test]
    fn a_quarter_turn_and_a_shift() {
        let m = RigidMotion {
            body: "b".into(),
            velocity: DVec3::new(0.5, 0.0, 0.0),
            angular_velocity: DVec3::new(0.0, 0.0, std::f64::consts::FRAC_PI_2),
            center: DVec3::ZERO,
        };
        let x = m.position(DVec3::X, 1.0);
        assert!((x - DVec3::new(0.5, 1.0, 0.0)).length() < 1e-12, "{x}");
        let v = m.velocity_of(DVec3::X, 1.0);
        let expected = DVec3::new(0.5 - std::f64::consts::FRAC_PI_2, 0.0, 0.0);
        assert!((v - expected).length() < 1e-12, "{v}");
    }
}
