//! The step's passes against their CPU twins (src/cpu/), each run as the step runs it: both
//! DFSPH solves on the solver driver (source, pressure acceleration, Jacobi update, the
//! mean-residual check, the closing velocity update), advection with the step's statistics,
//! the freezing hold, and the heat sources with the temperature pass. Inputs are read back
//! from the GPU (slot order) so that each comparison covers one stage.

mod common;

use common::case::Case;
use common::{d3, Rng};
use glam::DVec3;
use smelt::cpu::{self, dfsph::SolverStep, kernel::Kernel};
use smelt::scene;
use smelt::sim::linear::{Convergence, GpuDecides};
use smelt::sim::pressure::dfsph::{self, DfsphStage, Solver};
use smelt::sim::schedule::Slot;
use smelt::sim::thermal::{self, enthalpy};
use smelt::sim::{boundary::akinci2012, state, Simulation};

/// Largest |a - b| over the largest |b|.
fn relative(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-30);
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

fn relative3(a: &[DVec3], b: &[DVec3]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.length())).max(1e-30);
    a.iter()
        .zip(b)
        .map(|(x, y)| (*x - *y).length())
        .fold(0.0, f64::max)
        / scale
}

/// What a DFSPH solve starts from, in slot order.
struct State {
    x: Vec<DVec3>,
    /// The support radii (pos.w; read with volume contraction).
    h: Vec<f64>,
    v: Vec<DVec3>,
    rho: Vec<f64>,
    alpha_source: Vec<(f64, f64)>,
    gb: Vec<DVec3>,
}

impl State {
    fn read(sim: &mut Simulation) -> State {
        let x: Vec<[f32; 4]> = sim.read_field(state::POS).unwrap();
        let v: Vec<[f32; 4]> = sim.read_field(state::VEL).unwrap();
        let rho: Vec<f32> = sim.read_field(state::RHO).unwrap();
        let a_s: Vec<[f32; 2]> = sim.read_field(dfsph::ALPHA_SOURCE).unwrap();
        let gb: Vec<[f32; 4]> = sim.read_field(dfsph::BOUNDARY_GRAD).unwrap();
        State {
            x: x.iter().map(|p| d3(p)).collect(),
            h: x.iter().map(|p| p[3] as f64).collect(),
            v: v.iter().map(|p| d3(p)).collect(),
            rho: rho.iter().map(|&r| r as f64).collect(),
            alpha_source: a_s.iter().map(|a| (a[0] as f64, a[1] as f64)).collect(),
            gb: gb.iter().map(|g| d3(g)).collect(),
        }
    }
}

/// Both DFSPH solves of one step, on a block compressed to 0.98 of its spacing with random
/// velocities, against the CPU twins of their passes iterated by the CPU twin of the driver
/// with the same stopping rule: the same iteration count, kappa and velocities within 1e-4;
/// also with volume contraction, each particle's support radius random in [0.8 h, 2^(1/d) h].
#[test]
fn dfsph_solves_match_the_cpu_twins_of_their_passes() {
    let Some(ctx) = common::gpu() else { return };
    for (dim, mixed) in [(2u32, false), (3, false), (2, true), (3, true)] {
        let top = if dim == 3 { 0.3 } else { 0.5 };
        let mut case = Case::new(dim, 0.025, 0.0)
            .domain(&[-0.2; 3], &[0.8; 3])
            .table("pressure", "initial_relaxation = 0")
            .fluid_box(&[0.0; 3], &[top; 3])
            .boundary_box(&[0.0; 3], &[0.6; 3]);
        if mixed {
            case = case.table(
                "volume_contraction",
                "method = \"geometric\"\nrest_density_scale = [[0.0, 1.0], [1.0, 0.5]]",
            );
        }
        let file = case.file(&format!("solves{dim}{mixed}"));
        // tight tolerances: solves of many iterations; room for the grown radii's neighbours
        let tight = [
            "pressure.density_error_percent=0.001".to_string(),
            "pressure.divergence_error_percent=0.001".to_string(),
            "neighbours.capacity=160".to_string(),
        ];
        let mut setup = scene::load(&file, &tight).unwrap();
        let mut rng = Rng(11 + dim as u64);
        for (x, v) in setup
            .fluid_positions
            .iter_mut()
            .zip(setup.fluid_velocities.iter_mut())
        {
            *x = DVec3::splat(0.02) + 0.98 * (*x - DVec3::splat(0.02));
            *v = DVec3::new(
                rng.next() - 0.5,
                rng.next() - 0.5,
                if dim == 3 { rng.next() - 0.5 } else { 0.0 },
            ) * 0.2;
        }
        let mut sim = Simulation::new(&ctx, &setup).unwrap();
        if mixed {
            common::random_radii(&ctx, &sim, &setup, &mut rng);
        }
        sim.prepare().unwrap();
        let bpos: Vec<[f32; 4]> = sim.read_field(akinci2012::POS).unwrap();
        let bx: Vec<DVec3> = bpos.iter().map(|p| d3(p)).collect();
        let bvol: Vec<f64> = bpos.iter().map(|p| p[3] as f64).collect();
        let kernel = Kernel::new(setup.h, dim);
        let p = &setup.scene.pressure;
        let dt = sim.dt as f32 as f64;
        for which in [Solver::Divergence, Solver::Density] {
            // the state the solve starts from: the factor pass's, the velocities v*
            sim.evaluate(&[Slot::Factor]).unwrap();
            let State {
                x,
                h,
                v,
                rho,
                alpha_source,
                gb,
            } = State::read(&mut sim);
            let h = if mixed { h } else { Vec::new() };
            let kappa_field = match which {
                Solver::Divergence => dfsph::KAPPA_V,
                Solver::Density => dfsph::KAPPA,
            };
            let start: Vec<f32> = sim.read_field(kappa_field).unwrap();
            let particles = cpu::dfsph::Particles {
                x: &x,
                v: &v,
                bx: &bx,
                bvol: &bvol,
                bv: &[],
                mass: setup.mass,
                rho0: setup.rest_density,
                h: &h,
                rate: &[],
                dim: setup.dim,
            };
            let (step, conv) = match which {
                Solver::Divergence => (
                    SolverStep {
                        solver: which,
                        dt,
                        neighbour_threshold: if dim == 3 { 20 } else { 7 },
                        warm_start: 0.5,
                        warm_start_cap: 0.5,
                    },
                    Convergence {
                        min_iterations: 1,
                        max_iterations: p.divergence_max_iterations,
                        tolerance: (p.divergence_error_percent / 100.0) as f32,
                        dt_power: 1,
                    },
                ),
                Solver::Density => (
                    SolverStep {
                        solver: which,
                        dt,
                        neighbour_threshold: 0,
                        warm_start: p.warm_start,
                        warm_start_cap: 2.5e-4,
                    },
                    Convergence {
                        min_iterations: p.min_iterations,
                        max_iterations: p.max_iterations,
                        tolerance: (p.density_error_percent / 100.0) as f32,
                        dt_power: 0,
                    },
                ),
            };
            // the solver's start: the factor pass's (divergence) or the source pass's
            let (mut alpha_source, mut kappa) = (
                alpha_source,
                start.iter().map(|&k| k as f64).collect::<Vec<f64>>(),
            );
            if which == Solver::Density {
                let s = cpu::dfsph::dfsph_source(&particles, &step, &gb, &rho, &kappa, &kernel);
                for (a, s) in alpha_source.iter_mut().zip(&s.source) {
                    a.1 = *s;
                }
                kappa = s.kappa;
            }
            let slot = match which {
                Solver::Divergence => Slot::DivergenceSolve,
                Solver::Density => Slot::DensitySolve,
            };
            sim.evaluate(&[Slot::Factor, slot]).unwrap();
            let gpu = sim.stage::<DfsphStage>().unwrap().solved(which);
            let mut stop = GpuDecides {
                last: match which {
                    Solver::Divergence => 1,
                    Solver::Density => p.min_iterations.max(1),
                },
            };
            let solved = cpu::linear::solve(&mut stop, &conv, dt as f32, || {
                let accel = cpu::dfsph::dfsph_pressure_accel(&particles, &kappa, &gb, &kernel);
                let u = cpu::dfsph::dfsph_jacobi(
                    &particles,
                    &step,
                    &accel,
                    &gb,
                    &alpha_source,
                    &kappa,
                    &kernel,
                );
                kappa = u.kappa;
                u.residual.iter().map(|&r| r as f32).collect()
            });
            let v_cpu = cpu::dfsph::dfsph_apply(&particles, dt, &kappa, &gb, &kernel);
            let kappa_gpu: Vec<f64> = sim
                .read_field::<f32>(kappa_field)
                .unwrap()
                .iter()
                .map(|&k| k as f64)
                .collect();
            let v_gpu: Vec<DVec3> = sim
                .read_field::<[f32; 4]>(state::VEL)
                .unwrap()
                .iter()
                .map(|p| d3(p))
                .collect();
            let (ek, ev) = (relative(&kappa_gpu, &kappa), relative3(&v_gpu, &v_cpu));
            eprintln!(
                "{dim}D {which:?} (mixed radii {mixed}): {} iterations (CPU {}), residual {:.3e} (CPU {:.3e}), kappa {ek:.1e}, v {ev:.1e}",
                gpu.control.iterations,
                solved.control.iterations,
                gpu.control.residual,
                solved.control.residual
            );
            assert!(
                solved.control.iterations > 1,
                "{dim}D {which:?}: a solve of one iteration tests little"
            );
            assert_eq!(
                gpu.control.iterations, solved.control.iterations,
                "{dim}D {which:?}"
            );
            let r = (gpu.control.residual as f64 - solved.control.residual as f64).abs();
            assert!(
                r <= 1e-3 * solved.control.residual as f64,
                "{dim}D {which:?}: residual"
            );
            assert!(
                ek < 1e-4 && ev < 1e-4,
                "{dim}D {which:?}: kappa {ek}, v {ev}"
            );
            assert!(
                kappa.iter().any(|&k| k > 0.0),
                "{dim}D {which:?}: no pressure"
            );
        }
    }
}

/// One step's advection: x = x_start + dt v with the velocities after the step, and its
/// statistics (kinetic energy, volume, fastest particle, largest compression) against the
/// CPU twin on the same inputs: positions within 1e-6 m, sums within 1e-5, the compression
/// within 1e-6; also in a domain periodic along x, where the block crosses the face at
/// x = 0.9 and its particles come back at x = -0.1.
#[test]
fn advection_and_its_statistics_match_the_cpu_twin() {
    let Some(ctx) = common::gpu() else { return };
    for (dim, periodic) in [(2u32, false), (3, false), (2, true), (3, true)] {
        let case = Case::new(dim, 0.02, 0.0).domain(&[-0.1; 3], &[0.9; 3]);
        let file = if periodic {
            case.line("periodic = [\"x\"]")
                .fluid_box(&[0.58, 0.0, 0.0], &[0.9, 0.4, 0.2])
                .vector("velocity", &[5.0, 0.1, 0.2])
                .boundary_plane(&[0.4, 0.0, 0.4], &[0.0, 1.0, 0.0], &[1.0, 0.8])
                // 3 ms steps at 5 m/s: 15 mm each, so that the last column (at 0.88) crosses in step 2
                .table("time", "cfl_factor = 100.0\ndt_initial = 0.003")
        } else {
            case.fluid_box(&[0.0; 3], &[0.3, 0.4, 0.2])
                .vector("velocity", &[0.5, 0.1, 0.2])
                .boundary_box(&[0.0; 3], &[0.8; 3])
        }
        .file(&format!("advect{dim}{periodic}"));
        let setup = scene::load(&file, &[]).unwrap();
        let mut sim = Simulation::new(&ctx, &setup).unwrap();
        sim.prepare().unwrap();
        sim.step().unwrap();
        let report = sim.step().unwrap();
        // the sort's scratch copy holds the positions of the step's start in its slot order
        let start: Vec<[f32; 4]> = {
            let b = sim.fields.scratch(state::POS).clone();
            sim.read_buffer(&b, sim.fields.field(state::POS).bytes())
                .unwrap()
        };
        let end: Vec<[f32; 4]> = sim.read_field(state::POS).unwrap();
        let v: Vec<[f32; 4]> = sim.read_field(state::VEL).unwrap();
        let rho: Vec<f32> = sim.read_field(state::RHO).unwrap();
        let ids: Vec<u32> = sim.read_field(state::IDS).unwrap();
        let x: Vec<DVec3> = start.iter().map(|p| d3(p)).collect();
        let v: Vec<DVec3> = v.iter().map(|p| d3(p)).collect();
        let rho: Vec<f64> = rho.iter().map(|&r| r as f64).collect();
        let params = cpu::advect::AdvectParams {
            dt: report.dt,
            mass: setup.mass,
            rest_density: setup.rest_density,
            gravity: setup.gravity,
            domain_min: setup.domain_min,
            domain_max: setup.domain_max,
            period: setup.period(),
        };
        let (x_cpu, s) = cpu::advect::advect(&params, &v, &rho, &ids, &x);
        if periodic {
            let wrapped = x.iter().zip(&x_cpu).filter(|(a, b)| b.x < a.x).count();
            assert!(wrapped > 0, "{dim}D periodic: no particle crossed the face");
        }
        let worst = end
            .iter()
            .zip(&x_cpu)
            .map(|(g, c)| (d3(g) - *c).length())
            .fold(0.0f64, f64::max);
        assert!(worst < 1e-6, "{dim}D: positions {worst} m off");
        let close = |g: f64, c: f64| (g - c).abs() <= 1e-5 * c.abs().max(1e-30);
        assert!(
            close(report.kinetic_energy, s.kinetic_energy),
            "{dim}D kinetic energy"
        );
        assert!(
            close(report.potential_energy, s.potential_energy),
            "{dim}D potential energy"
        );
        assert!(close(report.volume, s.volume), "{dim}D volume");
        assert!(
            close(report.v_max, s.speed2_max.sqrt()),
            "{dim}D fastest speed"
        );
        // rho / rho0 - 1 in f32: absolute
        let compression = (report.density_error_max - s.compression_max).abs();
        assert!(
            compression < 1e-6,
            "{dim}D compression off by {compression}"
        );
        assert_eq!(s.bad, 0, "{dim}D");
        assert!(s.kinetic_energy > 0.0 && s.compression_max != 0.0);
    }
}

/// The freezing hold: after the `Advect` slot the velocities of particles with liquid
/// fraction 0 are zero and the others unchanged, as the CPU twin says.
#[test]
fn freezing_hold_matches_the_cpu_twin() {
    let Some(ctx) = common::gpu() else { return };
    let file = Case::new(2, 0.005, 0.1)
        .domain(&[-0.05, -0.05], &[0.45, 0.45])
        .table("heat", "")
        .fluid_box(&[0.02, 0.2], &[0.12, 0.3])
        .line("material = \"316L\"\ntemperature = 1500.0")
        .vector("velocity", &[0.1, -0.2])
        .fluid_box(&[0.22, 0.2], &[0.32, 0.3])
        .line("material = \"316L\"\ntemperature = 1750.0")
        .vector("velocity", &[-0.1, -0.3])
        .boundary_box(&[0.0, 0.0], &[0.4, 0.4])
        .file("freeze-twin");
    let setup = scene::load(&file, &["pressure.initial_relaxation=0".into()]).unwrap();
    let mut sim = Simulation::new(&ctx, &setup).unwrap();
    sim.prepare().unwrap();
    let v0: Vec<[f32; 4]> = sim.read_by_id(state::VEL).unwrap();
    let thermal_state: Vec<[f32; 4]> = sim.read_by_id(enthalpy::THERMAL).unwrap();
    sim.evaluate(&[Slot::Advect]).unwrap();
    let v1: Vec<[f32; 4]> = sim.read_by_id(state::VEL).unwrap();
    let f: Vec<f64> = thermal_state.iter().map(|s| s[2] as f64).collect();
    let v: Vec<DVec3> = v0.iter().map(|p| d3(p)).collect();
    let want = cpu::freeze::freeze_hold(&f, &v);
    let frozen = f.iter().filter(|&&f| f <= 0.0).count();
    assert!(
        frozen > 0 && frozen < f.len(),
        "{frozen} of {} frozen",
        f.len()
    );
    for (id, (g, w)) in v1.iter().zip(&want).enumerate() {
        assert_eq!(d3(g), *w, "particle {id}");
    }
}

/// The heat sources' power per particle (a Gaussian arc and a Goldak source on a 3D slab, with
/// convective and radiative losses) and the temperature pass after the heat slot, against the
/// CPU twins: power within 1e-4 of the largest, the free surface the same, temperatures within
/// 1e-3 K.
#[test]
fn heat_sources_and_temperatures_match_the_cpu_twins() {
    let Some(ctx) = common::gpu() else { return };
    let file = Case::new(3, 0.0005, 1.0)
        .domain(&[-0.02, -0.01, -0.02], &[0.02, 0.02, 0.02])
        .table("flow", "enabled = false")
        .table("heat", "convection = 50.0\nemissivity = 0.6")
        .table(
            "materials.m",
            "density = 1000.0\nheat_capacity = [[300.0, 1000.0], [900.0, 1500.0]]\n\
             conductivity = 1.0\nlatent_heat = 1e5\nsolidus = 500.0\nliquidus = 550.0",
        )
        .fluid_box(&[-0.006, 0.0, -0.006], &[0.006, 0.006, 0.006])
        .line("material = \"m\"\ntemperature = 520.0")
        .entry(
            "heat_source",
            "type = \"gaussian_surface\"\nefficiency = 0.5\nvoltage = 10.0\ncurrent = 100.0\n\
             radius = 0.002",
        )
        .vector("position", &[0.001, 0.02, 0.0])
        .entry(
            "heat_source",
            "type = \"goldak\"\npower = 300.0\nposition = [-0.002, 0.006, 0.001]\n\
             a_front = 0.002\na_rear = 0.003\nb = 0.002\nc = 0.002",
        )
        .file("heat-twins");
    let setup = scene::load(&file, &[]).unwrap();
    let th = setup.thermal.as_ref().unwrap();
    let heat = setup.scene.heat.as_ref().unwrap();
    let mut sim = Simulation::new(&ctx, &setup).unwrap();
    sim.prepare().unwrap();
    let x: Vec<DVec3> = sim
        .read_field::<[f32; 4]>(state::POS)
        .unwrap()
        .iter()
        .map(|p| d3(p))
        .collect();
    let rho = common::scalars(&mut sim, state::RHO);
    let h0: Vec<f64> = sim
        .read_field::<f32>(enthalpy::ENTHALPY)
        .unwrap()
        .iter()
        .map(|&h| h as f64)
        .collect();
    let s0: Vec<[f32; 4]> = sim.read_field(enthalpy::THERMAL).unwrap();
    let tags: Vec<u32> = sim.read_field(enthalpy::TAG).unwrap();
    let thermal: Vec<cpu::enthalpy::Thermal> = s0
        .iter()
        .map(|s| cpu::enthalpy::Thermal {
            t: s[0] as f64,
            lambda: s[1] as f64,
            held: false,
        })
        .collect();
    let dt = sim.dt as f32 as f64;
    let particles = cpu::enthalpy::HeatParticles {
        x: &x,
        rho: &rho,
        thermal: &thermal,
        mass: setup.mass,
        bx: &[],
        bvol: &[],
        walls: &[],
    };
    let step = cpu::enthalpy_sources::SourceStep {
        dim: 3,
        radius: setup.radius,
        rest_density: setup.rest_density,
        dt,
        time: 0.0,
        convection: heat.convection,
        emissivity: heat.emissivity,
        ambient: heat.ambient,
    };
    let kernel = Kernel::new(setup.h, 3);
    let want =
        cpu::enthalpy_sources::enthalpy_sources(&step, &th.sources, &particles, &h0, &kernel);
    sim.evaluate(&[Slot::Factor, Slot::Heat]).unwrap();
    let report: Vec<[f32; 2]> = sim.read_field(thermal::POWER).unwrap();
    let gpu_power: Vec<f64> = report.iter().map(|p| p[0] as f64).collect();
    let cpu_power: Vec<f64> = want.iter().map(|w| w.power).collect();
    let e = relative(&gpu_power, &cpu_power);
    assert!(e < 1e-4, "power {e:.2e} of the largest off");
    for (g, w) in report.iter().zip(&want) {
        assert_eq!(g[1] > 0.5, w.surface, "surface detection");
    }
    assert!(want.iter().any(|w| w.power > 0.0) && want.iter().any(|w| w.power < 0.0));
    // the temperature pass on the enthalpies the heat slot left
    let h1: Vec<f64> = sim
        .read_field::<f32>(enthalpy::ENTHALPY)
        .unwrap()
        .iter()
        .map(|&h| h as f64)
        .collect();
    let s1: Vec<[f32; 4]> = sim.read_field(enthalpy::THERMAL).unwrap();
    let (states, _) = cpu::enthalpy::enthalpy_temperature(&th.tables, &h1, &tags);
    for (g, w) in s1.iter().zip(&states) {
        assert!((g[0] as f64 - w[0]).abs() < 1e-3, "T {} vs {}", g[0], w[0]);
        assert!((g[1] as f64 - w[1]).abs() < 1e-5 * w[1], "lambda");
        assert!((g[2] as f64 - w[2]).abs() < 1e-5, "liquid fraction");
    }
    let mushy = states.iter().filter(|s| s[2] > 0.0 && s[2] < 1.0).count();
    assert!(
        mushy > 0,
        "no particle in the melting range: the test covers little"
    );
}
