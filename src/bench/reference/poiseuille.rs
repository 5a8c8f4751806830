//! Transient Poiseuille flow (Morris, Fox & Zhu, "Modeling low Reynolds number incompressible
//! flows using SPH", J. Comput. Phys. 136, 1997): fluid at rest between no-slip plates at
//! y = 0 and y = L, driven by a body force F along x from t = 0, periodic along x.

use super::channel::Channel;
use crate::scene::Setup;
use crate::sim::FrameData;
use std::f64::consts::PI;

/// u_x(y, t) = F/(2 nu) y (L - y) - sum_n 4 F L^2 / (nu pi^3 (2n+1)^3) sin((2n+1) pi y / L)
/// exp(-(2n+1)^2 pi^2 nu t / L^2) (m/s), y from the lower plate; the series to 1e-12 of the
/// steady peak (by the modes' amplitudes).
pub fn poiseuille_velocity(f: f64, nu: f64, l: f64, y: f64, t: f64) -> f64 {
    let mut u = f / (2.0 * nu) * y * (l - y);
    for n in 0..1000 {
        let k = (2 * n + 1) as f64;
        // the mode's amplitude decides where the series ends (its sine vanishes at some y)
        let amplitude = 4.0 * f * l * l / (nu * PI.powi(3) * k.powi(3))
            * (-k * k * PI * PI * nu * t / (l * l)).exp();
        u -= amplitude * (k * PI * y / l).sin();
        if amplitude < 1e-12 * f * l * l / nu {
            break;
        }
    }
    u
}

/// The velocity's relative L2 error over the transient against the series (Channel::
/// transient_l2), F gravity's x component.
pub fn poiseuille_error(setup: &Setup, frames: &[(f64, FrameData)]) -> Result<f64, String> {
    let c = Channel::of(setup)?;
    let f = setup.gravity.x;
    c.transient_l2(frames, |y, t| poiseuille_velocity(f, c.nu, c.gap, y, t))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Morris' case (nu = 1e-6 m^2/s, L = 1 mm, F = 2e-4 m/s^2): steady peak F L^2 / (8 nu) =
    /// 2.5e-5 m/s, no flow at the start or at the plates, and at t = L^2 / nu the peak short of
    /// steady by the first mode's share, 32 / pi^3 exp(-pi^2), within 1 %.
    #[test]
    fn the_series_starts_at_rest_and_ends_parabolic() {
        let (f, nu, l): (f64, f64, f64) = (2e-4, 1e-6, 1e-3);
        let steady = f * l * l / (8.0 * nu);
        assert!((steady - 2.5e-5).abs() < 1e-15);
        assert!(poiseuille_velocity(f, nu, l, 0.5 * l, 0.0).abs() < 1e-3 * steady);
        assert!(poiseuille_velocity(f, nu, l, 0.0, 0.3).abs() < 1e-12);
        let late = poiseuille_velocity(f, nu, l, 0.5 * l, 1.0);
        let first = 32.0 / PI.powi(3) * (-PI * PI).exp();
        let gap = 1.0 - late / steady;
        assert!((gap / first - 1.0).abs() < 0.01, "{gap} vs {first}");
    }
}
