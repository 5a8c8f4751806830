//! The hydrostatic column: its pressure profile against rho0 g (H - y).

use crate::bench::fit::relative_l2;
use crate::output::probes;
use crate::scene::{FluidShape, ProbeField, Setup};
use crate::sim::FrameData;

/// The hydrostatic column's kernel-interpolated pressure (averaged over `frames`) against
/// rho0 g (H - y), from 2h above the floor to 2h below the surface, every h/2. The column is the
/// first fluid body, a box from y = 0; its height H at rest density is the particle volume
/// m / rho0 times the count over the cross-section.
#[derive(Clone, Debug)]
pub struct HydrostaticProfile {
    /// Relative L2 error of the core's profile: at each height the pressure averaged over
    /// vertical lines h/2 apart that stay at least 2h from every side wall (their kernel
    /// supports hold no particle touching a side wall). The validation metric: one line
    /// alone follows the per-particle noise (centre line of the 3D column: 0.73 % and 1.94 %
    /// in two runs whose walls sat 0.003 mm apart).
    pub core_l2: f64,
    /// Mean of p - rho0 g (H - y) over the core's profile (Pa).
    pub core_offset: f64,
    /// Relative L2 error on the column's centre line.
    pub centre_l2: f64,
    /// Mean of p - rho0 g (H - y) on the centre line (Pa): a uniform offset, as from a column
    /// that stands higher or lower than H.
    pub centre_offset: f64,
    /// Relative L2 error on the centre line once that offset is taken away: the profile's shape.
    pub centre_shape_l2: f64,
    /// Relative L2 error of the pressure averaged over each height's middle 80 % (9 points
    /// across the width, and 9 across the depth in 3D).
    pub layer_l2: f64,
    /// The core's profile: (height y in m, pressure in Pa), bottom up.
    pub core: Vec<(f64, f64)>,
    /// The column's height H at rest density (m): the reference is rho0 g (H - y).
    pub height: f64,
}

/// The hydrostatic column's profile errors (HydrostaticProfile) from `frames`: every point is
/// Shepard-interpolated in each frame and averaged over the frames.
pub fn hydrostatic_profile(
    setup: &Setup,
    frames: &[FrameData],
) -> Result<HydrostaticProfile, String> {
    let Some(FluidShape::Box { min, max }) = setup.scene.fluids.first().map(|f| &f.shape) else {
        return Err("the hydrostatic case needs a box of fluid".into());
    };
    let dim = setup.dim;
    let size: Vec<f64> = max.iter().zip(min).map(|(a, b)| a - b).collect();
    let cross = if dim == 3 { size[0] * size[2] } else { size[0] };
    let height = setup.fluid_positions.len() as f64 * setup.mass / setup.rest_density / cross;
    let g = setup.gravity.length();
    let h = setup.h;
    // the pressure at (x, y, z) over the frames
    let mean = |x: glam::DVec3| {
        frames
            .iter()
            .map(|f| probes::interpolate(setup, f, ProbeField::Pressure, x))
            .sum::<f64>()
            / frames.len().max(1) as f64
    };
    let across = |axis: usize| -> Vec<f64> {
        (0..9)
            .map(|k| min[axis] + size[axis] * (0.1 + 0.1 * k as f64))
            .collect()
    };
    let (xs, zs) = (across(0), if dim == 3 { across(2) } else { vec![0.0] });
    // the core's lines: h/2 apart, at least 2h from the side walls (the box's faces)
    let core = |axis: usize| -> Vec<f64> {
        let n = ((size[axis] - 4.0 * h) / (0.5 * h) + 1e-9).floor();
        (0..=n.max(-1.0) as i64)
            .map(|k| min[axis] + 2.0 * h + 0.5 * h * k as f64)
            .collect()
    };
    let (core_x, core_z) = (core(0), if dim == 3 { core(2) } else { vec![0.0] });
    if core_x.is_empty() || core_z.is_empty() {
        return Err(format!(
            "the column is under 4h = {:.3} m wide: no core at least 2h from its walls",
            4.0 * h
        ));
    }
    let (mut centre, mut layer, mut cores, mut heights) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut y = 2.0 * h;
    while y <= height - 2.0 * h {
        let reference = setup.rest_density * g * (height - y);
        let mid = glam::DVec3::new(
            min[0] + 0.5 * size[0],
            y,
            if dim == 3 {
                min[2] + 0.5 * size[2]
            } else {
                0.0
            },
        );
        centre.push((mean(mid), reference));
        // the mean pressure over the points (x, y, z) of a grid at this height
        let over = |xs: &[f64], zs: &[f64]| {
            zs.iter()
                .flat_map(|&z| xs.iter().map(move |&x| mean(glam::DVec3::new(x, y, z))))
                .sum::<f64>()
                / (xs.len() * zs.len()) as f64
        };
        layer.push((over(&xs, &zs), reference));
        cores.push((over(&core_x, &core_z), reference));
        heights.push(y);
        y += h / 2.0;
    }
    if centre.is_empty() {
        return Err(format!(
            "the column ({height:.3} m) is under 4h = {:.3} m high",
            4.0 * h
        ));
    }
    let offset = centre.iter().map(|(p, r)| p - r).sum::<f64>() / centre.len() as f64;
    let shape: Vec<(f64, f64)> = centre.iter().map(|&(p, r)| (p - offset, r)).collect();
    Ok(HydrostaticProfile {
        core_l2: relative_l2(&cores),
        core_offset: cores.iter().map(|(p, r)| p - r).sum::<f64>() / cores.len() as f64,
        centre_l2: relative_l2(&centre),
        centre_offset: offset,
        centre_shape_l2: relative_l2(&shape),
        layer_l2: relative_l2(&layer),
        core: heights
            .iter()
            .zip(&cores)
            .map(|(&y, &(p, _))| (y, p))
            .collect(),
        height,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::Column;

    /// A 2D lattice column (the hydrostatic_2d scene's box, R = 10 mm) carrying exact
    /// pressures, then exact ones plus 50 Pa, then 1 % too steep ones: the interpolation
    /// points lie midway between lattice rows and columns, where a Shepard interpolation of a
    /// linear field is exact.
    #[test]
    fn hydrostatic_profile_of_exact_offset_and_steep_columns() {
        let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenes/validation/hydrostatic_2d.toml");
        let setup = crate::scene::load(&file, &[]).unwrap();
        let Some(FluidShape::Box { min, max }) = setup.scene.fluids.first().map(|f| &f.shape)
        else {
            panic!("the hydrostatic_2d scene's column is a box");
        };
        let width = max[0] - min[0];
        let height = setup.fluid_positions.len() as f64 * setup.mass / setup.rest_density / width;
        let rho_g = setup.rest_density * setup.gravity.length();
        let frame = |p: &dyn Fn(f64) -> f64| FrameData {
            pos: setup
                .fluid_positions
                .iter()
                .map(|x| x.as_vec3().to_array())
                .collect(),
            columns: vec![
                Column::scalar(
                    "pressure",
                    setup
                        .fluid_positions
                        .iter()
                        .map(|x| p(x.y) as f32)
                        .collect(),
                ),
                Column::scalar(
                    "density",
                    vec![setup.rest_density as f32; setup.fluid_positions.len()],
                ),
            ],
            ..Default::default()
        };
        let exact = hydrostatic_profile(&setup, &[frame(&|y| rho_g * (height - y))]).unwrap();
        for e in [
            exact.core_l2,
            exact.centre_l2,
            exact.centre_shape_l2,
            exact.layer_l2,
        ] {
            assert!(e < 1e-5, "{exact:?}");
        }
        assert!(exact.centre_offset.abs() < 0.05 && exact.core_offset.abs() < 0.05);
        let raised =
            hydrostatic_profile(&setup, &[frame(&|y| rho_g * (height - y) + 50.0)]).unwrap();
        assert!((raised.centre_offset - 50.0).abs() < 0.05, "{raised:?}");
        assert!((raised.core_offset - 50.0).abs() < 0.05, "{raised:?}");
        assert!(
            (raised.core_l2 - raised.centre_l2).abs() < 1e-5,
            "{raised:?}"
        );
        assert!(raised.centre_shape_l2 < 1e-5, "{raised:?}");
        assert!(raised.centre_l2 > 0.005 && (raised.layer_l2 - raised.centre_l2).abs() < 1e-5);
        let steep =
            hydrostatic_profile(&setup, &[frame(&|y| 1.01 * rho_g * (height - y))]).unwrap();
        assert!((steep.centre_l2 - 0.01).abs() < 1e-5, "{steep:?}");
        assert!((steep.layer_l2 - 0.01).abs() < 1e-5, "{steep:?}");
        assert!((steep.core_l2 - 0.01).abs() < 1e-5, "{steep:?}");
        assert!(steep.centre_shape_l2 > 0.001, "{steep:?}");
    }
}
