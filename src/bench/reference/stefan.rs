//! The one-phase Stefan problem: the melt front against the similarity solution.

use super::conduction::{constants, erfc, middle_rows};
use crate::scene::Setup;
use crate::sim::FrameData;

/// The one-phase Stefan problem: the first fluid body is held at T_w, the second starts at its
/// solidus T_m; the melt front (liquid fraction 1/2 on its middle rows, linear between
/// particles, from the held surface at x = -R) against s = 2 lambda_s sqrt(alpha t),
/// lambda_s e^(lambda_s^2) erf(lambda_s) = St / sqrt(pi), St = cp (T_w - T_m) / L. Relative error.
pub fn stefan_error(setup: &Setup, frame: &FrameData, time: f64) -> Result<f64, String> {
    Ok((stefan_front(setup, frame)? / stefan_exact(setup, time)? - 1.0).abs())
}

/// The melt front of a frame (m from the held surface at x = -R): liquid fraction 1/2 on the
/// middle rows, linear between particles.
pub fn stefan_front(setup: &Setup, frame: &FrameData) -> Result<f64, String> {
    let liquid_fraction = frame.values("liquid_fraction");
    if liquid_fraction.len() != frame.pos.len() {
        return Err("the frame has no liquid fraction".into());
    }
    let mut line: Vec<(f64, f64)> = middle_rows(setup, frame, 1)?
        .into_iter()
        .map(|i| (frame.pos[i][0] as f64, liquid_fraction[i] as f64))
        .collect();
    line.sort_by(|a, b| a.0.total_cmp(&b.0));
    let k = line
        .iter()
        .position(|p| p.1 < 0.5)
        .ok_or("the whole body melted")?;
    let front = if k == 0 {
        line[0].0
    } else {
        let (a, b) = (line[k - 1], line[k]);
        a.0 + (b.0 - a.0) * (a.1 - 0.5) / (a.1 - b.1)
    };
    Ok(front + setup.radius)
}

/// The similarity solution's front at `time` (s): 2 lambda_s sqrt(alpha t) (m).
pub fn stefan_exact(setup: &Setup, time: f64) -> Result<f64, String> {
    let (rho_cp, lambda, latent, solidus) = constants(setup)?;
    let t_m = solidus.ok_or("the case needs a solidus")?;
    let t_w = setup.scene.fluids[0]
        .temperature
        .ok_or("the held body needs a temperature")?;
    let cp = rho_cp / setup.scene.materials[&setup.scene.fluids[0].material].rest_density();
    let st = cp * (t_w - t_m) / latent;
    Ok(2.0 * stefan_lambda(st) * (lambda / rho_cp * time).sqrt())
}

/// lambda with lambda e^(lambda^2) erf(lambda) = St / sqrt(pi), by bisection.
pub fn stefan_lambda(st: f64) -> f64 {
    let f = |l: f64| l * (l * l).exp() * (1.0 - erfc(l)) - st / std::f64::consts::PI.sqrt();
    let (mut lo, mut hi) = (0.0, 3.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stefan_lambda_and_erfc_match_the_tabulated_values() {
        // ../shared/VALIDATION.md: St 0.1 -> 0.2200, 0.5 -> 0.4648, 1 -> 0.6201, 2 -> 0.8006
        for (st, l) in [(0.1, 0.2200), (0.5, 0.4648), (1.0, 0.6201), (2.0, 0.8006)] {
            assert!(
                (stefan_lambda(st) - l).abs() < 1e-4,
                "St {st}: {}",
                stefan_lambda(st)
            );
        }
        assert!((erfc(0.0) - 1.0).abs() < 1e-7 && (erfc(1.0) - 0.157299207).abs() < 2e-7);
        assert!((erfc(-1.0) - 1.842700793).abs() < 2e-7);
    }
}
