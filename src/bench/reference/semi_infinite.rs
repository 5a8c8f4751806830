//! Semi-infinite conduction from a held surface: the erfc solution.

use super::conduction::{constants, erfc, middle_rows};
use crate::scene::Setup;
use crate::sim::FrameData;

/// Semi-infinite conduction: the first fluid body is held at T_s on x < 0, the second starts at
/// T_i; the largest |T - T_exact| over the second body's middle rows at `time`, a fraction of
/// T_s - T_i, with T_exact = T_i + (T_s - T_i) erfc((x + R) / (2 sqrt(alpha t))) (the surface
/// at the centre line of the held particles, x = -R).
pub fn semi_infinite_error(setup: &Setup, frame: &FrameData, time: f64) -> Result<f64, String> {
    let temp = |k: usize| setup.scene.fluids.get(k).and_then(|b| b.temperature);
    let (Some(t_s), Some(t_i)) = (temp(0), temp(1)) else {
        return Err("the case needs the temperatures of both bodies".into());
    };
    let (rho_cp, lambda, _, _) = constants(setup)?;
    let alpha = lambda / rho_cp;
    let rows = middle_rows(setup, frame, 1)?;
    let temperature = frame.values("temperature");
    let worst = rows
        .iter()
        .map(|&i| {
            let x = frame.pos[i][0] as f64;
            let exact =
                t_i + (t_s - t_i) * erfc((x + setup.radius) / (2.0 * (alpha * time).sqrt()));
            (temperature[i] as f64 - exact).abs() / (t_s - t_i).abs()
        })
        .fold(0.0, f64::max);
    Ok(worst)
}
