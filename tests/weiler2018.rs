//! Implicit viscosity (Weiler et al. 2018, src/sim/viscosity/weiler2018.rs): its passes and one
//! solve against the CPU twin (src/cpu/weiler2018.rs), and rigid rotation, which the operator
//! must not damp.

mod common;

use common::case::Case;
use common::{d3, random_radii, random_velocities, scalars, vectors, worst, Rng};
use glam::{DMat3, DVec3};
use smelt::cpu::kernel::Kernel;
use smelt::cpu::weiler2018::Weiler2018;
use smelt::scene;
use smelt::sim::linear::{Convergence, GpuDecides};
use smelt::sim::schedule::Slot;
use smelt::sim::viscosity::weiler2018::{B, DV, PRECONDITIONER, WALL_MEAN};
use smelt::sim::{boundary::akinci2012, state, Simulation};

/// A block in a box, against its floor and left wall, in random motion (components in
/// [-0.5, 0.5) m/s), with mu dt / (rho h^2) about 1: the GPU's explicit velocity change
/// b = v - A v (the operator; the walls' term at least 1e-3 of it) and preconditioner
/// blocks within 1e-5 of the CPU twin's largest, and for no-slip walls their particles'
/// mean fluid velocities within 1e-5,
/// and after one solve to 1e-5 of the velocity change the acceleration dv / dt within 1e-3 of
/// the largest, in 2D and 3D, with no-slip walls, walls at rest, slip walls, Morris 1997's
/// Laplacian, with mu(T) (two blocks at 320 K and 380 K on a table from 800 to 200 Pa s), and
/// in a domain periodic along x (the twin takes the nearest images), and with a lid on the
/// blocks that slides and turns (no-slip and at rest: the walls' term takes its velocities),
/// and with random support radii in [0.8 h, 2^(1/d) h] (volume contraction: the pair kernel of the
/// mean radius, each particle's rest density in the walls' term).
#[test]
fn weiler2018_matches_the_cpu_twin() {
    let Some(ctx) = common::gpu() else { return };
    for dim in [2u32, 3] {
        for case in [
            "no-slip",
            "at rest",
            "slip",
            "mu(T)",
            "Morris 1997",
            "periodic",
            "moving lid",
            "moving lid at rest",
            "mixed radii",
        ] {
            let walls = match case {
                "slip" => "slip",
                "at rest" | "moving lid at rest" => "at_rest",
                _ => "no_slip",
            };
            let moving = case.starts_with("moving");
            let depth = if dim == 3 { 0.04 } else { 0.1 };
            let heated = case == "mu(T)";
            let morris = case == "Morris 1997";
            let operator = if morris { "morris1997" } else { "weiler2018" };
            let temperature = |t: f64| {
                if heated {
                    format!("\ntemperature = {t:?}")
                } else {
                    String::new()
                }
            };
            let material = if heated {
                "density = 1000.0\nheat_capacity = 1000.0\nconductivity = 1.0\n\
                 viscosity = [[300.0, 800.0], [400.0, 200.0]]"
            } else {
                "density = 1000.0\nviscosity = 500.0"
            };
            let periodic = case == "periodic";
            // periodic along x: the two blocks fill the period, pairs across x = 0 and 0.1,
            // on a floor that spans it
            // the lid's path stays inside the domain for the time the scene asks
            let end = if moving { 0.01 } else { 1.0 };
            let mut c = if periodic {
                Case::new(dim, 0.005, end)
                    .domain(&[0.0, -0.05, -0.05], &[0.1, 0.25, 0.25])
                    .line("periodic = [\"x\"]")
            } else {
                Case::new(dim, 0.005, end).domain(&[-0.05; 3], &[0.25; 3])
            }
            .table("pressure", "initial_relaxation = 0")
            .table(
                "viscosity",
                &format!(
                    "method = \"weiler2018\"\ntolerance = 1e-5\nmax_iterations = 500\n\
                         walls = \"{walls}\"\noperator = \"{operator}\""
                ),
            )
            .table("materials.melt", material)
            .fluid_box(&[0.0; 3], &[0.05, 0.1, depth])
            .line(&format!("material = \"melt\"{}", temperature(320.0)))
            .fluid_box(&[0.05, 0.0, 0.0], &[0.1, 0.1, depth])
            .line(&format!("material = \"melt\"{}", temperature(380.0)));
            c = if periodic {
                c.boundary_plane(&[0.05, 0.0, depth / 2.0], &[0.0, 1.0, 0.0], &[0.1, depth])
            } else {
                c.boundary_box(&[0.0; 3], &[0.2; 3])
            };
            if moving {
                let v = c.point(&[0.4, 0.1, -0.2]);
                let w = if dim == 3 {
                    "[0.5, -1.0, 1.5]"
                } else {
                    "[1.5]"
                };
                c = c
                    .boundary_plane(
                        &[0.05, 0.106, depth / 2.0],
                        &[0.0, -1.0, 0.0],
                        &[0.1, depth],
                    )
                    .line(&format!(
                        "motion = {{ velocity = {v}, angular_velocity = {w} }}"
                    ));
            }
            if heated {
                c = c.table("heat", "");
            }
            let mixed = case == "mixed radii";
            if mixed {
                c = c.mixed_radii();
            }
            let file = c.file(&format!("weiler{dim}{walls}{}", case.len()));
            let mut setup = scene::load(&file, &[]).unwrap();
            let mut rng = Rng(11 + dim as u64);
            random_velocities(&mut setup.fluid_velocities, &mut rng, dim);
            let mut sim = Simulation::new(&ctx, &setup).unwrap();
            if mixed {
                random_radii(&ctx, &sim, &setup, &mut rng);
            }
            sim.prepare().unwrap();
            sim.evaluate(&[Slot::Factor, Slot::Forces]).unwrap();
            // the state the passes used, in slot order
            let pos: Vec<[f32; 4]> = sim.read_field(state::POS).unwrap();
            let x = vectors(&pos);
            let radii: Vec<f64> = match mixed {
                true => pos.iter().map(|p| p[3] as f64).collect(),
                false => Vec::new(),
            };
            if mixed {
                let (lo, hi) = radii
                    .iter()
                    .fold((f64::MAX, 0.0f64), |(a, b), &h| (a.min(h), b.max(h)));
                assert!(
                    lo < 0.95 * setup.h && hi > 1.15 * setup.h,
                    "{dim}D: radii {lo}..{hi}"
                );
            }
            let v = vectors(&sim.read_field(state::VEL).unwrap());
            let rho = scalars(&mut sim, state::RHO);
            let mu: Vec<f64> = scalars(&mut sim, smelt::sim::viscosity::NU)
                .iter()
                .map(|nu| nu * setup.rest_density)
                .collect();
            let (lo, hi) = mu
                .iter()
                .fold((f64::MAX, 0.0f64), |(a, b), &m| (a.min(m), b.max(m)));
            let expect = if case == "mu(T)" {
                (320.0, 680.0)
            } else {
                (500.0, 500.0)
            };
            assert!(
                (lo - expect.0).abs() < 1e-3 && (hi - expect.1).abs() < 1e-3,
                "{dim}D {case}: mu {lo}..{hi}"
            );
            let bpos: Vec<[f32; 4]> = sim.read_field(akinci2012::POS).unwrap();
            let walls: Vec<(DVec3, f64)> = if case == "slip" {
                Vec::new()
            } else {
                bpos.iter().map(|b| (d3(b), b[3] as f64)).collect()
            };
            let dt = sim.params.dt as f64;
            let kernel = Kernel::new(setup.h, dim);
            let resting = walls.is_empty() || case.ends_with("at rest");
            let means = if resting {
                Vec::new()
            } else {
                let xb: Vec<DVec3> = walls.iter().map(|w| w.0).collect();
                smelt::cpu::weiler2018::wall_means(
                    &xb,
                    (&x, &v, &radii),
                    &kernel,
                    dim,
                    setup.period(),
                )
            };
            if !means.is_empty() {
                let gpu = vectors(&sim.read_field(WALL_MEAN).unwrap());
                let (e, largest) = worst(&gpu, &means);
                assert!(
                    largest > 0.1 && e < 1e-5,
                    "{dim}D {case}: wall means {e:e} of {largest}"
                );
            }
            let wall_velocities = if moving {
                let bv = vectors(&sim.read_field(akinci2012::VEL).unwrap());
                assert!(bv.iter().any(|v| v.length() > 0.3), "{dim}D {case}");
                bv
            } else {
                Vec::new()
            };
            let op = Weiler2018 {
                x: &x,
                rho: &rho,
                mu: &mu,
                walls: &walls,
                wall_means: &means,
                wall_velocities: &wall_velocities,
                mass: setup.mass,
                rest_density: setup.rest_density,
                kernel,
                h: &radii,
                dim,
                dt,
                morris,
                period: setup.period(),
            };
            let b_cpu = op.rhs(&v);
            let b_gpu = vectors(&sim.read_field(B).unwrap());
            let (e_b, b_max) = worst(&b_gpu, &b_cpu);
            // the walls' term is seen at this tolerance: without it the no-slip b differs
            let slip = Weiler2018 {
                walls: &[],
                wall_means: &[],
                wall_velocities: &[],
                ..op
            };
            if mixed {
                // the radii are seen: the twin at the sampled h gives another b
                let uniform = Weiler2018 { h: &[], ..op };
                let e = worst(&b_gpu, &uniform.rhs(&v)).0;
                assert!(e > 1e-3, "{dim}D {case}: the radii are {e:e} of b");
            }
            if moving {
                // the lid's velocities are seen too: the same walls at rest give another b
                let resting = Weiler2018 {
                    wall_velocities: &[],
                    ..op
                };
                let e = worst(&b_gpu, &resting.rhs(&v)).0;
                assert!(e > 1e-3, "{dim}D {case}: the lid's motion is {e:e} of b");
            }
            let b_slip = slip.rhs(&v);
            let wall_term = worst(&b_gpu, &b_slip).0;
            let p_gpu: Vec<[f32; 12]> = sim.read_field(PRECONDITIONER).unwrap();
            let p_cpu = op.blocks();
            let entries = |m: &DMat3| m.to_cols_array();
            let p_max = p_cpu
                .iter()
                .flat_map(entries)
                .fold(0.0f64, |m, e| m.max(e.abs()));
            let e_p = p_gpu
                .iter()
                .zip(&p_cpu)
                .flat_map(|(g, c)| {
                    let c = entries(c);
                    (0..3).flat_map(move |col| {
                        (0..3).map(move |row| (g[4 * col + row] as f64 - c[3 * col + row]).abs())
                    })
                })
                .fold(0.0f64, f64::max)
                / p_max;
            let conv = Convergence {
                min_iterations: 1,
                max_iterations: 500,
                tolerance: 1e-5,
                dt_power: 0,
            };
            let mut dv = vec![DVec3::ZERO; x.len()];
            let cpu = op.solve(&v, &mut dv, &mut GpuDecides { last: 1 }, &conv);
            let a_cpu: Vec<DVec3> = dv.iter().map(|d| *d / dt).collect();
            let a_gpu = vectors(&sim.read_field(state::ACCEL).unwrap());
            let (e_a, a_max) = worst(&a_gpu, &a_cpu);
            let dv_gpu = vectors(&sim.read_field(DV).unwrap());
            let (e_dv, _) = worst(&dv_gpu, &dv);
            let stiffness = mu[0] * dt / (rho[0] * setup.h * setup.h);
            eprintln!(
                "{dim}D {case}: {} particles, mu dt / (rho h^2) = {stiffness:.2}; b {e_b:.1e} of \
                 {b_max:.3e} m/s, preconditioner {e_p:.1e}, acceleration {e_a:.1e} of {a_max:.3e} \
                 m/s^2 (dv {e_dv:.1e}), CPU {} iterations",
                x.len(),
                cpu.control.iterations
            );
            assert!(
                stiffness > 0.3,
                "{dim}D {case}: a weak system ({stiffness})"
            );
            assert!(cpu.control.iterations > 5, "{dim}D {case}: a trivial solve");
            assert!(e_b < 1e-5, "{dim}D {case}: b {e_b:e}");
            assert_eq!(
                wall_term > 1e-3,
                case != "slip",
                "{dim}D {case}: the walls' term is {wall_term:e} of b"
            );
            assert!(e_p < 1e-5, "{dim}D {case}: preconditioner {e_p:e}");
            assert!(
                e_a < 1e-3 && e_dv < 1e-3,
                "{dim}D {case}: acceleration {e_a:e}"
            );
        }
    }
}

/// Rigid rotation has no viscous stress (v_ij . x_ij = 0 for every pair), so the operator must
/// leave it alone: a disk (2D) and a sphere (3D) of radius 5 cm at mu = 100 Pa s without walls
/// or gravity, turning at 0.05 rad/s, keep their kinetic energy and angular momentum within
/// 0.1 % over 1 s.
#[test]
fn weiler2018_keeps_rigid_rotation() {
    let Some(ctx) = common::gpu() else { return };
    let omega = 0.05;
    for (dim, radius) in [(2u32, 0.0025), (3, 0.005)] {
        let zero = if dim == 2 {
            "[0.0, 0.0]"
        } else {
            "[0.0, 0.0, 0.0]"
        };
        let file = Case::new(dim, radius, 1.0)
            .line(&format!("gravity = {zero}"))
            .domain(&[-0.1; 3], &[0.1; 3])
            .table("pressure", "initial_relaxation = 0")
            .table("viscosity", "method = \"weiler2018\"")
            .table("materials.water", "density = 1000.0\nviscosity = 100.0")
            .entry(
                "fluid",
                &format!("shape = {{ type = \"sphere\", center = {zero}, radius = 0.05 }}"),
            )
            .file(&format!("rotation{dim}"));
        let mut setup = scene::load(&file, &[]).unwrap();
        for (v, x) in setup
            .fluid_velocities
            .iter_mut()
            .zip(&setup.fluid_positions)
        {
            *v = DVec3::new(-omega * x.y, omega * x.x, 0.0);
        }
        let mut sim = Simulation::new(&ctx, &setup).unwrap();
        sim.prepare().unwrap();
        let m = setup.mass;
        let moments = |sim: &mut Simulation| {
            let f = sim.read_frame(false).unwrap();
            let v = f.values("velocity");
            let mut ke = 0.0;
            let mut l = DVec3::ZERO;
            for (k, p) in f.pos.iter().enumerate() {
                let v = DVec3::new(v[3 * k] as f64, v[3 * k + 1] as f64, v[3 * k + 2] as f64);
                ke += 0.5 * m * v.length_squared();
                l += m * d3(p).cross(v);
            }
            (ke, l.z)
        };
        let (ke0, l0) = moments(&mut sim);
        let mut iterations = 0;
        let mut steps = 0;
        while sim.time < 1.0 {
            let r = sim.step().unwrap();
            iterations += r.column("viscosity_iterations").unwrap() as u64;
            steps += 1;
        }
        let (ke, l) = moments(&mut sim);
        let (dke, dl) = (ke / ke0 - 1.0, l / l0 - 1.0);
        eprintln!(
            "{dim}D: {} particles, {steps} steps to {:.3} s, {:.1} CG iterations per step: kinetic \
             energy {:+.2e}, angular momentum {:+.2e}",
            sim.n(),
            sim.time,
            iterations as f64 / steps as f64,
            dke,
            dl
        );
        assert!(dke.abs() < 1e-3, "{dim}D: kinetic energy {dke:+e}");
        assert!(dl.abs() < 1e-3, "{dim}D: angular momentum {dl:+e}");
    }
}

/// A viscous block (mu = 50 Pa s, 10 x 10 particles of R = 10 mm) slumping on the floor of a
/// tank under gravity: its front (the outermost particle's x) after 0.25 s with the implicit
/// solve at dt = 4, 1 and 0.4 ms approaches the explicit form's at 0.4 ms (nu dt / h^2 =
/// 0.0125) as dt shrinks, within 1.5 % of the block's width at each, while the explicit form at
/// 1 ms (nu dt / h^2 = 0.031) is already farther off than the implicit solve at 4 ms.
#[test]
fn weiler2018_agrees_with_the_explicit_form_as_dt_shrinks() {
    let Some(ctx) = common::gpu() else { return };
    let front = |form: &str, dt: f64| -> f64 {
        let file = Case::new(2, 0.01, 0.25)
            .domain(&[-0.05, -0.05], &[0.65, 0.35])
            .table(
                "viscosity",
                &format!("method = \"weiler2018\"\nform = \"{form}\"\ntolerance = 1e-4"),
            )
            .table("materials.water", "density = 1000.0\nviscosity = 50.0")
            .table(
                "time",
                &format!("dt_max = {dt:?}\ndt_initial = {dt:?}\ncontrol = false"),
            )
            .fluid_box(&[0.0, 0.0], &[0.2, 0.2])
            .boundary_box(&[0.0, 0.0], &[0.6, 0.3])
            .file(&format!("slump{form}{}", (dt * 1e5) as u32));
        let setup = scene::load(&file, &[]).unwrap();
        let mut sim = Simulation::new(&ctx, &setup).unwrap();
        sim.prepare().unwrap();
        while sim.time < 0.25 - 1e-9 {
            sim.step().unwrap();
        }
        let f = sim.read_frame(false).unwrap();
        f.pos.iter().map(|p| p[0] as f64).fold(0.0, f64::max)
    };
    let reference = front("explicit", 4e-4);
    let off = |x: f64| (x - reference).abs() / 0.2;
    let errors: Vec<f64> = [4e-3, 1e-3, 4e-4]
        .iter()
        .map(|&dt| off(front("implicit", dt)))
        .collect();
    let explicit = off(front("explicit", 1e-3));
    eprintln!(
        "front of the explicit form at 0.4 ms: {reference:.4} m (from 0.2 m); the implicit \
         solve's distance from it at 4, 1, 0.4 ms: {:.2e}, {:.2e}, {:.2e} of the width; the \
         explicit form's at 1 ms: {explicit:.2e}",
        errors[0], errors[1], errors[2]
    );
    assert!(reference > 0.25, "the block did not slump ({reference} m)");
    assert!(errors.iter().all(|&e| e < 0.015), "{errors:?}");
    assert!(errors[0] > errors[1] && errors[1] > errors[2], "{errors:?}");
    assert!(
        explicit > 2.0 * errors[0],
        "the explicit form at 1 ms ({explicit:e}) against the implicit at 4 ms"
    );
}
