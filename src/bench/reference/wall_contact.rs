//! A body on a conducting wall: the contact solution of two semi-infinite solids.

use super::conduction::{constants, erfc, material_constants};
use crate::scene::Setup;
use crate::sim::FrameData;

/// The wall particles of a frame (walls_NNNNN.vtp): positions, temperatures (K), and 1 where
/// the wall conducts.
pub struct WallFrame {
    pub pos: Vec<[f32; 3]>,
    pub temperature: Vec<f32>,
    pub conducts: Vec<f32>,
}

/// A body on a conducting wall (scenes/validation/wall_contact_2d.toml): the first fluid body at
/// T_1 on the first wall at T_2, both semi-infinite; the contact solution T_c = (e_1 T_1 + e_2
/// T_2) / (e_1 + e_2), e = sqrt(lambda rho cp), with T = T_c + (T_k - T_c) erf(|y - y_0| / (2
/// sqrt(alpha_k t))) on each side, y_0 midway between the lowest fluid particle and the highest
/// conducting wall particle. The largest error on the middle 20 % of the body's width, fluid
/// and wall, as fractions of T_1 - T_2.
pub fn wall_contact_error(
    setup: &Setup,
    frame: &FrameData,
    walls: &WallFrame,
    time: f64,
) -> Result<(f64, f64), String> {
    let t1 = setup.scene.fluids[0]
        .temperature
        .ok_or("the body needs a temperature")?;
    let wall = setup
        .scene
        .boundaries
        .first()
        .ok_or("the case needs a wall")?;
    let t2 = wall.temperature.ok_or("the wall needs a temperature")?;
    let (rc1, l1, _, _) = constants(setup)?;
    let (rc2, l2, _, _) = material_constants(
        setup,
        wall.material.as_deref().ok_or("the wall must conduct")?,
    )?;
    let (e1, e2) = ((l1 * rc1).sqrt(), (l2 * rc2).sqrt());
    let tc = (e1 * t1 + e2 * t2) / (e1 + e2);
    let conducting = || {
        walls
            .pos
            .iter()
            .zip(&walls.temperature)
            .zip(&walls.conducts)
            .filter(|(_, &c)| c > 0.0)
            .map(|(pt, _)| pt)
    };
    let top = conducting()
        .map(|(p, _)| p[1] as f64)
        .fold(f64::NEG_INFINITY, f64::max);
    if !top.is_finite() {
        return Err("the frame has no conducting wall particle".into());
    }
    let bottom = frame
        .pos
        .iter()
        .map(|p| p[1] as f64)
        .fold(f64::INFINITY, f64::min);
    let y0 = 0.5 * (top + bottom);
    let (lo, hi) = frame
        .pos
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p[0] as f64), b.max(p[0] as f64))
        });
    let middle = |x: f32| {
        let u = (x as f64 - lo) / (hi - lo);
        (0.4..=0.6).contains(&u)
    };
    let exact = |y: f64, tk: f64, alpha: f64| {
        tc + (tk - tc) * (1.0 - erfc((y - y0).abs() / (2.0 * (alpha * time).sqrt())))
    };
    let worst = |pts: &mut dyn Iterator<Item = (&[f32; 3], &f32)>, tk: f64, alpha: f64| {
        let errors: Vec<f64> = pts
            .filter(|(p, _)| middle(p[0]))
            .map(|(p, &t)| (t as f64 - exact(p[1] as f64, tk, alpha)).abs() / (t1 - t2).abs())
            .collect();
        (!errors.is_empty()).then(|| errors.into_iter().fold(0.0, f64::max))
    };
    let fluid = worst(
        &mut frame.pos.iter().zip(frame.values("temperature")),
        t1,
        l1 / rc1,
    );
    let wall = worst(&mut conducting(), t2, l2 / rc2);
    match (fluid, wall) {
        (Some(f), Some(w)) => Ok((f, w)),
        _ => Err("no fluid or no conducting wall particle in the middle columns".into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::Column;

    #[test]
    fn wall_contact_error_of_the_exact_solution_with_one_particle_off() {
        let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenes/validation/wall_contact_2d.toml");
        let setup = crate::scene::load(&file, &[]).unwrap();
        let (t1, t2, time) = (400.0, 300.0, 100.0);
        // e_1 = 1e3, e_2 = 2e3: T_c = 333.33 K; interface midway between y = 0.001 and -0.0012
        let tc = (1e3 * t1 + 2e3 * t2) / 3e3;
        let y0 = -0.0001;
        let exact = |y: f64, tk: f64, alpha: f64| {
            tc + (tk - tc) * (1.0 - erfc((y - y0).abs() / (2.0 * (alpha * time).sqrt())))
        };
        let fluid: Vec<[f32; 3]> = (0..11)
            .flat_map(|i| (0..5).map(move |j| [0.01 * i as f32, 0.001 + 0.002 * j as f32, 0.0]))
            .collect();
        let mut frame = FrameData {
            columns: vec![Column::scalar(
                "temperature",
                fluid
                    .iter()
                    .map(|p| exact(p[1] as f64, t1, 1e-6) as f32)
                    .collect(),
            )],
            pos: fluid,
            ..Default::default()
        };
        let wall: Vec<[f32; 3]> = (0..11)
            .flat_map(|i| (0..5).map(move |j| [0.01 * i as f32, -0.0012 - 0.002 * j as f32, 0.0]))
            .collect();
        let mut walls = WallFrame {
            temperature: wall
                .iter()
                .map(|p| exact(p[1] as f64, t2, 4e-6) as f32)
                .collect(),
            conducts: vec![1.0; wall.len()],
            pos: wall,
        };
        let (f, w) = wall_contact_error(&setup, &frame, &walls, time).unwrap();
        assert!(f < 1e-6 && w < 1e-6, "{f} {w}");
        // 0.5 K off in the middle column (x = 0.05) of each: 0.5 % of T_1 - T_2; off at the
        // edge (x = 0) is outside the middle columns
        frame.values_mut("temperature")[5 * 5 + 2] += 0.5;
        walls.temperature[5 * 5 + 1] -= 0.5;
        frame.values_mut("temperature")[0] += 10.0;
        let (f, w) = wall_contact_error(&setup, &frame, &walls, time).unwrap();
        assert!(
            (f - 0.005).abs() < 1e-5 && (w - 0.005).abs() < 1e-5,
            "{f} {w}"
        );
        // a wall particle that does not conduct is left out
        walls.conducts[5 * 5 + 1] = 0.0;
        let (_, w) = wall_contact_error(&setup, &frame, &walls, time).unwrap();
        assert!(w < 1e-6, "{w}");
        // no conducting wall: an error, not a zero
        walls.conducts.fill(0.0);
        assert!(wall_contact_error(&setup, &frame, &walls, time).is_err());
    }
}
