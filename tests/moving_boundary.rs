//! Moving boundary bodies (`[[boundary]] motion`): each particle where the closed form puts it,
//! the boundary grid re-sorted so that the neighbour lists find it, a sliding lid that drags
//! the fluid as the Couette series says, and a run with a turning paddle that resumes bitwise.

mod common;

use common::case::Case;
use common::d3;
use glam::DVec3;
use smelt::cpu::neighbours::brute_force;
use smelt::scene::{self, nearest_image};
use smelt::sim::boundary::{akinci2012, rigid_motion};
use smelt::sim::{grid, state, Simulation};
use std::collections::HashMap;

/// A block in a tank with a plate that slides and turns beside it: in 2D and 3D, and in 2D
/// in a domain periodic along x where a sliding floor runs round the period. After 30 steps
/// every moving particle is within 1e-6 m of c(t) + R(w t) (x0 - c) (wrapped into the domain)
/// and moves at v + w x (x - c(t)) within 1e-5 m/s, every static one is where it started,
/// each keeps its Akinci volume, and the boundary neighbours of every fluid particle are the
/// brute-force set of the moved boundary.
#[test]
fn moving_bodies_follow_their_closed_form_and_the_grid_finds_them() {
    let Some(ctx) = common::gpu() else { return };
    for (dim, periodic) in [(2u32, false), (3, false), (2, true)] {
        let mut case = Case::new(dim, 0.01, 0.5);
        case = if periodic {
            case.domain(&[0.0, -0.1, -0.1], &[0.4, 0.5, 0.5])
                .line("periodic = [\"x\"]")
                .fluid_box(&[0.0, 0.0, 0.0], &[0.4, 0.1, 0.1])
                .boundary_plane(&[0.2, 0.0, 0.05], &[0.0, 1.0, 0.0], &[0.4, 0.1])
                .line("motion = { velocity = [0.6, 0.0] }")
        } else {
            let v = case.point(&[0.05, 0.1, -0.05]);
            let w = if dim == 3 { "[0.3, 2.0, 1.0]" } else { "[2.0]" };
            case.domain(&[-0.1; 3], &[0.6; 3])
                .fluid_box(&[0.0; 3], &[0.2, 0.2, 0.2])
                .boundary_box(&[0.0; 3], &[0.5; 3])
                .boundary_plane(&[0.215, 0.1, 0.1], &[-1.0, 0.0, 0.0], &[0.1, 0.1])
                .line(&format!(
                    "motion = {{ velocity = {v}, angular_velocity = {w} }}"
                ))
        };
        let file = case.file(&format!("moving{dim}{periodic}"));
        let setup = scene::load(&file, &[]).unwrap();
        let motion = setup.boundary_motions[0].clone();
        let mut sim = Simulation::new(&ctx, &setup).unwrap();
        sim.prepare().unwrap();
        let key = |p: &[f32; 4]| [p[0].to_bits(), p[1].to_bits(), p[2].to_bits()];
        let rest0: Vec<[f32; 4]> = sim.read_field(rigid_motion::REST).unwrap();
        let pos0: Vec<[f32; 4]> = sim.read_field(akinci2012::POS).unwrap();
        let volume: HashMap<[u32; 3], f32> = rest0
            .iter()
            .zip(&pos0)
            .map(|(r, p)| (key(r), p[3]))
            .collect();
        for _ in 0..30 {
            sim.step().unwrap();
        }
        let t = sim.time;
        let rest: Vec<[f32; 4]> = sim.read_field(rigid_motion::REST).unwrap();
        let pos: Vec<[f32; 4]> = sim.read_field(akinci2012::POS).unwrap();
        let vel: Vec<[f32; 4]> = sim.read_field(akinci2012::VEL).unwrap();
        let period = setup.period();
        let (mut moved, mut largest) = (0, 0.0f64);
        for ((r, p), v) in rest.iter().zip(&pos).zip(&vel) {
            assert_eq!(volume[&key(r)], p[3], "{dim}D: a particle's volume changed");
            let x0 = d3(r);
            let (want_x, want_v) = match r[3] as u32 {
                0 => (x0, DVec3::ZERO),
                _ => {
                    moved += 1;
                    (motion.position(x0, t), motion.velocity_of(x0, t))
                }
            };
            let e = nearest_image(d3(p) - want_x, period).length();
            largest = largest.max((d3(p) - x0).length());
            assert!(
                e < 1e-6,
                "{dim}D: particle at {} instead of {want_x}",
                d3(p)
            );
            assert!(
                (0..dim as usize).all(|a| p[a] as f64 >= setup.domain_min[a] - 1e-6
                    && p[a] as f64 <= setup.domain_max[a] + 1e-6),
                "{dim}D: particle outside the domain at {}",
                d3(p)
            );
            assert!(
                (d3(v) - want_v).length() < 1e-5,
                "{dim}D: velocity {} instead of {want_v}",
                d3(v)
            );
        }
        assert!(
            moved >= 5 && largest > 0.01,
            "{dim}D: {moved} particles moved, up to {largest} m"
        );
        // the lists of the moved boundary
        sim.evaluate(&[]).unwrap();
        let cap = (sim.fields.field(grid::NBRS).stride / 4) as usize;
        let x: Vec<[f32; 4]> = sim.read_field(state::POS).unwrap();
        let nbrs: Vec<u32> = sim.read_field(grid::NBRS).unwrap();
        let counts: Vec<u32> = sim.read_field(grid::NBR_COUNT).unwrap();
        let bpos: Vec<[f32; 4]> = sim.read_field(akinci2012::POS).unwrap();
        let f = |v: &[[f32; 4]]| v.iter().map(|p| [p[0], p[1], p[2]]).collect::<Vec<_>>();
        let want = brute_force(
            &f(&x),
            &f(&bpos),
            setup.h as f32,
            false,
            period.as_vec3().to_array(),
        );
        let mut near_moving = 0;
        for (slot, want) in want.iter().enumerate() {
            let nb = (counts[slot] >> 16) as usize;
            let mut got: Vec<u32> = nbrs[(slot + 1) * cap - nb..(slot + 1) * cap].to_vec();
            got.sort();
            assert_eq!(&got, want, "{dim}D: boundary neighbours of slot {slot}");
            near_moving += got.iter().any(|&b| rest[b as usize][3] > 0.0) as u32;
        }
        assert!(near_moving > 5, "{dim}D: the moving body touches no fluid");
    }
}

/// scenes/validation/couette_2d.toml at 20 particles across the gap (Morris 1997's Laplacian,
/// the lid sliding at 2.5e-5 m/s): the velocity over the first 0.3 s within 2 % (L2 over every
/// frame) of the Couette series; measured 0.7 % over 1 s (docs/validation.md).
#[test]
fn a_sliding_lid_drags_the_fluid_as_couette_says() {
    let Some(ctx) = common::gpu() else { return };
    let file = common::repo_file("scenes/validation/couette_2d.toml");
    let overrides = [
        "particle_radius=2.5e-5".to_string(),
        "end_time=0.3".to_string(),
        "viscosity.operator=\"morris1997\"".to_string(),
    ];
    let setup = scene::load(&file, &overrides).unwrap();
    let (out, _) = common::run_to_end(&ctx, &setup, "couette");
    let frames = smelt::bench::accuracy::timed_frames(&out, &["velocity"]).unwrap();
    assert!(frames.len() > 5);
    let error = smelt::bench::reference::couette_error(&setup, &frames).unwrap();
    eprintln!("Couette: L2 {error:.4}");
    assert!(error < 0.02, "Couette L2 error {error}");
}

/// A paddle turning into a tank of water (2D, 0.4 s at 3 rad/s): stopped at step 40 and
/// resumed from the checkpoint before it, every simulated column of stats.csv is bitwise the
/// same as the uninterrupted run's (the boundary's order, positions and velocities are in the
/// checkpoint), and each frame has the boundary where it was (boundary_NNNNN.vtp,
/// boundary.pvd): the paddle lies along x in the first and, turned by 1.2 rad, nearer y in
/// the last.
#[test]
fn a_run_with_a_moving_body_resumes_bitwise() {
    let Some(ctx) = common::gpu() else { return };
    let file = Case::new(2, 0.01, 0.4)
        .domain(&[-0.1; 3], &[0.6; 3])
        .fluid_box(&[0.0; 3], &[0.5, 0.15, 0.0])
        .boundary_box(&[0.0; 3], &[0.5; 3])
        .boundary_plane(&[0.25, 0.2, 0.0], &[0.0, 1.0, 0.0], &[0.12])
        .line("motion = { angular_velocity = [3.0] }")
        .table("output", "interval = 0.05")
        .file("paddle");
    let setup = scene::load(&file, &[]).unwrap();
    let (full, _) = common::run_to_end(&ctx, &setup, "paddle-full");
    let rows = |dir: &std::path::Path| -> Vec<String> {
        std::fs::read_to_string(dir.join("stats.csv"))
            .unwrap()
            .lines()
            .map(String::from)
            .collect()
    };
    let a = rows(&full);
    let wall = a[0].split(',').position(|h| h == "wall_ms").unwrap();
    let stop: f64 = a[40].split(',').nth(1).unwrap().parse().unwrap();
    let part = common::temp_dir("paddle-part");
    common::stop_and_resume(&ctx, &setup, &part, stop, None);
    let b = rows(&part);
    assert_eq!(a.len(), b.len(), "same number of steps");
    let simulated = |row: &str| -> Vec<String> {
        row.split(',')
            .enumerate()
            .filter(|(k, _)| *k != wall)
            .map(|(_, v)| v.to_string())
            .collect()
    };
    for (ra, rb) in a.iter().zip(&b).skip(1) {
        assert_eq!(simulated(ra), simulated(rb), "resumed run differs: {rb}");
    }
    let frames = full.join("frames");
    let collection = smelt::output::vtk::read_collection(&frames.join("boundary.pvd")).unwrap();
    assert_eq!(collection.len(), 9, "{collection:?}");
    // the paddle's spread along x over its spread along y (its particles: within 7 cm of
    // its centre, the tank's walls farther)
    let spread = |k: usize| {
        let file = frames.join(&collection[k].1);
        let (points, _) = smelt::output::vtk::read_frame(&file, "volume").unwrap();
        let (mut sx, mut sy) = (0.0, 0.0);
        for p in &points {
            let d = d3(p) - DVec3::new(0.25, 0.2, 0.0);
            if d.length() < 0.07 {
                sx += d.x * d.x;
                sy += d.y * d.y;
            }
        }
        sx / sy
    };
    let (first, last) = (spread(0), spread(8));
    assert!(
        first > 5.0 && last < 1.0,
        "spread x / y {first} then {last}"
    );
}
