//! Explicit surface tension and adhesion (Akinci et al. 2013,
//! src/sim/surface_tension/akinci2013.rs): its normals and acceleration against the CPU twin
//! (src/cpu/akinci2013.rs).

mod common;

use common::case::Case;
use common::{scalars, vectors, worst, Rng};
use glam::DVec3;
use smelt::cpu::akinci2013::{coefficient, Akinci2013};
use smelt::cpu::kernel::Kernel;
use smelt::scene;
use smelt::sim::schedule::Slot;
use smelt::sim::surface_tension::akinci2013::NORMAL;
use smelt::sim::{boundary::akinci2012, state, Simulation};

/// A jittered block of water at 10 N/m without walls and on a floor with adhesion 20 N/m, 2D
/// and 3D, on the floor also with random support radii between 0.8 h and 2^(1/d) h (volume
/// contraction's): the GPU's normals within 1e-5 of the CPU twin's largest, its acceleration
/// within 1e-4; the adhesion and the radii are seen (the twin without walls, or at one h,
/// gives another acceleration).
#[test]
fn akinci2013_matches_the_cpu_twin() {
    let Some(ctx) = common::gpu() else { return };
    for (dim, floor, mixed) in [
        (2u32, false, false),
        (3, false, false),
        (2, true, false),
        (3, true, false),
        (2, true, true),
        (3, true, true),
    ] {
        let mut c = Case::new(dim, 0.001, 0.01);
        let still = c.point(&[0.0; 3]);
        c = c.line(&format!("gravity = {still}"));
        c = c.domain(&[-0.01; 3], &[0.03; 3]);
        let top = if dim == 3 { 0.008 } else { 0.012 };
        if floor {
            c = c
                .boundary_plane(&[top / 2.0, 0.0, top / 2.0], &[0.0, 1.0, 0.0], &[top, top])
                .line("adhesion = 20.0");
        }
        if mixed {
            c = c.mixed_radii();
        }
        let file = c
            .table("pressure", "initial_relaxation = 0")
            .table("surface_tension", "method = \"akinci2013\"")
            .table(
                "materials.water",
                "density = 1000.0\nsurface_tension = 10.0",
            )
            .fluid_box(&[0.0; 3], &[top, top, top])
            .line("material = \"water\"")
            .file(&format!("akinci{dim}{floor}{mixed}"));
        let mut setup = scene::load(&file, &[]).unwrap();
        let mut rng = Rng(31 + dim as u64);
        common::jitter(&mut setup.fluid_positions, &mut rng, dim, 4e-4);
        let mut sim = Simulation::new(&ctx, &setup).unwrap();
        if mixed {
            common::random_radii(&ctx, &sim, &setup, &mut rng);
        }
        sim.prepare().unwrap();
        sim.evaluate(&[Slot::Factor, Slot::Forces]).unwrap();
        let pos: Vec<[f32; 4]> = sim.read_field(state::POS).unwrap();
        let x = vectors(&pos);
        let radii: Vec<f64> = match mixed {
            true => pos.iter().map(|p| p[3] as f64).collect(),
            false => Vec::new(),
        };
        let rho = scalars(&mut sim, state::RHO);
        let model = coefficient(10.0, setup.h, setup.rest_density, dim);
        let walls: Vec<(DVec3, f64, f64)> = match floor {
            true => sim
                .read_field::<[f32; 4]>(akinci2012::POS)
                .unwrap()
                .iter()
                .map(|p| (common::d3(p), p[3] as f64, 20.0 * model / 10.0))
                .collect(),
            false => Vec::new(),
        };
        let st = Akinci2013 {
            x: &x,
            rho: &rho,
            mass: setup.mass,
            kernel: Kernel::new(setup.h, dim),
            gamma: model,
            walls: &walls,
            rest_density: setup.rest_density,
            h: &radii,
            dim,
            period: setup.period(),
        };
        let normals = st.normals();
        let (e_n, n_max) = worst(&vectors(&sim.read_field(NORMAL).unwrap()), &normals);
        let a_gpu = vectors(&sim.read_field(state::ACCEL).unwrap());
        let (e_a, a_max) = worst(&a_gpu, &st.acceleration(&normals));
        let alone = Akinci2013 { walls: &[], ..st };
        let e_alone = worst(&a_gpu, &alone.acceleration(&normals)).0;
        if mixed {
            let one = Akinci2013 { h: &[], ..st };
            let e_one = worst(&a_gpu, &one.acceleration(&one.normals())).0;
            assert!(e_one > 1e-3, "{dim}D: radii unseen ({e_one:e})");
        }
        eprintln!(
            "{dim}D floor {floor} mixed radii {mixed}: {} particles; normals {e_n:.1e} of {n_max:.3}, acceleration \
             {e_a:.1e} of {a_max:.3e} m/s^2 (without walls {e_alone:.2})",
            x.len()
        );
        assert!(n_max > 0.1, "{dim}D: no surface");
        assert!(e_n < 1e-5, "{dim}D: normals {e_n:e}");
        assert!(e_a < 1e-4, "{dim}D: acceleration {e_a:e}");
        assert_eq!(e_alone > 1e-3, floor, "{dim}D: walls' part {e_alone:e}");
    }
}
