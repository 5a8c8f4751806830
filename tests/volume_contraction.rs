//! Volume contraction (the seed's geometric support radius): the per-particle path with a rest
//! density that never changes is the constant path, bitwise; and the seed's Figure 4 column at
//! CI size: a 2D column whose rest density is halved and doubled back doubles its height and
//! comes back within 2 %, every solve within its tolerance. The pair kernel and the density
//! with mixed radii against their CPU twins: tests/gpu_reference.rs
//! (density_and_factor_match_cpu_reference).

mod common;

use common::case::Case;
use smelt::scene;
use smelt::sim::{state, Simulation};

/// A 2D water column, 10 particles wide and `rows` high, in a closed tank, damped by a
/// viscosity of 0.5 Pa s.
fn column(rows: u32, end_time: f64) -> Case {
    let r = 0.01;
    let top = 2.0 * r * rows as f64;
    Case::new(2, r, end_time)
        .domain(&[-0.05, -0.05], &[0.25, 0.7])
        .table("materials.damped", "density = 1000.0\nviscosity = 0.5")
        .fluid_box(&[0.0, 0.0], &[0.2, top])
        .line("material = \"damped\"")
        .boundary_box(&[0.0, 0.0], &[0.2, 0.65])
        .table("viscosity", "method = \"monaghan2005\"")
        .table("time", "dt_max = 0.002")
}

/// The top of the column (m): its highest particle's centre plus that particle's radius h_i / 4.
fn top(sim: &mut Simulation) -> f64 {
    let pos: Vec<[f32; 4]> = sim.read_field(state::POS).unwrap();
    pos.iter()
        .map(|p| p[1] as f64 + p[3] as f64 / 4.0)
        .fold(f64::MIN, f64::max)
}

/// With a program that keeps the rest density, the per-particle path (radii in pos.w, the
/// pair kernel of the mean radius, each particle's own rest density) computes exactly what
/// the constant path does: every step's statistics and the final positions are bitwise equal.
#[test]
fn a_constant_rest_density_is_bitwise_the_constant_path() {
    let Some(ctx) = common::gpu() else { return };
    let base = column(8, 0.15);
    let variable = base.clone().table(
        "volume_contraction",
        "method = \"geometric\"\nrest_density_scale = [[0.0, 1.0], [1.0, 1.0]]",
    );
    let mut runs = Vec::new();
    for (name, case) in [("const", base), ("geometric", variable)] {
        let setup = scene::load(&case.file(&format!("vc_{name}")), &[]).unwrap();
        assert_eq!(setup.variable_support, name == "geometric");
        let mut sim = Simulation::new(&ctx, &setup).unwrap();
        sim.prepare().unwrap();
        let mut reports = Vec::new();
        while sim.time < setup.scene.end_time {
            let r = sim.step().unwrap();
            reports.push((
                r.dt,
                r.kinetic_energy,
                r.density_error,
                r.density_error_max,
                r.pressure_iterations,
            ));
        }
        let pos: Vec<[f32; 4]> = sim.read_by_id(state::POS).unwrap();
        let xy: Vec<[f32; 2]> = pos.iter().map(|p| [p[0], p[1]]).collect();
        runs.push((reports, xy));
    }
    assert!(runs[0].0.len() > 50, "{} steps", runs[0].0.len());
    assert_eq!(runs[0].0, runs[1].0, "per-step statistics");
    assert_eq!(runs[0].1, runs[1].1, "final positions");
}

/// The seed's Figure 4 at CI size: after 0.6 s at rest, the column's rest density halved over
/// 0.6 s, held, doubled back over 0.6 s, then held for 2.2 s. Against the same column without
/// the program at the same times: its top rises to twice the height (within 5 %, 10 particles
/// across) and comes back within 2 % (the last 0.2 s; only gravity pulls a contracting column
/// together, so it settles after the program ends); every solve ends within its tolerance; no
/// particle is lost
/// (a lost one stops the run). The sampled column itself settles by 2 % in its first second,
/// hence the reference run rather than the start. With the explicit Monaghan 2005 viscosity
/// (measured 2.052 times, back within 0.01 %) and the implicit Weiler 2018 (2.036, 0.17 %).
#[test]
fn the_column_doubles_and_comes_back() {
    let Some(ctx) = common::gpu() else { return };
    for viscosity in ["monaghan2005", "weiler2018"] {
        column_doubles_and_comes_back(&ctx, viscosity);
    }
}

fn column_doubles_and_comes_back(ctx: &smelt::gpu::GpuContext, viscosity: &str) {
    let program = |rows: &str| {
        column(10, 4.4).table(
            "volume_contraction",
            &format!("method = \"geometric\"\nrest_density_scale = {rows}"),
        )
    };
    let overrides = [format!("viscosity.method=\"{viscosity}\"")];
    let mut heights = Vec::new();
    for (name, rows) in [
        ("ref", "[[0.0, 1.0], [1.0, 1.0]]"),
        (
            "column",
            "[[0.0, 1.0], [0.6, 1.0], [1.2, 0.5], [1.6, 0.5], [2.2, 1.0]]",
        ),
    ] {
        let file = program(rows).file(&format!("vc_{name}_{viscosity}"));
        let setup = scene::load(&file, &overrides).unwrap();
        let mut sim = Simulation::new(ctx, &setup).unwrap();
        sim.prepare().unwrap();
        // the top's mean over the hold at half the rest density and over the last 0.2 s
        let (mut peak, mut end, mut unconverged) = (Vec::new(), Vec::new(), 0);
        while sim.time < setup.scene.end_time {
            let r = sim.step().unwrap();
            unconverged += !r.converged as u32;
            if (1.4..1.6).contains(&sim.time) {
                peak.push(top(&mut sim));
            }
            if sim.time >= 4.2 {
                end.push(top(&mut sim));
            }
        }
        assert_eq!(unconverged, 0, "{viscosity} {name}: steps above tolerance");
        assert_eq!(sim.n(), 100);
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        heights.push((mean(&peak), mean(&end)));
    }
    let ((ref_peak, ref_end), (peak, end)) = (heights[0], heights[1]);
    eprintln!(
        "{viscosity}: {:.4} at half the rest density, {:.4} back",
        peak / ref_peak,
        end / ref_end
    );
    assert!(
        (peak / ref_peak - 2.0).abs() < 0.1,
        "{viscosity}: height at half the rest density: {peak:.4} m against {ref_peak:.4} m"
    );
    assert!(
        (end / ref_end - 1.0).abs() < 0.02,
        "{viscosity}: height back at the rest density: {end:.4} m against {ref_end:.4} m"
    );
}

/// Thermal expansion, 2D and 3D: a column of a liquid whose rest density falls from 1000 kg/m^3
/// at 300 K to 900 at 400 K, in a tank whose walls are held at 400 K, heats through and
/// expands: once it is at 400 K throughout (the last 0.2 s of 2.5 s) its top stands
/// rho0(300 K) / rho0(400 K) = 1.111 times as high as the same column in a tank held at 300 K
/// (the tank's cross-section is fixed), within 1 % (measured 1.108 in 2D, 1.114 in 3D); the
/// particles' rest densities follow the table (each within 0.1 % of 900).
#[test]
fn a_heated_column_expands_by_its_density_table() {
    let Some(ctx) = common::gpu() else { return };
    for dim in [2u32, 3] {
        let mut tops = Vec::new();
        for wall in [300.0, 400.0] {
            let r = 0.01;
            let (lo, hi) = ([0.0; 3], [0.2, 0.2, 0.2]);
            let case = Case::new(dim, r, 2.5)
                .domain(&[-0.05; 3], &[0.25, 0.4, 0.25])
                .table("heat", "solver = \"implicit\"")
                .table(
                    "materials.expanding",
                    "density = [[300.0, 1000.0], [400.0, 900.0]]\nviscosity = 0.5\n\
                     heat_capacity = 10.0\nconductivity = 500.0",
                )
                .fluid_box(&lo, &hi)
                .line("material = \"expanding\"\ntemperature = 300.0")
                .boundary_box(&lo, &[0.2, 0.35, 0.2])
                .line(&format!("temperature = {wall:?}"))
                .table("viscosity", "method = \"monaghan2005\"")
                .table("time", "dt_max = 0.002")
                .table("volume_contraction", "method = \"geometric\"");
            let setup = scene::load(&case.file(&format!("vc_heat{dim}_{wall}")), &[]).unwrap();
            assert_eq!(setup.rest_density, 1000.0);
            let mut sim = Simulation::new(&ctx, &setup).unwrap();
            sim.prepare().unwrap();
            let mut end = Vec::new();
            while sim.time < setup.scene.end_time {
                let r = sim.step().unwrap();
                assert!(r.converged, "{dim}D, walls at {wall} K: step {}", r.step);
                if sim.time >= 2.3 {
                    end.push(top(&mut sim));
                }
            }
            if wall == 400.0 {
                // rho0_i = rho0_ref (h / h_i)^d
                let pos: Vec<[f32; 4]> = sim.read_field(state::POS).unwrap();
                for p in &pos {
                    let rho0 = 1000.0 * (setup.h / p[3] as f64).powi(dim as i32);
                    assert!((rho0 - 900.0).abs() < 0.9, "{dim}D: rest density {rho0}");
                }
            }
            tops.push(end.iter().sum::<f64>() / end.len() as f64);
        }
        let ratio = tops[1] / tops[0];
        assert!(
            (ratio - 1000.0 / 900.0).abs() < 0.011,
            "{dim}D: heated column {:.4} m against {:.4} m, ratio {ratio:.4}",
            tops[1],
            tops[0]
        );
    }
}

/// A lone particle and a lone droplet keep a finite radius: the geometric rule takes it from
/// the rest density alone. A single particle and a 3 x 3 droplet, falling in a tall tank while
/// the rest density halves, end with h_i = sqrt(2) h exactly (f32), whatever their neighbours.
#[test]
fn a_lone_particle_and_droplet_keep_a_finite_radius() {
    let Some(ctx) = common::gpu() else { return };
    for (name, side) in [("particle", 0.02), ("droplet", 0.06)] {
        let case = Case::new(2, 0.01, 0.3)
            .domain(&[-0.05, -0.05], &[0.25, 1.05])
            .fluid_box(&[0.08, 0.8], &[0.08 + side, 0.8 + side])
            .boundary_box(&[0.0, 0.0], &[0.2, 1.0])
            .table(
                "volume_contraction",
                "method = \"geometric\"\nrest_density_scale = [[0.0, 1.0], [0.1, 0.5]]",
            );
        let setup = scene::load(&case.file(&format!("vc_lone_{name}")), &[]).unwrap();
        let mut sim = Simulation::new(&ctx, &setup).unwrap();
        sim.prepare().unwrap();
        while sim.time < setup.scene.end_time {
            sim.step().unwrap();
        }
        let pos: Vec<[f32; 4]> = sim.read_field(state::POS).unwrap();
        let want = (setup.h * 2f64.sqrt()) as f32;
        assert_eq!(pos.len(), if side < 0.03 { 1 } else { 9 });
        for p in &pos {
            assert_eq!(p[3], want, "{name}: support radius");
            assert!(p[1] < 0.8, "{name}: it fell ({} m)", p[1]);
        }
    }
}

/// The baselines whose radius follows the particle distribution, on the same lone particle and
/// droplet: without a cap the radii grow every step until one passes the neighbour grid's
/// reach (2 sqrt(2) h; measured: within 23 steps), and the run stops with a diagnosis that
/// names the cap. With a cap (3 h) the run goes on and no radius passes it; the lone
/// particle's ends at the cap (the density rule gives the 3 x 3 droplet 2.9 h, where its
/// kernel holds all nine).
#[test]
fn distribution_radii_of_a_lone_droplet_grow_until_capped() {
    let Some(ctx) = common::gpu() else { return };
    for method in ["li_density", "winchenbach2017"] {
        for (name, side) in [("particle", 0.02), ("droplet", 0.06)] {
            for cap in [None, Some(0.12)] {
                let cap_line = cap.map_or(String::new(), |c| format!("\nsupport_cap = {c}"));
                let case = Case::new(2, 0.01, 0.1)
                    .domain(&[-0.05, -0.05], &[0.25, 1.05])
                    .fluid_box(&[0.08, 0.8], &[0.08 + side, 0.8 + side])
                    .boundary_box(&[0.0, 0.0], &[0.2, 1.0])
                    .table(
                        "volume_contraction",
                        &format!(
                            "method = \"{method}\"\nrest_density_scale = [[0.0, 1.0], [0.1, \
                             0.5]]{cap_line}"
                        ),
                    );
                let file = case.file(&format!("vc_{method}_{name}_{}", cap.is_some()));
                let setup = scene::load(&file, &[]).unwrap();
                let mut sim = Simulation::new(&ctx, &setup).unwrap();
                sim.prepare().unwrap();
                let mut stopped = None;
                while sim.time < setup.scene.end_time && stopped.is_none() {
                    if let Err(e) = sim.step() {
                        stopped = Some(e.to_string());
                    }
                }
                let label = format!("{method}, {name}, cap {cap:?}");
                match cap {
                    None => {
                        let e = stopped.unwrap_or_else(|| panic!("{label}: ran to the end"));
                        assert!(e.contains("support_cap"), "{label}: {e}");
                        assert!(sim.step < 50, "{label}: stopped at step {}", sim.step);
                    }
                    Some(c) => {
                        assert!(stopped.is_none(), "{label}: {stopped:?}");
                        let pos: Vec<[f32; 4]> = sim.read_field(state::POS).unwrap();
                        for p in &pos {
                            assert!(p[3] <= c as f32, "{label}: support radius {}", p[3]);
                        }
                        if pos.len() == 1 {
                            assert_eq!(pos[0][3], c as f32, "{label}: support radius");
                        }
                    }
                }
            }
        }
    }
}

/// The baselines' radius update against its CPU twin: a 2D column at rest and one with its
/// rest density halved (the column's particles then have more density than rest density),
/// after one evaluation of the density and the update, each particle's new radius is the
/// twin's from the GPU's density (li_density) or list counts (winchenbach2017) within 1e-6.
#[test]
fn distribution_radii_match_the_cpu_twin() {
    use smelt::cpu::volume_contraction::{li_density_support, winchenbach_support};
    use smelt::sim::grid::NBR_COUNT;
    use smelt::sim::schedule::Slot;
    let Some(ctx) = common::gpu() else { return };
    for method in ["li_density", "winchenbach2017"] {
        let case = column(6, 0.1).table(
            "volume_contraction",
            &format!(
                "method = \"{method}\"\nrest_density_scale = [[0.0, 1.0], [1.0, 0.5]]\nsupport_cap = 0.07"
            ),
        );
        let setup = scene::load(&case.file(&format!("vc_twin_{method}")), &[]).unwrap();
        let mut sim = Simulation::new(&ctx, &setup).unwrap();
        sim.prepare().unwrap();
        for _ in 0..3 {
            sim.step().unwrap();
        }
        // by id: the evaluation sorts again
        let by_id: Vec<[f32; 4]> = sim.read_by_id(state::POS).unwrap();
        sim.evaluate(&[Slot::Factor, Slot::Advanced]).unwrap();
        let ids: Vec<u32> = sim.read_field(state::IDS).unwrap();
        let before: Vec<[f32; 4]> = ids.iter().map(|&id| by_id[id as usize]).collect();
        let after: Vec<[f32; 4]> = sim.read_field(state::POS).unwrap();
        let rho: Vec<f32> = sim.read_field(state::RHO).unwrap();
        let counts: Vec<u32> = sim.read_field(NBR_COUNT).unwrap();
        let (mut grown, mut capped) = (0, 0);
        for i in 0..after.len() {
            let want = match method {
                "li_density" => {
                    li_density_support(setup.h, setup.rest_density, rho[i] as f64, 2, Some(0.07))
                }
                _ => {
                    let c = counts[i];
                    let n = (c & 0xffff) + (c >> 16) + 1;
                    winchenbach_support(before[i][3] as f64, n, 11.0, 2, Some(0.07))
                }
            };
            let got = after[i][3] as f64;
            assert!(
                (got - want).abs() < 1e-6 * want,
                "{method}: particle {i}: {got} against {want}"
            );
            grown += (got > 1.05 * setup.h) as u32;
            capped += (got == 0.07f32 as f64) as u32;
        }
        // the free surface's particles have fewer neighbours, so larger radii
        assert!(grown > 0, "{method}: no radius grew");
        assert!(
            capped < after.len() as u32,
            "{method}: every radius at the cap"
        );
    }
}

/// Molten 316L cooling in a cold 316L cup (scenes/shrinking_melt_2d.toml at R = 0.1 mm, 500
/// particles, 0.4 s): every particle's rest density on the GPU is the density table's at its
/// temperature (the summed rest volumes within 0.1 %; measured: 5 digits); while some of it
/// is liquid the volume the particles fill (sum m / rho_i) follows the rest volume within
/// 1.5 % (measured: 0.6-1.0 % less, the frozen shell's compression; 0.5 % at the scene's R =
/// 50 um); it shrinks by more than 3 % (measured 6.8 %); and the middle of the free surface
/// sinks below its edges, which froze first (a shrinkage pipe).
#[test]
fn a_cooling_melt_shrinks_by_its_density_table() {
    use smelt::sim::thermal::enthalpy::THERMAL;
    let Some(ctx) = common::gpu() else { return };
    let file = common::repo_file("scenes/shrinking_melt_2d.toml");
    // the cup as thick as the scene's, 1.2 mm
    let overrides = [
        "particle_radius=1e-4",
        "end_time=0.4",
        "boundary.0.layers=6",
    ];
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let setup = scene::load(&file, &overrides).unwrap();
    let scene::Property::Table(table) = setup.scene.materials["steel"].density.clone() else {
        panic!("the melt has a density table")
    };
    let mut sim = Simulation::new(&ctx, &setup).unwrap();
    sim.prepare().unwrap();
    let volumes = |sim: &mut Simulation| {
        let pos: Vec<[f32; 4]> = sim.read_field(state::POS).unwrap();
        let rho: Vec<f32> = sim.read_field(state::RHO).unwrap();
        let thermal: Vec<[f32; 4]> = sim.read_field(THERMAL).unwrap();
        let m = setup.mass;
        let rest: f64 = pos
            .iter()
            .map(|p| m / (setup.rest_density * (setup.h / p[3] as f64).powi(2)))
            .sum();
        let from_table: f64 = thermal
            .iter()
            .map(|t| m / scene::table_at(&table, t[0] as f64))
            .sum();
        let filled: f64 = rho.iter().map(|r| m / *r as f64).sum();
        let liquid = thermal.iter().any(|t| t[2] > 0.0);
        (rest, from_table, filled, liquid, pos)
    };
    let (rest0, _, filled0, _, _) = volumes(&mut sim);
    let mut next = 0.05;
    let mut last = (1.0, 1.0);
    while sim.time < setup.scene.end_time {
        sim.step().unwrap();
        if sim.time >= next {
            next += 0.05;
            let (rest, from_table, filled, liquid, _) = volumes(&mut sim);
            assert!(
                (rest / from_table - 1.0).abs() < 1e-3,
                "t = {}: rest volume {rest} against the table's {from_table}",
                sim.time
            );
            let (r, f) = (rest / rest0, filled / filled0);
            if liquid {
                assert!(
                    (f - r).abs() < 0.015,
                    "t = {}: filled {f} against rest {r}",
                    sim.time
                );
            }
            last = (r, f);
        }
    }
    assert!(last.1 < 0.97, "filled volume {} of the start's", last.1);
    let (.., pos) = volumes(&mut sim);
    let top = |inner: bool| {
        pos.iter()
            .filter(|p| (p[0].abs() < 0.0005) == inner)
            .map(|p| p[1])
            .fold(f32::MIN, f32::max)
    };
    assert!(
        top(true) < top(false) - 1e-4,
        "middle {} against edges {}",
        top(true),
        top(false)
    );
}
