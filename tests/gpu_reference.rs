//! GPU stages against their scalar CPU references (src/cpu/), on seeded random or lattice input,
//! and the heat conduction and viscosity passes on two blocks at different temperatures.

mod common;

use common::case::{two_blocks, Case, CONDUCTING_WALL, HELD_WALL};
use common::{d3, random_velocities, Rng};
use glam::DVec3;
use smelt::cpu::akinci2012::boundary_volumes_by_group;
use smelt::cpu::enthalpy::{
    conduction, implicit_temperatures, wall_conduction, walls_at, HeatParticles, Thermal, Wall,
};
use smelt::cpu::{akinci2012::boundary_volumes, dfsph, kernel::Kernel, neighbours::brute_force};
use smelt::scene;
use smelt::sim::pressure::dfsph as gpu_dfsph;
use smelt::sim::schedule::Slot;
use smelt::sim::thermal::enthalpy;
use smelt::sim::volume_contraction::REST_RATE;
use smelt::sim::{boundary::akinci2012, grid, state, Simulation};

/// The first three components of a GPU vector (f32), in f64.
/// A fluid block in a box; the passes are compared on the sampled positions, so the initial
/// relaxation is off.
fn lattice_scene(dim: u32) -> Case {
    let top = if dim == 3 { 0.3 } else { 0.5 };
    Case::new(dim, 0.025, 0.0)
        .domain(&[-0.2; 3], &[0.8; 3])
        .table("pressure", "initial_relaxation = 0")
        .fluid_box(&[0.0; 3], &[top; 3])
        .boundary_box(&[0.0; 3], &[0.6; 3])
}

/// GPU neighbour lists equal brute-force CPU sets, for random particles with duplicates and
/// particles exactly on cell faces, in 2D and 3D; and in a domain periodic along x (2D) and
/// along x and z (3D), the particles spread over the whole periodic length (1 m, 10 cells),
/// where the sets hold the nearest images across the faces.
#[test]
fn grid_neighbours_match_brute_force() {
    let Some(ctx) = common::gpu() else { return };
    for (dim, periodic) in [(2u32, ""), (3, ""), (2, "\"x\""), (3, "\"x\", \"z\"")] {
        let file = lattice_scene(dim)
            .replace(
                "[domain]\n",
                &format!("[domain]\nperiodic = [{periodic}]\n"),
            )
            .file(&format!("nbrs{dim}{}", periodic.len()));
        let mut setup = scene::load(&file, &["neighbours.capacity=200".into()]).unwrap();
        let mut rng = Rng(0x9E3779B97F4A7C15 ^ dim as u64);
        let h = setup.h;
        let n = if dim == 3 { 1500 } else { 400 };
        let period = setup.period();
        let mut pts = Vec::new();
        for k in 0..n {
            let mut p = DVec3::new(
                rng.next(),
                rng.next(),
                if dim == 3 { rng.next() } else { 0.0 },
            ) * 0.5;
            for a in (0..3).filter(|&a| period[a] > 0.0) {
                // over the whole periodic length
                p[a] = setup.domain_min[a] + rng.next() * period[a];
            }
            if k % 10 == 1 {
                // on a cell face: the grid starts at -0.2 with cells of size h
                p.x = -0.2 + h * ((p.x + 0.2) / h).round();
            }
            if k % 17 == 3 {
                p = pts[k / 2]; // duplicate
            }
            pts.push(p);
        }
        setup.fluid_velocities = vec![DVec3::ZERO; pts.len()];
        setup.fluid_positions = pts.clone();
        setup.bodies[0].end = pts.len() as u32;
        let mut sim = Simulation::new(&ctx, &setup).unwrap();
        sim.prepare().unwrap();
        let n = sim.n() as u64;
        let cap = (sim.fields.field(grid::NBRS).stride / 4) as usize;
        let ids: Vec<u32> = sim.read_field(state::IDS).unwrap();
        let nbrs: Vec<u32> = sim.read_field(grid::NBRS).unwrap();
        let counts: Vec<u32> = sim.read_field(grid::NBR_COUNT).unwrap();
        let bpos: Vec<[f32; 4]> = sim.read_field(akinci2012::POS).unwrap();
        let f32pts: Vec<[f32; 3]> = pts
            .iter()
            .map(|p| [p.x as f32, p.y as f32, p.z as f32])
            .collect();
        let bpts: Vec<[f32; 3]> = bpos.iter().map(|b| [b[0], b[1], b[2]]).collect();
        let period = period.as_vec3().to_array();
        let want_f = brute_force(&f32pts, &f32pts, h as f32, true, period);
        let want_b = brute_force(&f32pts, &bpts, h as f32, false, period);
        let across = |i: usize, set: &[u32]| {
            set.iter().any(|&j| {
                (0..3).any(|a| {
                    period[a] > 0.0 && (f32pts[i][a] - f32pts[j as usize][a]).abs() > h as f32
                })
            })
        };
        let mut crossing = 0;
        let mut total = 0;
        for slot in 0..n as usize {
            let id = ids[slot] as usize;
            let (nf, nb) = (
                (counts[slot] & 0xffff) as usize,
                (counts[slot] >> 16) as usize,
            );
            let row = &nbrs[slot * cap..(slot + 1) * cap];
            // the fluid part is padded with the particle itself to a multiple of 4
            assert!(
                row[nf..nf.next_multiple_of(4)]
                    .iter()
                    .all(|&j| j as usize == slot),
                "{dim}D padding of particle {id}"
            );
            let mut got_f: Vec<u32> = row[..nf].iter().map(|&j| ids[j as usize]).collect();
            let mut got_b: Vec<u32> = row[cap - nb..].to_vec();
            got_f.sort();
            got_b.sort();
            assert_eq!(
                got_f, want_f[id],
                "{dim}D (periodic [{periodic}]) fluid neighbours of particle {id}"
            );
            crossing += across(id, &want_f[id]) as usize;
            assert_eq!(
                got_b, want_b[id],
                "{dim}D boundary neighbours of particle {id}"
            );
            total += nf + nb;
        }
        assert!(
            total > 10 * n as usize,
            "{dim}D: too few neighbours ({total}) for a meaningful test"
        );
        assert_eq!(
            crossing > n as usize / 20,
            !periodic.is_empty(),
            "{dim}D (periodic [{periodic}]): {crossing} particles with neighbours across a face"
        );
    }
}

/// Boundary volumes, density, DFSPH factor, divergence and the boundary gradient sum against
/// src/cpu on a fluid block in a box, with a random velocity field: relative error < 1e-5.
/// Also with pressure.boundary_volume_scale = 6, where the CPU side takes 6 V_b as the
/// boundary volumes and the GPU must still store V_b itself; and with a moving plate against
/// the block (translating and turning), whose volumes are its own and whose velocities enter
/// the divergence.
#[test]
fn density_and_factor_match_cpu_reference() {
    let Some(ctx) = common::gpu() else { return };
    for (dim, gamma, moving, mixed) in [
        (2u32, 1.0, false, false),
        (3, 1.0, false, false),
        (2, 6.0, false, false),
        (3, 6.0, false, false),
        (2, 1.0, true, false),
        (3, 1.0, true, false),
        (2, 1.0, false, true),
        (3, 1.0, false, true),
    ] {
        let mut case = lattice_scene(dim);
        if mixed {
            // volume contraction: support radii up to 2^(1/d) h; each particle's is set below
            case = case.table(
                "volume_contraction",
                "method = \"geometric\"\nrest_density_scale = [[0.0, 1.0], [1.0, 0.5]]",
            );
        }
        if moving {
            let w = if dim == 3 { "[0.5, 1.0, 2.0]" } else { "[2.0]" };
            let top = if dim == 3 { 0.3 } else { 0.5 };
            let v = case.point(&[0.3, -0.2, 0.1]);
            case = case
                .boundary_plane(&[top + 0.0125, 0.25, 0.15], &[-1.0, 0.0, 0.0], &[0.5, 0.3])
                .line(&format!(
                    "motion = {{ velocity = {v}, angular_velocity = {w} }}"
                ));
        }
        let file = case.file(&format!(
            "factor{dim}{}{}",
            if moving { "m" } else { "" },
            if mixed { "v" } else { "" }
        ));
        // mixed radii reach up to twice as many neighbours in 3D
        let sets = [
            format!("pressure.boundary_volume_scale={gamma}"),
            "neighbours.capacity=160".into(),
        ];
        let mut setup = scene::load(&file, &sets).unwrap();
        let mut rng = Rng(42 + dim as u64);
        for p in &mut setup.fluid_positions {
            // jitter, so that sums are not lattice-symmetric
            *p += DVec3::new(
                rng.next() - 0.5,
                rng.next() - 0.5,
                if dim == 3 { rng.next() - 0.5 } else { 0.0 },
            ) * 0.01;
        }
        random_velocities(&mut setup.fluid_velocities, &mut rng, dim);
        let mut sim = Simulation::new(&ctx, &setup).unwrap();
        // mixed radii: each particle's own, uniform in [h, the largest the program gives]
        let support: Vec<f64> = match mixed {
            true => {
                assert!(setup.support_max > 1.1 * setup.h);
                let radii: Vec<f64> = (0..setup.fluid_positions.len())
                    .map(|_| setup.h + rng.next() * (setup.support_max - setup.h))
                    .map(|h| h as f32 as f64)
                    .collect();
                let pos: Vec<[f32; 4]> = setup
                    .fluid_positions
                    .iter()
                    .zip(&radii)
                    .map(|(p, h)| [p.x as f32, p.y as f32, p.z as f32, *h as f32])
                    .collect();
                ctx.queue.write_buffer(
                    sim.fields.buffer(state::POS),
                    0,
                    bytemuck::cast_slice(&pos),
                );
                radii
            }
            false => Vec::new(),
        };
        // and a rest density changing at a random rate (1/s), which the divergence takes
        let rates: Vec<f64> = match mixed {
            true => support
                .iter()
                .map(|_| (rng.next() - 0.5) as f32 as f64)
                .collect(),
            false => Vec::new(),
        };
        if mixed {
            let r: Vec<f32> = rates.iter().map(|&r| r as f32).collect();
            ctx.queue
                .write_buffer(sim.fields.buffer(REST_RATE), 0, bytemuck::cast_slice(&r));
        }
        sim.prepare().unwrap();
        let n = sim.n() as u64;
        let kernel = Kernel::new(setup.h, dim);
        // GPU positions are f32: use exactly those on the CPU side
        let x: Vec<DVec3> = setup
            .fluid_positions
            .iter()
            .map(|p| p.as_vec3().as_dvec3())
            .collect();
        let v: Vec<DVec3> = setup
            .fluid_velocities
            .iter()
            .map(|p| p.as_vec3().as_dvec3())
            .collect();
        let bpos: Vec<[f32; 4]> = sim.read_field(akinci2012::POS).unwrap();
        let bx: Vec<DVec3> = bpos
            .iter()
            .map(|b| DVec3::new(b[0] as f64, b[1] as f64, b[2] as f64))
            .collect();
        let groups: Vec<u32> = sim
            .read_field::<[f32; 4]>(akinci2012::POS_IN)
            .unwrap()
            .iter()
            .map(|p| p[3] as u32)
            .collect();
        assert_eq!(groups.iter().any(|&g| g > 0), moving);
        let bvol = boundary_volumes_by_group(&bx, &groups, &kernel);
        let bv: Vec<DVec3> = match moving {
            true => sim
                .read_field::<[f32; 4]>(akinci2012::VEL)
                .unwrap()
                .iter()
                .map(|v| d3(v))
                .collect(),
            false => Vec::new(),
        };
        assert!(!moving || bv.iter().any(|v| v.length() > 0.1));
        for (b, want) in bpos.iter().zip(&bvol) {
            let rel = (b[3] as f64 - want).abs() / want;
            assert!(
                rel < 1e-5,
                "{dim}D boundary volume {} vs {want} (rel {rel:.2e})",
                b[3]
            );
        }
        let scaled: Vec<f64> = bvol.iter().map(|v| gamma * v).collect();
        let want = dfsph::dfsph_factor(
            &dfsph::Particles {
                x: &x,
                v: &v,
                bx: &bx,
                bvol: &scaled,
                bv: &bv,
                mass: setup.mass,
                rho0: setup.rest_density,
                h: &support,
                rate: &rates,
                dim,
            },
            &kernel,
        );
        let ids: Vec<u32> = sim.read_field(state::IDS).unwrap();
        let rho: Vec<f32> = sim.read_field(state::RHO).unwrap();
        // (alpha_i, divergence-free source -D_i) per particle
        let alpha_source: Vec<[f32; 2]> = sim.read_field(gpu_dfsph::ALPHA_SOURCE).unwrap();
        let alpha: Vec<f32> = alpha_source.iter().map(|a| a[0]).collect();
        let source: Vec<f32> = alpha_source.iter().map(|a| a[1]).collect();
        let bgrad: Vec<[f32; 4]> = sim.read_field(gpu_dfsph::BOUNDARY_GRAD).unwrap();
        let div_scale = want.iter().map(|w| w.divergence.abs()).fold(0.0, f64::max);
        let grad_scale = want
            .iter()
            .map(|w| w.boundary_grad.length())
            .fold(0.0, f64::max);
        assert!(grad_scale > 0.0, "{dim}D: no particle near the boundary");
        for slot in 0..n as usize {
            let f = want[ids[slot] as usize];
            let (r, a, d) = (f.rho, f.alpha, f.divergence);
            let gb = DVec3::new(
                bgrad[slot][0] as f64,
                bgrad[slot][1] as f64,
                bgrad[slot][2] as f64,
            );
            let rel_grad = (gb - f.boundary_grad).length() / grad_scale;
            assert!(
                rel_grad < 1e-5,
                "{dim}D boundary gradient sum {gb} vs {} (rel {rel_grad:.2e})",
                f.boundary_grad
            );
            let rel_rho = (rho[slot] as f64 - r).abs() / r;
            let rel_alpha = (alpha[slot] as f64 - a).abs() / a;
            assert!(rel_rho < 1e-5, "{dim}D density {} vs {r}", rho[slot]);
            assert!(
                rel_alpha < 1e-5,
                "{dim}D alpha {} vs {a} (rel {rel_alpha:.2e})",
                alpha[slot]
            );
            // the divergence is a sum of cancelling terms: compare against its largest magnitude
            let rel_div = (-source[slot] as f64 - d).abs() / div_scale;
            assert!(rel_div < 1e-5, "{dim}D divergence {} vs {d}", -source[slot]);
        }
    }
}

/// The fluid's pressure force on two boundary bodies (the tank and a plate beside the
/// block), from random kappa and the factor pass's warm-started kappa_v (random velocities),
/// against the brute-force CPU sum (src/cpu/akinci2012.rs) over the scene's own boundary
/// particles, slots and CPU volumes: within 1e-5 of the largest force component, in 2D and
/// 3D, in 2D without the divergence-free solver (kappa_v then stays 0), and in 3D with
/// pressure.boundary_volume_scale = 3 (the CPU side takes 3 V_b as the volumes; the plate's
/// layer at a fixed 1.2 R, so that the block reaches it at every scale).
#[test]
fn boundary_force_matches_cpu_reference() {
    let Some(ctx) = common::gpu() else { return };
    for (dim, divergence, gamma) in [
        (2u32, true, 1.0),
        (3, true, 1.0),
        (2, false, 1.0),
        (3, true, 3.0),
    ] {
        let file = Case::new(dim, 0.025, 0.0)
            .domain(&[-0.2; 3], &[0.8; 3])
            .table(
                "pressure",
                &format!(
                    "divergence_solver = {divergence}\ninitial_relaxation = 0\n\
                     boundary_volume_scale = {gamma:?}"
                ),
            )
            .fluid_box(&[0.0; 3], &[0.3, 0.5, 0.3])
            .boundary_box(&[0.0; 3], &[0.6; 3])
            .boundary_plane(&[0.33, 0.25, 0.15], &[-1.0, 0.0, 0.0], &[0.5, 0.3])
            .line("name = \"plate\"\noffset = 0.03")
            .entry(
                "probe",
                "name = \"f0\"\ntype = \"force\"\nbody = \"plate\"\naxis = \"x\"",
            )
            .entry(
                "probe",
                "name = \"f1\"\ntype = \"force\"\nbody = \"boundary0\"\naxis = \"y\"",
            )
            .file(&format!("force{dim}{divergence}{gamma}"));
        let mut setup = scene::load(&file, &[]).unwrap();
        assert_eq!(setup.force_bodies, ["plate", "boundary0"]);
        let mut rng = Rng(7 + dim as u64);
        // a random velocity field: the factor pass warm-starts kappa_v where it compresses
        random_velocities(&mut setup.fluid_velocities, &mut rng, dim);
        let mut sim = Simulation::new(&ctx, &setup).unwrap();
        sim.prepare().unwrap();
        let n = sim.n() as u64;
        // random kappa by particle id, written in slot order (kappa_v too, the warm start's base)
        let ids: Vec<u32> = sim.read_field(state::IDS).unwrap();
        let by_id: Vec<f32> = (0..n).map(|_| (rng.next() * 40.0) as f32).collect();
        let kappa: Vec<f32> = ids.iter().map(|&id| by_id[id as usize]).collect();
        for buffer in [
            sim.fields.buffer(gpu_dfsph::KAPPA),
            sim.fields.buffer(gpu_dfsph::KAPPA_V),
        ] {
            ctx.queue
                .write_buffer(buffer, 0, bytemuck::cast_slice(&kappa));
        }
        // the step's passes up to the force: sort, lists, factor (kappa_v's warm start), force
        sim.evaluate(&[Slot::Factor, Slot::AfterSolve]).unwrap();
        let gpu: Vec<[f32; 4]> = sim
            .read_field(smelt::sim::boundary::akinci2012_force::TOTAL)
            .unwrap();
        // the state the passes used: kappa by slot, kappa_v from the factor pass's warm start
        let ids: Vec<u32> = sim.read_field(state::IDS).unwrap();
        let kd: Vec<f32> = sim.read_field(gpu_dfsph::KAPPA).unwrap();
        let kv: Vec<f32> = sim.read_field(gpu_dfsph::KAPPA_V).unwrap();
        let warm = kv.iter().filter(|&&v| v > 1e-5).count();
        if divergence {
            assert!(warm > n as usize / 10, "{dim}D: almost no kappa_v");
        } else {
            // the force counts kappa_v always: without the solver it must stay 0
            assert_eq!(
                warm, 0,
                "{dim}D: kappa_v without the divergence-free solver"
            );
        }
        let mut k = vec![(0.0, 0.0); n as usize];
        for (slot, &id) in ids.iter().enumerate() {
            k[id as usize] = (kd[slot] as f64, kv[slot] as f64);
        }
        // the boundary in scene order, with f32 positions as the GPU holds them
        let kernel = Kernel::new(setup.h, dim);
        let bx: Vec<DVec3> = setup
            .boundary_positions
            .iter()
            .map(|p| p.as_vec3().as_dvec3())
            .collect();
        let boundary: Vec<(DVec3, f64, u32)> = boundary_volumes(&bx, &kernel)
            .into_iter()
            .zip(&bx)
            .zip(&setup.boundary_force_slot)
            .map(|((vol, x), &slot)| (*x, gamma * vol, slot))
            .collect();
        let x: Vec<DVec3> = setup
            .fluid_positions
            .iter()
            .map(|p| p.as_vec3().as_dvec3())
            .collect();
        let want =
            smelt::cpu::akinci2012::boundary_force(&x, &k, &boundary, 2, setup.mass, &kernel);
        let scale = want
            .iter()
            .map(|f| f.abs().max_element())
            .fold(0.0, f64::max);
        assert!(scale > 0.0, "{dim}D: no force");
        for (s, (g, w)) in gpu.iter().zip(&want).enumerate() {
            let g = DVec3::new(g[0] as f64, g[1] as f64, g[2] as f64);
            let rel = (g - *w).abs().max_element() / scale;
            assert!(
                rel < 1e-5 && w.length() > 0.01 * scale,
                "{dim}D (divergence solver {divergence}) body {s}: GPU {g} vs CPU {w} (rel {rel:.2e})"
            );
        }
    }
}

/// One step: the GPU's change of enthalpy equals the CPU's, in 2D and 3D, with a wall at a
/// third temperature, held or conducting (fluid-fluid, fluid-wall and wall-wall exchange; the
/// conducting tank also touches a held wall at 350 K): explicit to 1e-5 of the largest
/// change; implicit (the CPU runs as many Jacobi sweeps in f64 as the GPU did) to 1e-4, also
/// stopped after 3 sweeps, far from converged. Fluid and conducting walls alike.
#[test]
fn gpu_conduction_matches_cpu_reference() {
    let Some(ctx) = common::gpu() else { return };
    let implicit: Vec<String> = [
        "heat.solver=\"implicit\"",
        "heat.tolerance=1e-4",
        "heat.check_every=20",
        "heat.max_iterations=400",
    ]
    .map(String::from)
    .to_vec();
    let three_sweeps: Vec<String> = [
        "heat.solver=\"implicit\"",
        "heat.tolerance=1e-30",
        "heat.max_iterations=3",
    ]
    .map(String::from)
    .to_vec();
    for (dim, overrides, limit, wall) in [
        (2u32, vec![], 1e-5, HELD_WALL),
        (3, vec![], 1e-5, HELD_WALL),
        (2, implicit.clone(), 1e-4, HELD_WALL),
        (3, implicit.clone(), 1e-4, HELD_WALL),
        (2, vec![], 1e-5, CONDUCTING_WALL),
        (3, vec![], 1e-5, CONDUCTING_WALL),
        (2, implicit.clone(), 1e-4, CONDUCTING_WALL),
        (3, implicit, 1e-4, CONDUCTING_WALL),
        (2, three_sweeps.clone(), 1e-4, CONDUCTING_WALL),
        (3, three_sweeps, 1e-4, CONDUCTING_WALL),
    ] {
        let conducting = wall == CONDUCTING_WALL;
        let case = format!(
            "{dim}D {} wall{}",
            if conducting { "conducting" } else { "held" },
            if overrides.is_empty() {
                ""
            } else {
                ", implicit"
            }
        );
        let mut blocks = two_blocks(dim, wall, "conductor");
        if conducting {
            // beside the conducting tank's outer layer (x = 0.232 m), a held wall
            blocks = blocks
                .boundary_plane(&[0.24, 0.1, 0.04], &[-1.0, 0.0, 0.0], &[0.2, 0.08])
                .line("temperature = 350.0");
        }
        let file = blocks.file(&format!("heat-ref{dim}"));
        let setup = scene::load(&file, &overrides).unwrap();
        let th = setup.thermal.as_ref().unwrap();
        let table = &th.tables[0];
        let mut sim = Simulation::new(&ctx, &setup).unwrap();
        sim.prepare().unwrap();
        let read_walls = |sim: &mut Simulation| {
            let state: Vec<[f32; 4]> = sim.read_field(enthalpy::WALL_THERMAL).unwrap();
            let h: Vec<f32> = sim.read_field(enthalpy::WALL_ENTHALPY).unwrap();
            (state, h)
        };
        let before = sim.read_frame(false).unwrap();
        let bpos: Vec<[f32; 4]> = sim.read_field(akinci2012::POS).unwrap();
        let (bstate, bh0) = read_walls(&mut sim);
        let report = sim.step().unwrap();
        let after = sim.read_frame(false).unwrap();
        let (bstate1, bh1) = read_walls(&mut sim);

        let x: Vec<DVec3> = before.pos.iter().map(|p| d3(p)).collect();
        let rho: Vec<f64> = before.values("density").iter().map(|&r| r as f64).collect();
        let thermal: Vec<Thermal> = before
            .values("enthalpy")
            .iter()
            .map(|&h| {
                let [t, lambda, _] = table.state(h as f64);
                Thermal {
                    t,
                    lambda,
                    held: false,
                }
            })
            .collect();
        let bx: Vec<DVec3> = bpos.iter().map(|p| d3(p)).collect();
        let bvol: Vec<f64> = bpos.iter().map(|p| p[3] as f64).collect();
        let walls: Vec<Wall> = bstate
            .iter()
            .zip(&bh0)
            .map(|(s, &h)| {
                if s[0] <= 0.0 {
                    Wall::Insulated
                } else if s[3] as u32 & 1 == 1 {
                    let m = s[3] as usize >> 1;
                    let [t, lambda, _] = th.tables[m].state(h as f64);
                    Wall::Conducting {
                        t,
                        lambda,
                        density: th.densities[m],
                    }
                } else {
                    Wall::Held(s[0] as f64)
                }
            })
            .collect();
        let n_conducting = walls
            .iter()
            .filter(|w| matches!(w, Wall::Conducting { .. }))
            .count();
        assert_eq!(n_conducting > 0, conducting, "{case}");
        if conducting {
            assert!(walls.contains(&Wall::Held(350.0)));
        } else {
            assert!(walls.iter().all(|w| *w == Wall::Held(400.0)));
        }
        let kernel = Kernel::new(setup.h, dim);
        let mut particles = HeatParticles {
            x: &x,
            rho: &rho,
            thermal: &thermal,
            mass: setup.mass,
            bx: &bx,
            bvol: &bvol,
            walls: &walls,
        };
        let iterations = report.column("heat_iterations").unwrap() as u32;
        let solved: Vec<Thermal>;
        let solved_walls: Vec<Wall>;
        if !overrides.is_empty() {
            assert!(iterations > 1, "{case}: {iterations} Jacobi iterations");
            let c: Vec<f64> = before
                .values("enthalpy")
                .iter()
                .map(|&h| table.slope(h as f64))
                .collect();
            let c_wall: Vec<f64> = bstate
                .iter()
                .zip(&bh0)
                .map(|(s, &h)| th.tables[s[3] as usize >> 1].slope(h as f64))
                .collect();
            let (t, tb) =
                implicit_temperatures(&particles, &kernel, &c, &c_wall, report.dt, iterations);
            solved = thermal
                .iter()
                .zip(t)
                .map(|(s, t)| Thermal { t, ..*s })
                .collect();
            solved_walls = walls_at(&walls, &tb);
            particles.thermal = &solved;
            particles.walls = &solved_walls;
        }
        // f32 enthalpy: its last bit, on top of the tolerance
        let worst_of = |h0: &[f32], h1: &[f32], rate: &[f64]| {
            let expect: Vec<f64> = rate.iter().map(|r| r * report.dt).collect();
            let largest = expect.iter().fold(0.0f64, |m, e| m.max(e.abs()));
            let mut worst = 0.0f64;
            for ((&a, &b), &e) in h0.iter().zip(h1).zip(&expect) {
                let ulp = (a.abs() as f64).max(1.0) * f32::EPSILON as f64;
                worst = worst.max(((b as f64 - a as f64 - e).abs() - ulp) / largest);
            }
            (worst, largest)
        };
        let (worst, largest) = worst_of(
            before.values("enthalpy"),
            after.values("enthalpy"),
            &conduction(&particles, &kernel),
        );
        assert!(
            largest > 100.0,
            "{case}: the step changes h by {largest} J/kg only"
        );
        eprintln!("{case}, {iterations} iterations: GPU vs CPU {worst:e} of the largest change");
        assert!(
            worst < limit,
            "{case} ({overrides:?}): GPU vs CPU enthalpy change {worst:e} of the largest"
        );
        if conducting {
            let (worst, largest) = worst_of(&bh0, &bh1, &wall_conduction(&particles, &kernel));
            eprintln!("{case}: walls GPU vs CPU {worst:e} of the largest change {largest} J/kg");
            assert!(
                largest > 100.0,
                "{case}: walls change by {largest} J/kg only"
            );
            assert!(worst < limit, "{case}: walls GPU vs CPU {worst:e}");
            // the walls' temperature written back follows their table
            for (s, &h) in bstate1
                .iter()
                .zip(&bh1)
                .filter(|(s, _)| s[3] as u32 & 1 == 1)
            {
                let t = th.tables[s[3] as usize >> 1].state(h as f64)[0];
                assert!((s[0] as f64 - t).abs() < 1e-3, "wall {} vs {t}", s[0]);
            }
        }
        // the temperature written back follows the table
        for i in 0..x.len() {
            let t = table.state(after.values("enthalpy")[i] as f64)[0];
            assert!(
                (after.values("temperature")[i] as f64 - t).abs() < 1e-3,
                "{} vs {t}",
                after.values("temperature")[i]
            );
        }
    }
}

/// Viscosity (Monaghan 2005) on the GPU against the CPU reference, in 2D and 3D: two blocks in
/// shear (different velocities), with one nu, and with [heat] and mu(T) from a table (the
/// blocks at 320 K and 380 K: mu 0.42 and 0.18 Pa s, the pair mean of nu). The acceleration
/// within 1e-4 of the largest.
#[test]
fn viscosity_follows_the_temperature_table() {
    let Some(ctx) = common::gpu() else { return };
    for dim in [2u32, 3] {
        let heated = Case::new(dim, 0.01, 1.0)
            .domain(&[-0.1, -0.1, -0.1], &[0.3, 0.25, 0.2])
            .table("heat", "")
            .table("viscosity", "method = \"monaghan2005\"")
            .table(
                "materials.melt",
                "density = 1000.0\nheat_capacity = 1000.0\nconductivity = 1.0\n\
                 viscosity = [[300.0, 0.5], [400.0, 0.1]]",
            )
            .fluid_box(&[0.0, 0.0, 0.0], &[0.1, 0.1, 0.08])
            .line("material = \"melt\"\ntemperature = 320.0")
            .vector("velocity", &[0.1, 0.0, 0.0])
            .fluid_box(&[0.1, 0.0, 0.0], &[0.2, 0.1, 0.08])
            .line("material = \"melt\"\ntemperature = 380.0")
            .vector("velocity", &[0.0, -0.1, 0.05]);
        let constant = heated.clone().without_heat().replace(
            "viscosity = [[300.0, 0.5], [400.0, 0.1]]",
            "viscosity = 0.25",
        );
        for (name, case) in [("one nu", constant), ("mu(T)", heated)] {
            let file = case.file(&format!("visc{dim}"));
            let setup = scene::load(&file, &[]).unwrap();
            let method = setup.schedule.method("viscosity.monaghan2005").unwrap();
            assert_eq!(method.describe().contains("mu(T)"), name == "mu(T)");
            let mut sim = Simulation::new(&ctx, &setup).unwrap();
            sim.prepare().unwrap();
            // the step's viscosity for the current state: sort, lists, density, the forces
            sim.evaluate(&[Slot::Factor, Slot::Forces]).unwrap();
            let accel: Vec<[f32; 4]> = sim.read_by_id(state::ACCEL).unwrap();
            let f = sim.read_frame(false).unwrap();
            let x: Vec<DVec3> = f.pos.iter().map(|p| d3(p)).collect();
            let vel: Vec<DVec3> = f
                .values("velocity")
                .chunks_exact(3)
                .map(|v| d3(&[v[0], v[1], v[2]]))
                .collect();
            let rho: Vec<f64> = f.values("density").iter().map(|&r| r as f64).collect();
            let nu: Vec<f64> = match &setup.thermal {
                Some(th) => f
                    .values("enthalpy")
                    .iter()
                    .map(|&h| th.tables[0].viscosity_at(h as f64) / setup.rest_density)
                    .collect(),
                None => vec![0.25 / setup.rest_density; x.len()],
            };
            if name == "mu(T)" {
                let (lo, hi) = nu
                    .iter()
                    .fold((f64::MAX, 0.0f64), |(a, b), &n| (a.min(n), b.max(n)));
                assert!(
                    (lo - 1.8e-4).abs() < 1e-9 && (hi - 4.2e-4).abs() < 1e-9,
                    "nu {lo}..{hi}"
                );
            }
            let kernel = Kernel::new(setup.h, dim);
            let expect =
                smelt::cpu::viscosity::monaghan2005(&x, &vel, &rho, &nu, setup.mass, &kernel, dim);
            let largest = expect.iter().fold(0.0f64, |m, a| m.max(a.length()));
            let worst = expect
                .iter()
                .zip(&accel)
                .map(|(e, a)| (*e - d3(a)).length())
                .fold(0.0f64, f64::max)
                / largest;
            eprintln!("{dim}D {name}: GPU vs CPU {worst:e} of the largest acceleration {largest:.3e} m/s^2");
            assert!(largest > 1e-3, "{dim}D {name}: no shear ({largest})");
            assert!(worst < 1e-4, "{dim}D {name}: GPU vs CPU {worst:e}");
        }
    }
}
