//! Periodic domains (`domain.periodic`): particles cross the faces and interact with the
//! nearest images across them.

mod common;

use common::case::Case;
use common::d3;
use smelt::scene;
use smelt::sim::Simulation;

/// Fluid filling a domain periodic along every axis, without gravity, carried at a uniform
/// velocity (0.1, 0.05, 0.03 m/s) across the faces, twice along x: it stays a
/// rigid lattice, so each particle ends where x0 + v t puts it (taken back into the domain)
/// within 1e-3 of the spacing (the f32 round-off of 800 position updates), the density error stays below 0.1 %, and the kinetic energy
/// stays within 1e-5.
#[test]
fn fluid_carried_across_periodic_faces_stays_a_lattice() {
    let Some(ctx) = common::gpu() else { return };
    for dim in [2u32, 3] {
        let (periodic, v) = if dim == 2 {
            ("\"x\", \"y\"", [0.1, 0.05, 0.0])
        } else {
            ("\"x\", \"y\", \"z\"", [0.1, 0.05, 0.03])
        };
        let zero = if dim == 2 {
            "[0.0, 0.0]"
        } else {
            "[0.0, 0.0, 0.0]"
        };
        let file = Case::new(dim, 0.01, 4.0)
            .line(&format!("gravity = {zero}"))
            .domain(&[0.0; 3], &[0.2; 3])
            .line(&format!("periodic = [{periodic}]"))
            .table("pressure", "initial_relaxation = 0")
            .fluid_box(&[0.0; 3], &[0.2; 3])
            .vector("velocity", &v)
            .file(&format!("carried{dim}"));
        let setup = scene::load(&file, &[]).unwrap();
        let mut sim = Simulation::new(&ctx, &setup).unwrap();
        sim.prepare().unwrap();
        let start = sim.read_frame(false).unwrap();
        let ke0 =
            0.5 * setup.mass * start.pos.len() as f64 * glam::DVec3::from_array(v).length_squared();
        let mut worst_density = 0.0f64;
        while sim.time < 4.0 {
            let r = sim.step().unwrap();
            worst_density = worst_density.max(r.density_error_max);
        }
        let end = sim.read_frame(false).unwrap();
        let period = setup.period();
        let mut worst = 0.0f64;
        for (k, &id) in end.ids.iter().enumerate() {
            let x0 = d3(&start.pos[start.ids.iter().position(|&i| i == id).unwrap()]);
            let want = x0 + glam::DVec3::from_array(v) * sim.time;
            let d = setup.separation(d3(&end.pos[k]), want);
            worst = worst.max(d.length());
            for a in (0..3).filter(|&a| period[a] > 0.0) {
                let x = end.pos[k][a] as f64;
                assert!(
                    x >= setup.domain_min[a] && x <= setup.domain_max[a],
                    "{dim}D: particle {id} at {x} outside the domain along axis {a}"
                );
            }
        }
        let ke: f64 = {
            let v = end.values("velocity");
            (0..end.pos.len())
                .map(|k| {
                    let s: f64 = (0..3).map(|c| (v[3 * k + c] as f64).powi(2)).sum();
                    0.5 * setup.mass * s
                })
                .sum()
        };
        // a particle at a face that missed its images across it would lack half its density
        let (lo, hi) = end
            .values("density")
            .iter()
            .fold((f64::MAX, 0.0f64), |(a, b), &r| {
                (a.min(r as f64), b.max(r as f64))
            });
        let rho0 = setup.rest_density;
        assert!(
            (lo / rho0 - 1.0).abs() < 1e-3 && (hi / rho0 - 1.0).abs() < 1e-3,
            "{dim}D: density {lo}..{hi}"
        );
        let spacing = 2.0 * setup.radius;
        eprintln!(
            "{dim}D: {} particles to t = {:.3} s: largest offset {:.2e} of the spacing, \
             compression {:.2e}, kinetic energy {:+.2e}",
            end.pos.len(),
            sim.time,
            worst / spacing,
            worst_density,
            ke / ke0 - 1.0
        );
        assert!(worst < 1e-3 * spacing, "{dim}D: off by {worst:e} m");
        assert!(
            worst_density < 1e-3,
            "{dim}D: compression {worst_density:e}"
        );
        assert!((ke / ke0 - 1.0).abs() < 1e-5, "{dim}D: kinetic energy");
    }
}
