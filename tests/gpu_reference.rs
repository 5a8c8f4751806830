//! GPU stages against their scalar CPU references (src/cpu/), on seeded random or lattice input.

mod common;

use common::case::Case;
use glam::DVec3;
use smelt::cpu::{akinci2012::boundary_volumes, dfsph, kernel::Kernel, neighbours::brute_force};
use smelt::scene;
use smelt::sim::Simulation;

/// Small deterministic generator (xorshift64*), so the tests need no extra crate.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545F4914F6CDD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Components uniform in [-0.5, 0.5) m/s (z = 0 in 2D).
fn random_velocities(v: &mut [DVec3], rng: &mut Rng, dim: u32) {
    for v in v {
        *v = DVec3::new(
            rng.next() - 0.5,
            rng.next() - 0.5,
            if dim == 3 { rng.next() - 0.5 } else { 0.0 },
        );
    }
}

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
/// particles exactly on cell faces, in 2D and 3D.
#[test]
fn grid_neighbours_match_brute_force() {
    let Some(ctx) = common::gpu() else { return };
    for dim in [2u32, 3] {
        let file = lattice_scene(dim).file(&format!("nbrs{dim}"));
        let mut setup = scene::load(&file, &["neighbours.capacity=200".into()]).unwrap();
        let mut rng = Rng(0x9E3779B97F4A7C15 ^ dim as u64);
        let h = setup.h;
        let n = if dim == 3 { 1500 } else { 400 };
        let mut pts = Vec::new();
        for k in 0..n {
            let mut p = DVec3::new(
                rng.next(),
                rng.next(),
                if dim == 3 { rng.next() } else { 0.0 },
            ) * 0.5;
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
        let n = sim.fluid.n as u64;
        let cap = sim.lists.capacity as usize;
        let ids: Vec<u32> = sim.read_buffer(&sim.fluid.ids.main.clone(), n * 4).unwrap();
        let nbrs: Vec<u32> = sim
            .read_buffer(&sim.lists.nbrs.clone(), n * cap as u64 * 4)
            .unwrap();
        let counts: Vec<u32> = sim
            .read_buffer(&sim.lists.nbr_count.clone(), n * 4)
            .unwrap();
        let bpos: Vec<[f32; 4]> = sim
            .read_buffer(&sim.boundary.pos.clone(), sim.boundary.n as u64 * 16)
            .unwrap();
        let f32pts: Vec<[f32; 3]> = pts
            .iter()
            .map(|p| [p.x as f32, p.y as f32, p.z as f32])
            .collect();
        let bpts: Vec<[f32; 3]> = bpos.iter().map(|b| [b[0], b[1], b[2]]).collect();
        let want_f = brute_force(&f32pts, &f32pts, h as f32, true);
        let want_b = brute_force(&f32pts, &bpts, h as f32, false);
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
                "{dim}D fluid neighbours of particle {id}"
            );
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
    }
}

/// Boundary volumes, density, DFSPH factor, divergence and the boundary gradient sum against
/// src/cpu on a fluid block in a box, with a random velocity field: relative error < 1e-5.
/// Also with pressure.boundary_volume_scale = 6, where the CPU side takes 6 V_b as the
/// boundary volumes and the GPU must still store V_b itself.
#[test]
fn density_and_factor_match_cpu_reference() {
    let Some(ctx) = common::gpu() else { return };
    for (dim, gamma) in [(2u32, 1.0), (3, 1.0), (2, 6.0), (3, 6.0)] {
        let file = lattice_scene(dim).file(&format!("factor{dim}"));
        let mut setup =
            scene::load(&file, &[format!("pressure.boundary_volume_scale={gamma}")]).unwrap();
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
        sim.prepare().unwrap();
        let n = sim.fluid.n as u64;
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
        let bpos: Vec<[f32; 4]> = sim
            .read_buffer(&sim.boundary.pos.clone(), sim.boundary.n as u64 * 16)
            .unwrap();
        let bx: Vec<DVec3> = bpos
            .iter()
            .map(|b| DVec3::new(b[0] as f64, b[1] as f64, b[2] as f64))
            .collect();
        let bvol = boundary_volumes(&bx, &kernel);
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
                mass: setup.mass,
                rho0: setup.rest_density,
            },
            &kernel,
        );
        let ids: Vec<u32> = sim.read_buffer(&sim.fluid.ids.main.clone(), n * 4).unwrap();
        let rho: Vec<f32> = sim.read_buffer(&sim.fluid.rho.clone(), n * 4).unwrap();
        // (alpha_i, divergence-free source -D_i) per particle
        let alpha_source: Vec<[f32; 2]> = sim
            .read_buffer(&sim.fluid.alpha_source.clone(), n * 8)
            .unwrap();
        let alpha: Vec<f32> = alpha_source.iter().map(|a| a[0]).collect();
        let source: Vec<f32> = alpha_source.iter().map(|a| a[1]).collect();
        let bgrad: Vec<[f32; 4]> = sim
            .read_buffer(&sim.fluid.boundary_grad.clone(), n * 16)
            .unwrap();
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
        let n = sim.fluid.n as u64;
        // random kappa by particle id, written in slot order (kappa_v too, the warm start's base)
        let ids: Vec<u32> = sim.read_buffer(&sim.fluid.ids.main.clone(), n * 4).unwrap();
        let by_id: Vec<f32> = (0..n).map(|_| (rng.next() * 40.0) as f32).collect();
        let kappa: Vec<f32> = ids.iter().map(|&id| by_id[id as usize]).collect();
        for buffer in [&sim.fluid.kappa.main, &sim.fluid.kappa_v.main] {
            ctx.queue
                .write_buffer(buffer, 0, bytemuck::cast_slice(&kappa));
        }
        let gpu = sim.boundary_force_now().unwrap().expect("force probes");
        // the state the passes used: kappa by slot, kappa_v from the factor pass's warm start
        let ids: Vec<u32> = sim.read_buffer(&sim.fluid.ids.main.clone(), n * 4).unwrap();
        let kd: Vec<f32> = sim
            .read_buffer(&sim.fluid.kappa.main.clone(), n * 4)
            .unwrap();
        let kv: Vec<f32> = sim
            .read_buffer(&sim.fluid.kappa_v.main.clone(), n * 4)
            .unwrap();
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
