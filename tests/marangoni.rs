//! Marangoni stress (src/sim/surface_tension/marangoni.rs): its acceleration against the CPU
//! twin (src/cpu/marangoni.rs).

mod common;

use common::case::Case;
use common::{scalars, vectors, worst, Rng};
use glam::DVec3;
use smelt::cpu::jeske2023::Jeske2023;
use smelt::cpu::kernel::Kernel;
use smelt::cpu::marangoni::Marangoni;
use smelt::scene;
use smelt::sim::linear::{Convergence, GpuDecides};
use smelt::sim::schedule::Slot;
use smelt::sim::{boundary::akinci2012, state, Simulation};

/// Two blocks at rest side by side at 320 K and 380 K on a floor, gamma = 12 N/m at 300 K
/// falling to 6 at 400 K, 2D and 3D, also with random support radii between 0.8 h and 2^(1/d) h
/// (volume contraction's): the GPU's acceleration within 1e-4 of the CPU twins' cohesion plus
/// Marangoni stress, and the stress is seen (the cohesion alone gives another).
#[test]
fn marangoni_matches_the_cpu_twin() {
    let Some(ctx) = common::gpu() else { return };
    for (dim, mixed) in [(2u32, false), (3, false), (2, true), (3, true)] {
        let mut c = Case::new(dim, 0.001, 0.01);
        let still = c.point(&[0.0; 3]);
        c = c.line(&format!("gravity = {still}"));
        let top = if dim == 3 { 0.008 } else { 0.012 };
        if mixed {
            c = c.mixed_radii();
        }
        let file = c
            .domain(&[-0.01; 3], &[0.03; 3])
            .boundary_plane(&[top / 2.0, 0.0, top / 2.0], &[0.0, 1.0, 0.0], &[top, top])
            .table("pressure", "initial_relaxation = 0")
            .table(
                "surface_tension",
                "method = \"jeske2023\"\nmarangoni = true\ntolerance = 1e-6",
            )
            .gamma_blocks(top)
            .file(&format!("marangoni{dim}{mixed}"));
        let mut setup = scene::load(&file, &[]).unwrap();
        let mut rng = Rng(41 + dim as u64);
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
        let v = vectors(&sim.read_field(state::VEL).unwrap());
        let rho = scalars(&mut sim, state::RHO);
        // the cooler block's particles lie left of the middle
        let gamma: Vec<f64> = x
            .iter()
            .map(|p| if p.x < top / 2.0 { 10.8 } else { 7.2 })
            .collect();
        let scale: Vec<f64> = gamma.iter().map(|g| g / 12.0).collect();
        let kernel = Kernel::new(setup.h, dim);
        let bpos: Vec<[f32; 4]> = sim.read_field(akinci2012::POS).unwrap();
        let walls: Vec<(DVec3, f64)> = bpos.iter().map(|p| (common::d3(p), p[3] as f64)).collect();
        let stress = Marangoni {
            x: &x,
            rho: &rho,
            gamma: &gamma,
            mass: setup.mass,
            kernel,
            walls: &walls,
            h: &radii,
            dim,
            period: setup.period(),
        }
        .acceleration();
        let cohesion = Jeske2023 {
            x: &x,
            v: &v,
            rho: &rho,
            mass: setup.mass,
            kernel,
            radius: setup.radius,
            h: &radii,
            dim,
            sigma: common::jeske_sigma(&setup, 12.0),
            scale: &scale,
            linearised: false,
            walls: &[],
            rest_density: setup.rest_density,
            dt: sim.params.dt as f64,
            period: setup.period(),
        };
        let conv = Convergence {
            min_iterations: 1,
            max_iterations: 1000,
            tolerance: 1e-6,
            dt_power: 0,
        };
        let mut dv = vec![DVec3::ZERO; x.len()];
        cohesion.solve(&mut dv, &mut GpuDecides { last: 1 }, &conv);
        let a_cohesion: Vec<DVec3> = dv.iter().map(|d| *d / cohesion.dt).collect();
        let a_cpu: Vec<DVec3> = a_cohesion
            .iter()
            .zip(&stress)
            .map(|(a, s)| *a + *s)
            .collect();
        let a_gpu = vectors(&sim.read_field(state::ACCEL).unwrap());
        let (e_a, a_max) = worst(&a_gpu, &a_cpu);
        let (e_alone, _) = worst(&a_gpu, &a_cohesion);
        let s_max = stress.iter().fold(0.0f64, |m, s| m.max(s.length()));
        eprintln!(
            "{dim}D mixed radii {mixed}: {} particles; acceleration {e_a:.1e} of {a_max:.3e} m/s^2, Marangoni up to \
             {s_max:.3e} m/s^2 (without it {e_alone:.2e})",
            x.len()
        );
        assert!(e_a < 1e-4, "{dim}D: acceleration {e_a:e}");
        assert!(
            e_alone > 1e-3,
            "{dim}D: the stress is not seen ({e_alone:e})"
        );
    }
}
