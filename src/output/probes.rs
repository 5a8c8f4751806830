//! Probes: named measurements on a read-back frame, one probes.csv column each.

use crate::cpu::kernel::Kernel;
use crate::scene::{End, Probe, ProbeField, Quantity, Setup};
use crate::sim::{FrameData, Reduce};
use glam::DVec3;

/// The particle id range of a body (all fluid when `body` is None).
fn range(setup: &Setup, body: &Option<String>, n: usize) -> std::ops::Range<usize> {
    match body {
        Some(name) => setup
            .bodies
            .iter()
            .find(|b| &b.name == name)
            .map(|b| b.start as usize..b.end as usize)
            .unwrap_or(0..0),
        None => 0..n,
    }
}

/// The value of every probe of the scene on `frame`, in scene order.
pub fn evaluate(setup: &Setup, frame: &FrameData) -> Vec<f64> {
    let n = frame.pos.len();
    setup
        .scene
        .probes
        .iter()
        .map(|probe| match probe {
            Probe::Extent {
                body, axis, end, ..
            } => {
                let values = frame.pos[range(setup, body, n)]
                    .iter()
                    .map(|p| p[axis.index()] as f64);
                match end {
                    End::Max => values.fold(f64::NEG_INFINITY, f64::max),
                    End::Min => values.fold(f64::INFINITY, f64::min),
                }
            }
            Probe::Total { body, quantity, .. } => {
                let (rho, vel) = (frame.values("density"), frame.values("velocity"));
                range(setup, body, n)
                    .map(|i| match quantity {
                        Quantity::Volume => setup.mass / rho[i] as f64,
                        Quantity::KineticEnergy => {
                            0.5 * setup.mass * velocity(vel, i).length_squared()
                        }
                    })
                    .sum()
            }
            Probe::Field { field, point, .. } => {
                interpolate(setup, frame, *field, crate::scene::sampling::vec(point))
            }
            Probe::Force { body, axis, .. } => setup
                .force_bodies
                .iter()
                .position(|b| b == body)
                .and_then(|s| frame.boundary_force.get(s))
                .map_or(f64::NAN, |f| f[axis.index()]),
            Probe::Crossing {
                field,
                value,
                from,
                to,
                ..
            } => crossing(
                setup,
                frame,
                *field,
                *value,
                crate::scene::sampling::vec(from),
                crate::scene::sampling::vec(to),
            ),
        })
        .collect()
}

/// The distance from `a` along a -> b of the first crossing of `value` by the interpolated
/// field, sampled every R/2 and linear in between; NaN if none.
pub fn crossing(
    setup: &Setup,
    frame: &FrameData,
    field: ProbeField,
    value: f64,
    a: DVec3,
    b: DVec3,
) -> f64 {
    let length = (b - a).length();
    let steps = (length / (0.5 * setup.radius)).ceil().max(1.0) as usize;
    let at = |k: usize| {
        let s = length * k as f64 / steps as f64;
        (
            s,
            interpolate(setup, frame, field, a + (b - a) * (s / length)) - value,
        )
    };
    let mut last = at(0);
    for k in 1..=steps {
        let next = at(k);
        if last.1.is_finite() && next.1.is_finite() && (last.1 == 0.0 || last.1 * next.1 < 0.0) {
            return last.0 + (next.0 - last.0) * last.1 / (last.1 - next.1);
        }
        last = next;
    }
    f64::NAN
}

/// The velocity of particle i from a frame's `velocity` column (m/s).
fn velocity(vel: &[f32], i: usize) -> DVec3 {
    DVec3::new(
        vel[3 * i] as f64,
        vel[3 * i + 1] as f64,
        vel[3 * i + 2] as f64,
    )
}

/// The view a probe field reads, and what it takes from it.
pub fn source(field: ProbeField) -> (&'static str, Reduce) {
    match field {
        ProbeField::Pressure => ("pressure", Reduce::Value),
        ProbeField::Density => ("density", Reduce::Value),
        ProbeField::Speed => ("velocity", Reduce::Magnitude),
        ProbeField::VelocityX => ("velocity", Reduce::Component(0)),
        ProbeField::VelocityY => ("velocity", Reduce::Component(1)),
        ProbeField::VelocityZ => ("velocity", Reduce::Component(2)),
        ProbeField::Temperature => ("temperature", Reduce::Value),
        ProbeField::LiquidFraction => ("liquid_fraction", Reduce::Value),
    }
}

/// Shepard-normalised SPH interpolation sum_j V_j A_j W / sum_j V_j W at `x` (NaN if no
/// particle lies within h, or the frame lacks the field).
pub fn interpolate(setup: &Setup, frame: &FrameData, field: ProbeField, x: DVec3) -> f64 {
    let kernel = Kernel::new(setup.h, setup.dim);
    let (view, reduce) = source(field);
    let Some(column) = frame.column(view) else {
        return f64::NAN;
    };
    let rho = frame.values("density");
    let (mut num, mut den) = (0.0, 0.0);
    for (i, (pos, &rho_i)) in frame.pos.iter().zip(rho).enumerate() {
        let p = DVec3::from_array(pos.map(f64::from));
        let w = kernel.w(setup.separation(x, p).length());
        if w == 0.0 {
            continue;
        }
        let a = match reduce {
            Reduce::Value => column.data[i] as f64,
            Reduce::Component(c) => velocity(&column.data, i)[c],
            Reduce::Magnitude => velocity(&column.data, i).length(),
        };
        let vw = setup.mass / rho_i as f64 * w;
        num += vw * a;
        den += vw;
    }
    if den > 0.0 {
        num / den
    } else {
        f64::NAN
    }
}
