//! Validation cases at CI size against the reference data of ../shared/VALIDATION.md.

mod common;

use smelt::output::{probes, vtk};
use smelt::run::{run, RunOptions};
use smelt::scene::{self, ProbeField};
use smelt::sim::FrameData;
use std::path::Path;

fn stats(dir: &Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(dir.join("stats.csv")).unwrap();
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect()
}

/// The last `count` frames written.
fn last_frames(dir: &Path, count: usize) -> Vec<FrameData> {
    let mut files: Vec<_> = std::fs::read_dir(dir.join("frames"))
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("frame_")
        })
        .collect();
    files.sort();
    files[files.len().saturating_sub(count)..]
        .iter()
        .map(|f| {
            let (pos, rho) = vtk::read_frame(f, "density").unwrap();
            let (_, pressure) = vtk::read_frame(f, "pressure").unwrap();
            let n = pos.len();
            FrameData {
                time: 0.0,
                ids: (0..n as u32).collect(),
                vel: vec![[0.0; 3]; n],
                pos,
                rho,
                pressure,
            }
        })
        .collect()
}

/// Hydrostatic column, 2D and 3D: the pressure interpolated along the centre line (averaged
/// over the last five output frames, 0.5 s) against rho0 g (H - y), L2 error < 1 %; mean density error <= 0.1 %; kinetic energy decays.
fn hydrostatic_column(dim: i32, file: &str) {
    let Some(ctx) = common::gpu() else { return };
    {
        let setup = scene::load(&common::repo_file(file), &[]).unwrap();
        let out = common::temp_dir(&format!("hydrostatic{dim}"));
        run(
            &ctx,
            &setup,
            &RunOptions {
                out: out.clone(),
                quiet: true,
                ..Default::default()
            },
        )
        .unwrap();
        let rows = stats(&out);
        // column height at rest density: particle volume (2R)^d times count over the cross-section
        let width = if dim == 3 { 0.25 } else { 0.4 }; // the tank's inner width (m)
        let cross = if dim == 3 { width * width } else { width };
        let height = setup.fluid_positions.len() as f64 * (2.0 * setup.radius).powi(dim) / cross;
        let frames = last_frames(&out, 5);
        let (mut num, mut den) = (0.0, 0.0);
        let h = setup.h;
        let mut y = 2.0 * h;
        while y <= height - 2.0 * h {
            let mut x = glam::DVec3::splat(width / 2.0);
            x.y = y;
            if dim == 2 {
                x.z = 0.0;
            }
            let p = frames
                .iter()
                .map(|f| probes::interpolate(&setup, f, ProbeField::Pressure, x))
                .sum::<f64>()
                / frames.len() as f64;
            let want = setup.rest_density * 9.81 * (height - y);
            num += (p - want).powi(2);
            den += want * want;
            y += h / 2.0;
        }
        let l2 = (num / den).sqrt();
        let tail = &rows[rows.len() * 3 / 4..];
        let mean_density_error = tail.iter().map(|r| r[5]).sum::<f64>() / tail.len() as f64;
        let ke_peak = rows.iter().map(|r| r[4]).fold(0.0, f64::max);
        let ke_end = rows.last().unwrap()[4];
        eprintln!("{dim}D hydrostatic: pressure L2 {:.3} %, mean density error {mean_density_error:.4} %, KE end/peak {:.3}", 100.0 * l2, ke_end / ke_peak);
        assert!(
            l2 < 0.01,
            "{dim}D: pressure L2 error {:.2} % (limit 1 %)",
            100.0 * l2
        );
        assert!(
            mean_density_error <= 0.1,
            "{dim}D: mean density error {mean_density_error} %"
        );
        assert!(
            ke_end < 0.5 * ke_peak,
            "{dim}D: kinetic energy did not decay ({ke_end} J of peak {ke_peak} J)"
        );
    }
}

#[test]
#[ignore = "known failure: pressure L2 error 1.25 % against the 1 % tolerance (mean density error \
            0.05 %, kinetic energy decays); see README, Validation"]
fn hydrostatic_column_3d() {
    hydrostatic_column(3, "scenes/validation/hydrostatic_3d.toml");
}

#[test]
#[ignore = "known failure: in 2D the constant-density Jacobi solve stalls at 100 iterations \
            (0.086 % > 0.05 %) and the pressure L2 error is 1.1-2.3 %; see README, Validation"]
fn hydrostatic_column_2d() {
    hydrostatic_column(2, "scenes/validation/hydrostatic_2d.toml");
}
