//! Heat validation: conduction (semi-infinite, two materials, a body on a conducting wall),
//! melting (Stefan) and the heat sources and surface losses against their analytic values; the
//! enthalpy an insulated body keeps, and solid particles held still.

mod common;

use common::case::{two_blocks, Case, CONDUCTING_WALL, INSULATED};
use smelt::bench::reference;
use smelt::scene;
use smelt::sim::thermal::{self, enthalpy};
use smelt::sim::{boundary::akinci2012, state, Simulation};

/// Steps `sim` until its time reaches `end` (s); (the time reached, the steps taken).
fn step_until(sim: &mut Simulation, end: f64) -> (f64, u64) {
    let (mut time, mut steps) = (0.0, 0);
    while time < end - 1e-9 {
        time = sim.step().unwrap().time;
        steps += 1;
    }
    (time, steps)
}

/// Insulated walls, no source: the total enthalpy sum m h stays constant over 1000 steps to
/// float round-off (the pairwise term is conservative), while heat flows; explicit, and
/// implicit at a loose tolerance and ten times the step (the final update is the same
/// conservative flux, whatever the residual). The same with conducting walls (two layers, at
/// 400 K) exchanging heat with the blocks, their heat sum rho_b V_b h_b included.
#[test]
fn insulated_body_conserves_enthalpy() {
    let Some(ctx) = common::gpu() else { return };
    let implicit = [
        "heat.solver=\"implicit\"",
        "heat.tolerance=0.5",
        "time.dt_initial=0.8",
    ]
    .map(String::from)
    .to_vec();
    for (wall, overrides) in [
        (INSULATED, vec![]),
        (INSULATED, implicit.clone()),
        (CONDUCTING_WALL, vec![]),
        (CONDUCTING_WALL, implicit),
    ] {
        let file = two_blocks(2, wall, "conductor").file("heat-energy");
        let setup = scene::load(&file, &overrides).unwrap();
        let th = setup.thermal.as_ref().unwrap();
        let mut sim = Simulation::new(&ctx, &setup).unwrap();
        sim.prepare().unwrap();
        let bpos: Vec<[f32; 4]> = sim.read_field(akinci2012::POS).unwrap();
        let state: Vec<[f32; 4]> = sim.read_field(enthalpy::WALL_THERMAL).unwrap();
        // per wall particle: rho_b V_b, 0 unless it conducts
        let wall_mass: Vec<f64> = bpos
            .iter()
            .zip(&state)
            .map(|(p, s)| {
                let conducts = s[3] as u32 & 1 == 1;
                let m = s[3] as usize >> 1;
                if conducts {
                    th.densities[m] * p[3] as f64
                } else {
                    0.0
                }
            })
            .collect();
        let total = |sim: &mut Simulation| {
            let f = sim.read_frame(false).unwrap();
            let h: Vec<f32> = sim.read_field(enthalpy::WALL_ENTHALPY).unwrap();
            let fluid = f.values("enthalpy").iter().map(|&h| h as f64).sum::<f64>() * setup.mass;
            let walls = h
                .iter()
                .zip(&wall_mass)
                .map(|(&h, m)| h as f64 * m)
                .sum::<f64>();
            (fluid + walls, walls, f)
        };
        let (e0, w0, start) = total(&mut sim);
        let mut last = None;
        for _ in 0..1000 {
            last = Some(sim.step().unwrap());
        }
        let (e1, w1, end) = total(&mut sim);
        // the step's statistics (stats.csv) sum the same heat, the walls' apart
        let last = last.unwrap();
        let fluid_stat = last.column("enthalpy_J").unwrap();
        let walls_stat = last.column("wall_enthalpy_J");
        assert_eq!(walls_stat.is_some(), !wall.is_empty());
        let walls_stat = walls_stat.unwrap_or(0.0);
        assert!(
            ((fluid_stat + walls_stat) - e1).abs() < 1e-5 * e1.abs()
                && (walls_stat - w1).abs() <= 1e-5 * e1.abs(),
            "stats {fluid_stat} + {walls_stat} J against {e1} J (walls {w1} J)"
        );
        let spread = |f: &smelt::sim::FrameData| {
            let t = f.values("temperature");
            t.iter().copied().fold(f32::MIN, f32::max) - t.iter().copied().fold(f32::MAX, f32::min)
        };
        let case = format!(
            "{} walls {overrides:?}",
            if wall.is_empty() {
                "insulated"
            } else {
                "conducting"
            }
        );
        if wall.is_empty() {
            assert!(
                spread(&end) < 0.9 * spread(&start),
                "{case}: heat did not flow: spread {} K -> {} K",
                spread(&start),
                spread(&end)
            );
        } else {
            // the warmer walls gave heat to the blocks
            assert!(w1 < w0 - 0.01 * w0.abs(), "{case}: walls {w0} J -> {w1} J");
        }
        let rel = (e1 - e0).abs() / e0.abs();
        eprintln!(
            "{case}: total enthalpy {e0} J -> {e1} J ({rel:e} relative), walls {w0} J -> {w1} J"
        );
        assert!(
            rel < 1e-5,
            "{case}: total enthalpy {e0} J -> {e1} J ({rel:e} relative)"
        );
    }
}

/// ../shared/VALIDATION.md: a body at T_i against a face held at T_s,
/// T = T_i + (T_s - T_i) erfc(x / (2 sqrt(alpha t))), about 1 %, for both solvers
/// (scenes/validation/semi_infinite_conduction_2d.toml: the face a body of particles held at
/// T_s, x < 0; 2D, the middle rows of a 16-row strip). The explicit solver runs at its default
/// step (alpha dt / (2R)^2 = 0.1, 1001 steps), the implicit one at dt = 1 s (alpha dt / (2R)^2
/// = 1, ten times the explicit step, 101 steps). Particles carry temperatures at their centres,
/// so the surface where T = T_s is the centre line of the outermost held particles, x = -R
/// (from x = 0 the explicit error would be 2.8 %: the solution shifted by R).
#[test]
fn semi_infinite_conduction_matches_erfc() {
    let Some(ctx) = common::gpu() else { return };
    let file = common::repo_file("scenes/validation/semi_infinite_conduction_2d.toml");
    for (solver, limit) in [("explicit", 0.001), ("implicit", 0.01)] {
        let setup = scene::load(&file, &[format!("heat.solver=\"{solver}\"")]).unwrap();
        let mut sim = Simulation::new(&ctx, &setup).unwrap();
        sim.prepare().unwrap();
        let (time, steps) = step_until(&mut sim, 100.0);
        let f = sim.read_frame(false).unwrap();
        let worst = reference::semi_infinite_error(&setup, &f, time).unwrap();
        eprintln!(
            "{solver}: t = {time} s in {steps} steps, worst error {:.3} % of T_s - T_i",
            100.0 * worst
        );
        assert!(
            worst < limit,
            "{solver}: worst error {:.3} % of T_s - T_i (limit {} %)",
            100.0 * worst,
            100.0 * limit
        );
    }
}

/// ../shared/VALIDATION.md: the one-phase Stefan problem at St = 1, interface
/// s(t) = 2 lambda_s sqrt(alpha t) with lambda_s = 0.6201, within 1-3 %, for both solvers
/// (scenes/validation/stefan_2d.toml; the interface where the liquid fraction crosses 1/2 on
/// the middle rows, measured from the held face's surface at x = -R).
#[test]
fn stefan_interface_matches_the_analytic_solution() {
    let Some(ctx) = common::gpu() else { return };
    let file = common::repo_file("scenes/validation/stefan_2d.toml");
    let exact = |t: f64| 2.0 * 0.6201 * (1e-6 * t).sqrt();
    for solver in ["explicit", "implicit"] {
        let setup = scene::load(&file, &[format!("heat.solver=\"{solver}\"")]).unwrap();
        let mut sim = Simulation::new(&ctx, &setup).unwrap();
        sim.prepare().unwrap();
        let (time, _) = step_until(&mut sim, 100.0);
        let f = sim.read_frame(false).unwrap();
        let err = reference::stefan_error(&setup, &f, time).unwrap();
        // the scene's melt-front probe: the interpolated liquid fraction's crossing of 1/2
        let probe = smelt::output::probes::evaluate(&setup, &f)[0];
        let probe_err = probe / exact(time) - 1.0;
        eprintln!(
            "{solver}: interface {:.2} % off, melt_front probe {:.3} mm ({:+.2} %)",
            100.0 * err,
            1e3 * probe,
            100.0 * probe_err
        );
        assert!(err < 0.03, "{solver}: interface {:.2} % off", 100.0 * err);
        assert!(
            probe_err.abs() < 0.03,
            "{solver}: probe {:+.2} % off",
            100.0 * probe_err
        );
    }
}

/// Two materials in contact (harmonic mean of the conductivities, a table each): semi-infinite
/// bodies at T_1 = 400 K (lambda 1, alpha 1e-6) and T_2 = 300 K (lambda 4, alpha 4e-6) touch at
/// x = 0; the contact temperature is T_c = (e_1 T_1 + e_2 T_2) / (e_1 + e_2), e = sqrt(lambda rho
/// cp), and each side is T_c + (T_k - T_c) erf(|x| / (2 sqrt(alpha_k t))). Within 1 % of
/// T_1 - T_2 on the middle rows after 100 s, both solvers (R = 1 mm).
#[test]
fn two_materials_in_contact_match_the_analytic_solution() {
    let Some(ctx) = common::gpu() else { return };
    let file = Case::new(2, 0.001, 100.0)
        .domain(&[-0.06, -0.01], &[0.11, 0.04])
        .table("flow", "enabled = false")
        .table("heat", "")
        .table("time", "dt_max = 0.5")
        .table(
            "materials.a",
            "density = 1000.0\nheat_capacity = 1000.0\nconductivity = 1.0",
        )
        .table(
            "materials.b",
            "density = 1000.0\nheat_capacity = 1000.0\nconductivity = 4.0",
        )
        .fluid_box(&[-0.05, 0.0], &[0.0, 0.032])
        .line("material = \"a\"\ntemperature = 400.0")
        .fluid_box(&[0.0, 0.0], &[0.1, 0.032])
        .line("material = \"b\"\ntemperature = 300.0")
        .file("heat-contact");
    let (t1, t2) = (400.0, 300.0);
    let (e1, e2) = (1e3, 2e3);
    let tc = (e1 * t1 + e2 * t2) / (e1 + e2);
    for solver in ["explicit", "implicit"] {
        let setup = scene::load(&file, &[format!("heat.solver=\"{solver}\"")]).unwrap();
        assert_eq!(setup.thermal.as_ref().unwrap().tables.len(), 2);
        let mut sim = Simulation::new(&ctx, &setup).unwrap();
        sim.prepare().unwrap();
        let (time, _) = step_until(&mut sim, 100.0);
        let f = sim.read_frame(false).unwrap();
        let mut worst = 0.0f64;
        for (p, &t) in f.pos.iter().zip(f.values("temperature")) {
            let (x, y) = (p[0] as f64, p[1] as f64);
            if !(0.012..0.020).contains(&y) {
                continue;
            }
            let (tk, alpha) = if x < 0.0 { (t1, 1e-6) } else { (t2, 4e-6) };
            let exact =
                tc + (tk - tc) * (1.0 - reference::erfc(x.abs() / (2.0 * (alpha * time).sqrt())));
            worst = worst.max((t as f64 - exact).abs() / (t1 - t2));
        }
        eprintln!(
            "{solver}: worst error {:.3} % of T_1 - T_2 (T_c = {tc:.2} K)",
            100.0 * worst
        );
        assert!(worst < 0.01, "{solver}: worst error {:.3} %", 100.0 * worst);
    }
}

/// A body on a conducting wall (scenes/validation/wall_contact_2d.toml): a fluid block
/// (T_1 = 400 K, lambda 1, alpha 1e-6) on a wall of 40 particle layers (T_2 = 300 K, lambda 4,
/// alpha 4e-6), both semi-infinite over the 100 s run, against the contact solution
/// (reference::wall_contact_error). Within 1 % of T_1 - T_2 in the middle columns, fluid and
/// wall, both solvers (R = 1 mm).
#[test]
fn body_on_a_conducting_wall_matches_the_contact_solution() {
    let Some(ctx) = common::gpu() else { return };
    let file = common::repo_file("scenes/validation/wall_contact_2d.toml");
    for solver in ["explicit", "implicit"] {
        let setup = scene::load(&file, &[format!("heat.solver=\"{solver}\"")]).unwrap();
        let mut sim = Simulation::new(&ctx, &setup).unwrap();
        sim.prepare().unwrap();
        let bpos: Vec<[f32; 4]> = sim.read_field(akinci2012::POS).unwrap();
        let (time, _) = step_until(&mut sim, 100.0);
        let f = sim.read_frame(false).unwrap();
        let s: Vec<[f32; 4]> = sim.read_field(enthalpy::WALL_THERMAL).unwrap();
        let walls = reference::WallFrame {
            pos: bpos.iter().map(|p| [p[0], p[1], p[2]]).collect(),
            temperature: s.iter().map(|s| s[0]).collect(),
            conducts: s.iter().map(|s| (s[3] as u32 & 1) as f32).collect(),
        };
        assert_eq!(walls.conducts.iter().filter(|&&c| c > 0.0).count(), 40 * 51);
        let (fluid, wall) = reference::wall_contact_error(&setup, &f, &walls, time).unwrap();
        eprintln!(
            "{solver}: worst error {:.3} % (fluid), {:.3} % (wall) of T_1 - T_2",
            100.0 * fluid,
            100.0 * wall
        );
        assert!(
            fluid < 0.01 && wall < 0.01,
            "{solver}: worst errors {fluid}, {wall}"
        );
        assert!(fluid > 0.0 && wall > 0.0, "{solver}: nothing compared");
    }
}

/// The freezing surrogate: a block of 316L below its solidus stays where it is under gravity,
/// a liquid one beside it (apart by more than h: no heat exchange) falls.
#[test]
fn frozen_particles_are_held_still() {
    let Some(ctx) = common::gpu() else { return };
    let file = Case::new(2, 0.005, 0.2)
        .domain(&[-0.05, -0.05], &[0.45, 0.45])
        .table("heat", "")
        .fluid_box(&[0.02, 0.2], &[0.12, 0.3])
        .line("name = \"solid\"\nmaterial = \"316L\"\ntemperature = 1500.0")
        .fluid_box(&[0.22, 0.2], &[0.32, 0.3])
        .line("name = \"liquid\"\nmaterial = \"316L\"\ntemperature = 1750.0")
        .boundary_box(&[0.0, 0.0], &[0.4, 0.4])
        .file("heat-freeze");
    let setup = scene::load(&file, &[]).unwrap();
    let mut sim = Simulation::new(&ctx, &setup).unwrap();
    sim.prepare().unwrap();
    let start = sim.read_frame(false).unwrap();
    while sim.time < 0.2 {
        sim.step().unwrap();
    }
    let end = sim.read_frame(false).unwrap();
    let solid = setup.bodies.iter().find(|b| b.name == "solid").unwrap();
    let liquid = setup.bodies.iter().find(|b| b.name == "liquid").unwrap();
    for i in solid.start as usize..solid.end as usize {
        assert_eq!(end.values("liquid_fraction")[i], 0.0);
        assert_eq!(start.pos[i], end.pos[i], "frozen particle {i} moved");
    }
    // free fall over 0.2 s: 0.196 m, less once it lands; the block is 0.2 m up
    let drop = |i: usize| start.pos[i][1] - end.pos[i][1];
    let mean = (liquid.start as usize..liquid.end as usize)
        .map(drop)
        .sum::<f32>()
        / (liquid.end - liquid.start) as f32;
    assert!(mean > 0.1, "the liquid block fell only {mean} m");
}

/// A slab for the source tests: `dim`, R = 0.5 mm, no flow, its top at y = 0.01 m.
fn slab(dim: u32) -> Case {
    // the slab's corners, then the domain's
    let (min, max, dmin, dmax): (&[f64], &[f64], &[f64], &[f64]) = if dim == 3 {
        (
            &[-0.01, 0.0, -0.01],
            &[0.01, 0.01, 0.01],
            &[-0.02, -0.01, -0.02],
            &[0.02, 0.02, 0.02],
        )
    } else {
        (&[-0.02, 0.0], &[0.02, 0.01], &[-0.03, -0.01], &[0.03, 0.02])
    };
    Case::new(dim, 0.0005, 1.0)
        .domain(dmin, dmax)
        .table("flow", "enabled = false")
        .table(
            "materials.m",
            "density = 1000.0\nheat_capacity = 1000.0\nconductivity = 1.0",
        )
        .fluid_box(min, max)
        .line("material = \"m\"\ntemperature = 400.0")
}

/// Runs one step and returns (the particles' power, W or W/m; how many are on the surface;
/// the total enthalpy's change over the step divided by dt, W).
fn one_step_power(ctx: &smelt::gpu::GpuContext, case: &Case, name: &str) -> (f64, usize, f64) {
    let file = case.file(name);
    let setup = scene::load(&file, &[]).unwrap();
    let mut sim = Simulation::new(ctx, &setup).unwrap();
    sim.prepare().unwrap();
    let total = |f: &smelt::sim::FrameData| {
        f.values("enthalpy").iter().map(|&h| h as f64).sum::<f64>() * setup.mass
    };
    let e0 = total(&sim.read_frame(false).unwrap());
    let dt = sim.step().unwrap().dt;
    let e1 = total(&sim.read_frame(false).unwrap());
    let power: Vec<[f32; 2]> = sim.read_field(thermal::POWER).unwrap();
    let sum = power.iter().map(|p| p[0] as f64).sum::<f64>();
    let surface = power.iter().filter(|p| p[1] > 0.5).count();
    (sum, surface, (e1 - e0) / dt)
}

/// Heat sources deliver their power: the Gaussian arc flux (2D per metre, 3D) and the Goldak
/// double ellipsoid (3D, centre on the surface) put P into the slab within 1 %, and the
/// enthalpy grows at that rate (conduction moves it, without losing any).
#[test]
fn heat_sources_deliver_their_power() {
    let Some(ctx) = common::gpu() else { return };
    let arc = |dim: u32, position: &[f64], radius: f64| {
        slab(dim)
            .table("heat", "")
            .entry(
                "heat_source",
                &format!(
                    "type = \"gaussian_surface\"\nefficiency = 0.5\nvoltage = 10.0\n\
                     current = 100.0\nradius = {radius}"
                ),
            )
            .vector("position", position)
    };
    let goldak = slab(3).table("heat", "").entry(
        "heat_source",
        "type = \"goldak\"\npower = 500.0\nposition = [0.0, 0.01, 0.0]\n\
         a_front = 0.002\na_rear = 0.004\nb = 0.003\nc = 0.002",
    );
    for (name, case) in [
        ("arc 2D", arc(2, &[0.0, 0.02], 0.003)),
        ("arc 3D", arc(3, &[0.0, 0.02, 0.0], 0.002)),
        ("Goldak", goldak),
    ] {
        let (sum, _, rate) = one_step_power(&ctx, &case, &name.replace(' ', "-"));
        eprintln!("{name}: particles take {sum:.3} W, enthalpy grows at {rate:.3} W (P = 500)");
        assert!((sum / 500.0 - 1.0).abs() < 0.01, "{name}: {sum} W of 500 W");
        assert!(
            (rate / sum - 1.0).abs() < 1e-3,
            "{name}: enthalpy rate {rate} W vs {sum} W"
        );
    }
}

/// A moving arc: the centroid of the power the particles take follows position + velocity t.
#[test]
fn moving_arc_follows_its_path() {
    let Some(ctx) = common::gpu() else { return };
    let file = slab(2)
        .table("heat", "")
        .entry(
            "heat_source",
            "type = \"gaussian_surface\"\nefficiency = 0.5\nvoltage = 10.0\ncurrent = 100.0\n\
             radius = 0.002\nposition = [-0.01, 0.02]\nvelocity = [0.01, 0.0]",
        )
        .file("heat-moving");
    let setup = scene::load(&file, &[]).unwrap();
    let mut sim = Simulation::new(&ctx, &setup).unwrap();
    sim.prepare().unwrap();
    let mut start = 0.0;
    while sim.time < 1.0 {
        start = sim.time;
        sim.step().unwrap();
    }
    let power: Vec<[f32; 2]> = sim.read_field(thermal::POWER).unwrap();
    let frame_pos: Vec<[f32; 4]> = sim.read_field(state::POS).unwrap();
    let (mut num, mut den) = (0.0, 0.0);
    for (p, x) in power.iter().zip(&frame_pos) {
        num += p[0] as f64 * x[0] as f64;
        den += p[0] as f64;
    }
    let centroid = num / den;
    let expect = -0.01 + 0.01 * start;
    assert!(
        (centroid - expect).abs() < 1e-4,
        "power centroid at x = {centroid} m, the arc at {expect} m"
    );
}

/// Convection and radiation at the free surface: every surface particle loses
/// (h_c (T - T_amb) + eps sigma (T^4 - T_amb^4)) (2R)^(d-1), and the surface particles of a 2D
/// block (40 x 10 mm) are its outer ring: 96 of them, 96 mm of its 100 mm perimeter (a corner
/// particle counts once for two faces).
#[test]
fn surface_losses_follow_the_perimeter() {
    let Some(ctx) = common::gpu() else { return };
    let case = slab(2).table(
        "heat",
        "convection = 50.0\nemissivity = 0.8\nambient = 300.0",
    );
    let (sum, surface, rate) = one_step_power(&ctx, &case, "losses");
    let flux = 50.0 * 100.0 + 0.8 * 5.670374e-8 * (400f64.powi(4) - 300f64.powi(4));
    assert_eq!(
        surface,
        2 * 40 + 2 * 10 - 4,
        "the outer ring of the 40 x 10 block"
    );
    let expect = -flux * surface as f64 * 0.001;
    assert!(
        (sum / expect - 1.0).abs() < 1e-4,
        "loss {sum} W/m vs {expect}"
    );
    assert!(
        (rate / sum - 1.0).abs() < 1e-3,
        "enthalpy rate {rate} vs {sum}"
    );
}
