//! Implicit surface tension (Jeske et al. 2023, src/sim/surface_tension/jeske2023.rs): its
//! passes and one solve against the CPU twin (src/cpu/jeske2023.rs), and the calibration of
//! its coefficient against Young-Laplace.

mod common;

use common::case::Case;
use common::{random_velocities, scalars, vectors, worst, Rng};
use glam::DVec3;
use smelt::cpu::jeske2023::{Jeske2023, Wall};
use smelt::cpu::kernel::Kernel;
use smelt::scene;
use smelt::sim::linear::{Convergence, GpuDecides};
use smelt::sim::schedule::Slot;
use smelt::sim::surface_tension::jeske2023::{Jeske2023Stage, B, DIAGONAL, DV, RATE, SCALE};
use smelt::sim::viscosity::weiler2018 as weiler;
use smelt::sim::{boundary::akinci2012, state, Simulation};

/// A jittered block of water in random motion (components in [-0.5, 0.5) m/s) at 10 N/m, in
/// 2D and 3D without walls, in 2D in a domain periodic along x (pairs across the face), and
/// on a floor with adhesion 20 N/m (2D, 3D; in 2D also a floor that slides and turns; in 2D
/// and 3D also with random support radii between 0.8 h and 2^(1/d) h, volume contraction's), with
/// frozen and with linearised weights: the GPU's density rate (linearised) within 1e-5 of the
/// CPU twin's largest, b and the diagonal within 1e-5 (the other form's b differs), and after
/// one solve to 1e-5 of the velocity change the acceleration within 1e-3. Without the
/// capillary step bound, so that the system is stiff.
#[test]
fn jeske2023_matches_the_cpu_twin() {
    let Some(ctx) = common::gpu() else { return };
    for (dim, periodic, floor, linearised, mixed) in [
        (2u32, false, "", false, false),
        (3, false, "", true, false),
        (2, true, "", false, false),
        (2, false, "adhesion = 20.0", true, false),
        (3, false, "adhesion = 20.0", false, false),
        (
            2,
            false,
            "adhesion = 20.0\nmotion = { velocity = [0.3, 0.1], angular_velocity = [2.0] }",
            true,
            false,
        ),
        (2, false, "adhesion = 20.0", true, true),
        (3, false, "adhesion = 20.0", false, true),
    ] {
        let form = if linearised { "linearised" } else { "frozen" };
        // a short end: the sliding floor's path stays in the domain
        let mut c = Case::new(dim, 0.001, 0.01);
        let still = c.point(&[0.0; 3]);
        c = c.line(&format!("gravity = {still}"));
        c = if periodic {
            c.domain(&[0.0, -0.01, -0.01], &[0.02, 0.03, 0.03])
                .line("periodic = [\"x\"]")
        } else {
            c.domain(&[-0.01; 3], &[0.03; 3])
        };
        let top = if dim == 3 { 0.008 } else { 0.012 };
        let width = if periodic { 0.02 } else { top };
        if !floor.is_empty() {
            let (w, z) = (width / 2.0, top / 2.0);
            c = c
                .boundary_plane(&[w, 0.0, z], &[0.0, 1.0, 0.0], &[width, top])
                .line(floor);
        }
        if mixed {
            c = c.mixed_radii();
        }
        let file = c
            .table("pressure", "initial_relaxation = 0")
            .table(
                "surface_tension",
                &format!(
                    "method = \"jeske2023\"\ntolerance = 1e-5\nmax_iterations = 500\n\
                     weights = \"{form}\"\ncapillary_factor = 0"
                ),
            )
            .table(
                "materials.water",
                "density = 1000.0\nsurface_tension = 10.0",
            )
            .fluid_box(&[0.0; 3], &[width, top, top])
            .line("material = \"water\"")
            .file(&format!("jeske{dim}{periodic}{}{mixed}", floor.len()));
        let mut setup = scene::load(&file, &[]).unwrap();
        let mut rng = Rng(5 + dim as u64);
        common::jitter(&mut setup.fluid_positions, &mut rng, dim, 4e-4);
        random_velocities(&mut setup.fluid_velocities, &mut rng, dim);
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
        assert!(
            sim.stage::<Jeske2023Stage>().is_some(),
            "{dim}D: no surface tension stage"
        );
        let kernel = Kernel::new(setup.h, dim);
        let coefficient = common::jeske_sigma(&setup, 10.0);
        let walls: Vec<Wall> = if floor.is_empty() {
            Vec::new()
        } else {
            let volumes: Vec<[f32; 4]> = sim.read_field(akinci2012::POS).unwrap();
            let bpos = vectors(&volumes);
            let moving = floor.contains("motion");
            let bvel = if moving {
                vectors(&sim.read_field(akinci2012::VEL).unwrap())
            } else {
                vec![DVec3::ZERO; bpos.len()]
            };
            let sigma_b = 20.0 * coefficient / 10.0;
            bpos.iter()
                .zip(&volumes)
                .zip(&bvel)
                .map(|((x, p), v)| Wall {
                    x: *x,
                    volume: p[3] as f64,
                    sigma: sigma_b,
                    v: *v,
                })
                .collect()
        };
        let st = Jeske2023 {
            x: &x,
            v: &v,
            rho: &rho,
            mass: setup.mass,
            kernel,
            radius: setup.radius,
            h: &radii,
            dim,
            sigma: coefficient,
            scale: &[],
            linearised,
            walls: &walls,
            rest_density: setup.rest_density,
            dt: sim.params.dt as f64,
            period: setup.period(),
        };
        let rate_cpu = st.density_rate();
        let rate_gpu = scalars(&mut sim, RATE);
        let scale = rate_cpu.iter().fold(0.0f64, |m, r| m.max(r.abs()));
        let e_rate = rate_gpu
            .iter()
            .zip(&rate_cpu)
            .fold(0.0f64, |m, (g, c)| m.max((g - c).abs()))
            / scale;
        let weights = st.all_weights();
        let adhering = weights.walls.iter().filter(|w| !w.is_empty()).count();
        assert_eq!(
            adhering > 0,
            !floor.is_empty(),
            "{dim}D {floor}: {adhering} on the floor"
        );
        let b_gpu = vectors(&sim.read_field(B).unwrap());
        let (e_b, b_max) = worst(&b_gpu, &st.rhs(&weights));
        // the form of the weights is seen: the other gives another b
        let other = Jeske2023 {
            linearised: !linearised,
            ..st
        };
        let e_other = worst(&b_gpu, &other.rhs(&other.all_weights())).0;
        assert!(
            e_other > 1e-3,
            "{dim}D {form}: the other form is {e_other:e} off"
        );
        // the adhesion is seen at this tolerance: the twin without walls gives another b
        let alone = Jeske2023 { walls: &[], ..st };
        let e_alone = worst(&b_gpu, &alone.rhs(&alone.all_weights())).0;
        assert_eq!(
            e_alone > 1e-3,
            !floor.is_empty(),
            "{dim}D {floor}: walls' part {e_alone:e}"
        );
        // the radii are seen: the twin at one h gives another b
        if mixed {
            let one = Jeske2023 { h: &[], ..st };
            let e_one = worst(&b_gpu, &one.rhs(&one.all_weights())).0;
            assert!(e_one > 1e-3, "{dim}D: radii unseen ({e_one:e})");
        }
        let diagonal_cpu = st.diagonal(&weights);
        let e_d = scalars(&mut sim, DIAGONAL)
            .iter()
            .zip(&diagonal_cpu)
            .fold(0.0f64, |m, (g, c)| m.max((g - c).abs() / c));
        let conv = Convergence {
            min_iterations: 1,
            max_iterations: 500,
            tolerance: 1e-5,
            dt_power: 0,
        };
        let mut dv = vec![DVec3::ZERO; x.len()];
        let cpu = st.solve(&mut dv, &mut GpuDecides { last: 1 }, &conv);
        let dt = st.dt;
        let a_cpu: Vec<DVec3> = dv.iter().map(|d| *d / dt).collect();
        let (e_a, a_max) = worst(&vectors(&sim.read_field(state::ACCEL).unwrap()), &a_cpu);
        let (e_dv, _) = worst(&vectors(&sim.read_field(DV).unwrap()), &dv);
        let stiffness = diagonal_cpu.iter().fold(0.0f64, |m, d| m.max(*d)) - 1.0;
        eprintln!(
            "{dim}D periodic {periodic} {floor} mixed radii {mixed}: {} particles, largest dt^2 sigma sum w = \
             {stiffness:.2}, {form}; rate {e_rate:.1e}, b {e_b:.1e} of {b_max:.3e} m/s, diagonal \
             {e_d:.1e}, acceleration {e_a:.1e} of {a_max:.3e} m/s^2 (dv {e_dv:.1e}), CPU {} \
             iterations",
            x.len(),
            cpu.control.iterations
        );
        assert!(stiffness > 0.1, "{dim}D: a weak system ({stiffness})");
        assert!(cpu.control.iterations > 3, "{dim}D: a trivial solve");
        // the density rate only enters linearised weights (its pass runs only for them)
        assert!(
            !linearised || e_rate < 1e-5,
            "{dim}D: density rate {e_rate:e}"
        );
        assert!(e_b < 1e-5, "{dim}D: b {e_b:e}");
        assert!(e_d < 1e-5, "{dim}D: diagonal {e_d:e}");
        assert!(e_a < 1e-3 && e_dv < 1e-3, "{dim}D: acceleration {e_a:e}");
    }
}

/// gamma(T): two blocks side by side at 320 K and 380 K, gamma = 12 N/m at 300 K falling to
/// 6 at 400 K, in random motion, 2D and 3D: the GPU's s_i = gamma(T_i) / gamma_ref within 1e-5
/// of the table's 0.9 and 0.6, b and the diagonal within 1e-5 of the CPU twin's with
/// (s_i + s_j) / 2 per pair (the twin with one gamma gives another b), and after one solve the
/// acceleration within 1e-3.
#[test]
fn gamma_of_temperature_matches_the_cpu_twin() {
    let Some(ctx) = common::gpu() else { return };
    for dim in [2u32, 3] {
        let mut c = Case::new(dim, 0.001, 0.01);
        let still = c.point(&[0.0; 3]);
        c = c.line(&format!("gravity = {still}"));
        let top = if dim == 3 { 0.008 } else { 0.012 };
        let file = c
            .domain(&[-0.01; 3], &[0.03; 3])
            .table("pressure", "initial_relaxation = 0")
            .table("surface_tension", "method = \"jeske2023\"")
            .gamma_blocks(top)
            .file(&format!("jeske-gamma{dim}"));
        let mut setup = scene::load(&file, &[]).unwrap();
        let mut rng = Rng(23 + dim as u64);
        common::jitter(&mut setup.fluid_positions, &mut rng, dim, 4e-4);
        random_velocities(&mut setup.fluid_velocities, &mut rng, dim);
        let mut sim = Simulation::new(&ctx, &setup).unwrap();
        sim.prepare().unwrap();
        sim.evaluate(&[Slot::Factor, Slot::Forces]).unwrap();
        let x = vectors(&sim.read_field(state::POS).unwrap());
        let v = vectors(&sim.read_field(state::VEL).unwrap());
        let rho = scalars(&mut sim, state::RHO);
        // the cooler block's particles lie left of the middle
        let scale: Vec<f64> = x
            .iter()
            .map(|p| if p.x < top / 2.0 { 0.9 } else { 0.6 })
            .collect();
        let e_s = scalars(&mut sim, SCALE)
            .iter()
            .zip(&scale)
            .fold(0.0f64, |m, (g, c)| m.max((g - c).abs()));
        let kernel = Kernel::new(setup.h, dim);
        let st = Jeske2023 {
            x: &x,
            v: &v,
            rho: &rho,
            mass: setup.mass,
            kernel,
            radius: setup.radius,
            h: &[],
            dim,
            sigma: common::jeske_sigma(&setup, 12.0),
            scale: &scale,
            linearised: false,
            walls: &[],
            rest_density: setup.rest_density,
            dt: sim.params.dt as f64,
            period: setup.period(),
        };
        let weights = st.all_weights();
        let b_gpu = vectors(&sim.read_field(B).unwrap());
        let (e_b, b_max) = worst(&b_gpu, &st.rhs(&weights));
        let one = Jeske2023 { scale: &[], ..st };
        let e_one = worst(&b_gpu, &one.rhs(&one.all_weights())).0;
        let e_d = scalars(&mut sim, DIAGONAL)
            .iter()
            .zip(st.diagonal(&weights))
            .fold(0.0f64, |m, (g, c)| m.max((g - c).abs() / c));
        let conv = Convergence {
            min_iterations: 1,
            max_iterations: 1000,
            tolerance: 1e-5,
            dt_power: 0,
        };
        let mut dv = vec![DVec3::ZERO; x.len()];
        st.solve(&mut dv, &mut GpuDecides { last: 1 }, &conv);
        let a_cpu: Vec<DVec3> = dv.iter().map(|d| *d / st.dt).collect();
        let (e_a, a_max) = worst(&vectors(&sim.read_field(state::ACCEL).unwrap()), &a_cpu);
        eprintln!(
            "{dim}D gamma(T): {} particles; scale {e_s:.1e}, b {e_b:.1e} of {b_max:.3e} m/s \
             (one gamma: {e_one:.2}), diagonal {e_d:.1e}, acceleration {e_a:.1e} of {a_max:.3e} \
             m/s^2",
            x.len()
        );
        assert!(e_s < 1e-5, "{dim}D: scale {e_s:e}");
        assert!(
            e_b < 1e-5 && e_d < 1e-5,
            "{dim}D: b {e_b:e}, diagonal {e_d:e}"
        );
        assert!(e_one > 0.05, "{dim}D: gamma(T) unseen ({e_one})");
        assert!(e_a < 1e-3, "{dim}D: acceleration {e_a:e}");
    }
}

/// With the implicit viscosity the two are one system: a jittered block of a viscous liquid
/// (mu = 2 Pa s, gamma = 10 N/m) in random motion on a no-slip floor with adhesion 20 N/m,
/// 2D and 3D. The GPU's joint b (the viscosity's stage's) within 1e-5 of the CPU twin's
/// b_visc + b_coh, and after one joint solve to 1e-5 of the velocity change the acceleration
/// within 1e-3; each part alone gives another dv, so both are in the solve.
#[test]
fn the_joint_solve_with_the_viscosity_matches_the_cpu_twin() {
    let Some(ctx) = common::gpu() else { return };
    for dim in [2u32, 3] {
        let mut c = Case::new(dim, 0.001, 0.01);
        let still = c.point(&[0.0; 3]);
        c = c.line(&format!("gravity = {still}"));
        c = c.domain(&[-0.01; 3], &[0.03; 3]);
        let top = if dim == 3 { 0.008 } else { 0.012 };
        let file = c
            .boundary_plane(&[top / 2.0, 0.0, top / 2.0], &[0.0, 1.0, 0.0], &[top, top])
            .line("adhesion = 20.0")
            .table("pressure", "initial_relaxation = 0")
            .table("surface_tension", "method = \"jeske2023\"")
            .table(
                "viscosity",
                "method = \"weiler2018\"\ntolerance = 1e-5\nmax_iterations = 500",
            )
            .table(
                "materials.water",
                "density = 1000.0\nviscosity = 2.0\nsurface_tension = 10.0",
            )
            .fluid_box(&[0.0; 3], &[top, top, top])
            .line("material = \"water\"")
            .file(&format!("jeske-joint{dim}"));
        let mut setup = scene::load(&file, &[]).unwrap();
        let mut rng = Rng(17 + dim as u64);
        common::jitter(&mut setup.fluid_positions, &mut rng, dim, 4e-4);
        random_velocities(&mut setup.fluid_velocities, &mut rng, dim);
        let mut sim = Simulation::new(&ctx, &setup).unwrap();
        sim.prepare().unwrap();
        sim.evaluate(&[Slot::Factor, Slot::Forces]).unwrap();
        let x = vectors(&sim.read_field(state::POS).unwrap());
        let v = vectors(&sim.read_field(state::VEL).unwrap());
        let rho = scalars(&mut sim, state::RHO);
        let kernel = Kernel::new(setup.h, dim);
        let coefficient = common::jeske_sigma(&setup, 10.0);
        let volumes: Vec<[f32; 4]> = sim.read_field(akinci2012::POS).unwrap();
        let bpos = vectors(&volumes);
        let walls: Vec<Wall> = bpos
            .iter()
            .zip(&volumes)
            .map(|(x, p)| Wall {
                x: *x,
                volume: p[3] as f64,
                sigma: 20.0 * coefficient / 10.0,
                v: DVec3::ZERO,
            })
            .collect();
        let st = Jeske2023 {
            x: &x,
            v: &v,
            rho: &rho,
            mass: setup.mass,
            kernel,
            radius: setup.radius,
            h: &[],
            dim,
            sigma: coefficient,
            scale: &[],
            linearised: false,
            walls: &walls,
            rest_density: setup.rest_density,
            dt: sim.params.dt as f64,
            period: setup.period(),
        };
        let mu = vec![2.0; x.len()];
        let viscous_walls: Vec<(DVec3, f64)> = bpos
            .iter()
            .zip(&volumes)
            .map(|(x, p)| (*x, p[3] as f64))
            .collect();
        let means =
            smelt::cpu::weiler2018::wall_means(&bpos, (&x, &v, &[]), &kernel, dim, setup.period());
        let viscosity = smelt::cpu::weiler2018::Weiler2018 {
            x: &x,
            rho: &rho,
            mu: &mu,
            walls: &viscous_walls,
            wall_means: &means,
            wall_velocities: &[],
            mass: setup.mass,
            rest_density: setup.rest_density,
            kernel,
            h: &[],
            dim,
            dt: st.dt,
            morris: false,
            period: setup.period(),
        };
        let b_cpu: Vec<DVec3> = viscosity
            .rhs(&v)
            .iter()
            .zip(st.rhs(&st.all_weights()))
            .map(|(a, b)| *a + b)
            .collect();
        let (e_b, b_max) = worst(&vectors(&sim.read_field(weiler::B).unwrap()), &b_cpu);
        let conv = Convergence {
            min_iterations: 1,
            max_iterations: 500,
            tolerance: 1e-5,
            dt_power: 0,
        };
        let mut dv = vec![DVec3::ZERO; x.len()];
        let cpu = st.solve_with(&viscosity, &mut dv, &mut GpuDecides { last: 1 }, &conv);
        let a_cpu: Vec<DVec3> = dv.iter().map(|d| *d / st.dt).collect();
        let (e_a, a_max) = worst(&vectors(&sim.read_field(state::ACCEL).unwrap()), &a_cpu);
        // each part alone
        let mut alone = vec![DVec3::ZERO; x.len()];
        st.solve(&mut alone, &mut GpuDecides { last: 1 }, &conv);
        let e_cohesion = worst(&dv, &alone).0;
        let mut alone = vec![DVec3::ZERO; x.len()];
        viscosity.solve(&v, &mut alone, &mut GpuDecides { last: 1 }, &conv);
        let e_viscosity = worst(&dv, &alone).0;
        eprintln!(
            "{dim}D joint: {} particles; b {e_b:.1e} of {b_max:.3e} m/s, acceleration {e_a:.1e} \
             of {a_max:.3e} m/s^2, CPU {} iterations; alone the cohesion's dv is {e_cohesion:.2} \
             off, the viscosity's {e_viscosity:.2}",
            x.len(),
            cpu.control.iterations
        );
        assert!(cpu.control.iterations > 3, "{dim}D: a trivial solve");
        assert!(e_b < 1e-5, "{dim}D: b {e_b:e}");
        assert!(e_a < 1e-3, "{dim}D: acceleration {e_a:e}");
        assert!(
            e_cohesion > 0.05 && e_viscosity > 0.05,
            "{dim}D: one part is lost ({e_cohesion}, {e_viscosity})"
        );
        assert!(
            sim.stage::<Jeske2023Stage>().is_some(),
            "{dim}D: no surface tension stage"
        );
    }
}

/// The mean pressure (Pa) of the particles deeper than `depth` (m) inside the fluid, over the
/// frames after `from` (s): for a disc of radius `radius` around its centroid, or for a slab
/// (radius None) its middle across y.
fn bulk_pressure(out: &std::path::Path, from: f64, radius: Option<f64>, depth: f64) -> f64 {
    let frames = smelt::bench::accuracy::timed_frames(out, &["pressure"]).unwrap();
    let (mut sum, mut count) = (0.0, 0usize);
    for (_, frame) in frames.iter().filter(|(t, _)| *t >= from) {
        let n = frame.pos.len() as f64;
        let centre = frame.pos.iter().fold(DVec3::ZERO, |c, p| c + common::d3(p)) / n;
        let half = frame
            .pos
            .iter()
            .map(|p| (p[1] as f64 - centre.y).abs())
            .fold(0.0, f64::max);
        for (p, value) in frame.pos.iter().zip(frame.values("pressure")) {
            let d = common::d3(p) - centre;
            let inside = match radius {
                Some(r) => d.truncate().length() < r - depth,
                None => d.y.abs() < half - depth,
            };
            if inside {
                sum += *value as f64;
                count += 1;
            }
        }
    }
    assert!(count > 50, "{}: {count} samples", out.display());
    sum / count as f64
}

/// The Young-Laplace scene's fluid as a flat slab, 4 mm deep, periodic along x.
fn slab() -> Vec<String> {
    [
        "domain.min=[0.0, -0.006]",
        "domain.max=[0.004, 0.006]",
        "domain.periodic=[\"x\"]",
        "fluid.0.shape={type=\"box\", min=[0.0, -0.002], max=[0.004, 0.002]}",
    ]
    .map(String::from)
    .to_vec()
}

/// Young-Laplace in 2D (scenes/validation/young_laplace_2d.toml): a water-like disc
/// (gamma = 0.0728 N/m, mu = 0.2 Pa s, R = 0.1 mm) at rest without gravity has a bulk pressure
/// above a flat periodic slab's by gamma / r_d. The slab gives the cohesion's own bulk
/// compression (about 1950 Pa); the difference at r_d = 1.5 mm and 2.5 mm gives the
/// effective gamma. Measured (frozen weights, at rest) 0.081 and 0.122 N/m, 112 % and 167 %
/// of the material's: both discs lie about 50 Pa above the slab, not gamma / r_d apart, so
/// the continuum calibration holds within a factor of two, not the 5 % a validation needs
/// (docs/design.md). Asserted within a factor of three, against a calibration gone wrong by
/// a constant.
#[test]
fn young_laplace_gives_the_surface_tension_within_a_factor_of_three() {
    let Some(ctx) = common::gpu() else { return };
    let file = common::repo_file("scenes/validation/young_laplace_2d.toml");
    let (from, depth) = (0.1, 1.5 * 4.0 * 1e-4);
    let setup = scene::load(&file, &slab()).unwrap();
    let (out, _) = common::run_to_end(&ctx, &setup, "young-laplace-slab");
    // beyond the cohesion's reach (h = 0.4 mm) from the surface
    let p0 = bulk_pressure(&out, from, None, depth);
    let mut measured = Vec::new();
    for r in [0.0015, 0.0025] {
        let disc = [format!(
            "fluid.0.shape={{type=\"sphere\", center=[0.0, 0.0], radius={r}}}"
        )];
        let setup = scene::load(&file, &disc).unwrap();
        let (out, _) = common::run_to_end(&ctx, &setup, &format!("young-laplace-{r}"));
        let p = bulk_pressure(&out, from, Some(r), depth);
        let gamma = (p - p0) * r;
        eprintln!(
            "Young-Laplace: r = {r} m: bulk {p:.1} Pa, slab {p0:.1} Pa, gamma {gamma:.4} N/m"
        );
        measured.push(gamma);
    }
    for gamma in measured {
        assert!(
            (1.0 / 3.0..3.0).contains(&(gamma / 0.0728)),
            "effective surface tension {gamma} N/m for 0.0728"
        );
    }
}

/// With the geometric support radius the coefficient follows the pair's radius
/// (cpu::jeske2023, (h / h_ij)^(3 - d)), so that the surface tension stays the material's at
/// any radius. The cohesion's bulk compression of a flat periodic slab (2D, the Young-Laplace
/// scene's fluid) goes as gamma / h: with the rest density halved over the first 0.05 s
/// (h_i = sqrt(2) h) it is the sampled slab's over sqrt(2), within 5 %. The coefficient of
/// the sampled h at every pair would keep it where it was.
#[test]
fn the_cohesion_keeps_its_surface_tension_at_a_larger_support_radius() {
    let Some(ctx) = common::gpu() else { return };
    let file = common::repo_file("scenes/validation/young_laplace_2d.toml");
    // settled after 0.06 s (the rest density's ramp ends at 0.05 s)
    let (from, depth) = (0.06, 1.5 * 4.0 * 1e-4);
    let mut slab = slab();
    slab.push("end_time=0.1".into());
    let setup = scene::load(&file, &slab).unwrap();
    let (out, _) = common::run_to_end(&ctx, &setup, "cohesion-slab");
    let p0 = bulk_pressure(&out, from, None, depth);
    let mut expanded = slab;
    expanded.push(
        "volume_contraction={method=\"geometric\", \
         rest_density_scale=[[0.0, 1.0], [0.05, 0.5], [1.0, 0.5]]}"
            .into(),
    );
    let setup = scene::load(&file, &expanded).unwrap();
    let (out, _) = common::run_to_end(&ctx, &setup, "cohesion-slab-expanded");
    let scale = 2f64.sqrt();
    let p = bulk_pressure(&out, from, None, depth * scale);
    let want = p0 / scale;
    eprintln!(
        "cohesion's bulk pressure: sampled {p0:.1} Pa, at half the rest density {p:.1} Pa \
         (p0 / sqrt(2) = {want:.1} Pa)"
    );
    assert!(
        (p / want - 1.0).abs() < 0.05,
        "bulk pressure {p} Pa at h_i = sqrt(2) h, want {want} Pa"
    );
}
