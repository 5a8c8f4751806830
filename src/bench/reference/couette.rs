//! Transient Couette flow: fluid at rest between two plates a gap L apart, the upper plate set
//! moving at U along x at t = 0 (periodic in x). With u(0, t) = 0, u(L, t) = U, u(y, 0) = 0:
//! u(y, t) = U y / L + sum_{n>=1} 2 U (-1)^n / (n pi) sin(n pi y / L) exp(-n^2 pi^2 nu t / L^2)
//! (separation of variables; Morris, Fox & Zhu 1997, J. Comput. Phys. 136, test the same flow).

use super::channel::Channel;
use crate::scene::Setup;
use crate::sim::FrameData;
use std::f64::consts::PI;

/// u(y, t) (m/s) for the plate speed `u` (m/s), kinematic viscosity `nu` (m^2/s) and gap `l`
/// (m), y from the resting plate.
pub fn couette_velocity(u: f64, nu: f64, l: f64, y: f64, t: f64) -> f64 {
    let mut v = u * y / l;
    for n in 1..100_000 {
        let k = n as f64;
        let decay = (-k * k * PI * PI * nu * t / (l * l)).exp();
        let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
        v += 2.0 * u * sign / (k * PI) * (k * PI * y / l).sin() * decay;
        // the modes' envelope 2 U / (n pi) exp(...) decides where the series ends
        if 2.0 * u / (k * PI) * decay < 1e-9 * u {
            break;
        }
    }
    v
}

/// The velocity's relative L2 error over the transient against the series (Channel::
/// transient_l2), U the x velocity of the one moving boundary body (the lid).
pub fn couette_error(setup: &Setup, frames: &[(f64, FrameData)]) -> Result<f64, String> {
    let c = Channel::of(setup)?;
    let [lid] = setup.boundary_motions.as_slice() else {
        return Err("the case needs exactly one moving boundary body (the lid)".into());
    };
    let u = lid.velocity.x;
    c.transient_l2(frames, |y, t| couette_velocity(u, c.nu, c.gap, y, t))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// At rest at the start (away from the lid), the lid's speed at the lid, linear when
    /// steady, and at t = L^2 / nu the middle short of steady by the first odd mode,
    /// 2 / pi exp(-pi^2) sin(pi / 2) (the n = 2 mode vanishes there), within 1 %.
    #[test]
    fn the_series_starts_at_rest_and_ends_linear() {
        let (u, nu, l): (f64, f64, f64) = (2.5e-5, 1e-6, 1e-3);
        assert!(couette_velocity(u, nu, l, 0.5 * l, 0.0).abs() < 1e-3 * u);
        assert!((couette_velocity(u, nu, l, l, 0.2) - u).abs() < 1e-9 * u);
        assert!((couette_velocity(u, nu, l, 0.3 * l, 100.0) - 0.3 * u).abs() < 1e-12);
        let late = couette_velocity(u, nu, l, 0.5 * l, 1.0);
        let first = 2.0 / PI * (-PI * PI).exp();
        let gap = 0.5 - late / u;
        assert!((gap / first - 1.0).abs() < 0.01, "{gap} vs {first}");
    }
}
