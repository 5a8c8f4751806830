//! Validation cases at CI size against the reference data of ../shared/VALIDATION.md.

mod common;

use smelt::bench::{accuracy, fit, reference};
use smelt::run::{run, RunOptions};
use smelt::scene;
use std::path::Path;

/// The mean of each named probes.csv column over the rows from `from` (s) on.
fn probe_means(dir: &Path, names: &[&str], from: f64) -> Vec<f64> {
    let text = std::fs::read_to_string(dir.join("probes.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .filter(|r: &Vec<f64>| r[0] >= from)
        .collect();
    assert!(!rows.is_empty(), "no probe rows from t = {from} s");
    names
        .iter()
        .map(|name| {
            let k = header.iter().position(|h| h == name).unwrap();
            rows.iter().map(|r| r[k]).sum::<f64>() / rows.len() as f64
        })
        .collect()
}

fn stats(dir: &Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(dir.join("stats.csv")).unwrap();
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect()
}

/// A hydrostatic column run to its end: the errors VALIDATION.md names.
struct Column {
    profile: reference::HydrostaticProfile,
    /// Mean over the last quarter of the steps (%).
    mean_density_error: f64,
    ke_peak: f64,
    ke_end: f64,
    /// The tank's load along y over the last half of the run (N, or N/m in 2D), and the
    /// fluid's weight M g.
    tank_load_y: f64,
    weight: f64,
}

/// Runs a hydrostatic column (2D or 3D) and measures it: the interpolated pressure profile
/// (averaged over the last ten output frames, 1 s) against rho0 g (H - y), the mean density
/// error and the kinetic energy.
fn hydrostatic_column(dim: i32, file: &str) -> Option<Column> {
    let ctx = common::gpu()?;
    let setup = scene::load(&common::repo_file(file), &[]).unwrap();
    let (out, _) = common::run_to_end(&ctx, &setup, &format!("hydrostatic{dim}"));
    let rows = stats(&out);
    let frames = accuracy::last_frames(&out, 10).unwrap();
    let profile = reference::hydrostatic_profile(&setup, &frames).unwrap();
    let tail = &rows[rows.len() * 3 / 4..];
    let column = Column {
        profile,
        mean_density_error: tail.iter().map(|r| r[5]).sum::<f64>() / tail.len() as f64,
        ke_peak: rows.iter().map(|r| r[4]).fold(0.0, f64::max),
        ke_end: rows.last().unwrap()[4],
        tank_load_y: probe_means(&out, &["tank_load_y"], 0.5 * setup.scene.end_time)[0],
        weight: setup.fluid_positions.len() as f64 * setup.mass * setup.gravity.length(),
    };
    eprintln!(
        "{dim}D hydrostatic: core pressure L2 {:.3} % (offset {:+.1} Pa); centre line {:.3} % (offset {:+.1} Pa, shape {:.3} %); middle 80 % of each layer {:.3} %; mean density error {:.4} %, KE end/peak {:.3}, tank load {:+.4} % of the weight off",
        100.0 * column.profile.core_l2,
        column.profile.core_offset,
        100.0 * column.profile.centre_l2,
        column.profile.centre_offset,
        100.0 * column.profile.centre_shape_l2,
        100.0 * column.profile.layer_l2,
        column.mean_density_error,
        column.ke_end / column.ke_peak,
        100.0 * (-column.tank_load_y / column.weight - 1.0)
    );
    Some(column)
}

/// The column comes to rest at rest density: mean density error <= 0.1 % and the kinetic
/// energy at the end under a tenth of its start-up peak. A boundary force that is not
/// consistent with the density estimate (kappa mirrored on both sides of a wall pair) pumps
/// energy into the column and fails this. The tank (a force probe) carries the fluid's
/// weight within 0.1 % (the mean over the run's second half: momentum balance at rest).
fn assert_at_rest(dim: i32, c: &Column) {
    assert!(
        c.mean_density_error <= 0.1,
        "{dim}D: mean density error {} %",
        c.mean_density_error
    );
    assert!(
        c.ke_end < 0.1 * c.ke_peak,
        "{dim}D: kinetic energy did not decay ({} J of peak {} J)",
        c.ke_end,
        c.ke_peak
    );
    assert!(
        (-c.tank_load_y / c.weight - 1.0).abs() < 1e-3,
        "{dim}D: the tank carries {} of the weight {}",
        -c.tank_load_y,
        c.weight
    );
}

/// The pressure profile of the column's core (lines at least 2h from the side walls, the last
/// second of the run): L2 error < 1 %.
fn assert_hydrostatic_pressure(dim: i32, c: &Column) {
    let l2 = c.profile.core_l2;
    assert!(
        l2 < 0.01,
        "{dim}D: pressure L2 error {:.2} % (limit 1 %)",
        100.0 * l2
    );
}

/// One run of each column for both: at rest, and its pressure.
fn hydrostatic_column_comes_to_rest_at_hydrostatic_pressure(dim: i32, file: &str) {
    if let Some(c) = hydrostatic_column(dim, file) {
        assert_at_rest(dim, &c);
        assert_hydrostatic_pressure(dim, &c);
    }
}

#[test]
fn hydrostatic_column_3d_comes_to_rest_at_hydrostatic_pressure() {
    hydrostatic_column_comes_to_rest_at_hydrostatic_pressure(
        3,
        "scenes/validation/hydrostatic_3d.toml",
    );
}

#[test]
fn hydrostatic_column_2d_comes_to_rest_at_hydrostatic_pressure() {
    hydrostatic_column_comes_to_rest_at_hydrostatic_pressure(
        2,
        "scenes/validation/hydrostatic_2d.toml",
    );
}

/// Wall loads of a column at rest in a tank of separate bodies (scenes/validation/
/// wall_load_{2d,3d}.toml; the probes' mean over the second half of the run): each side wall's
/// horizontal load against rho0 g H^2 / 2 (2D, per metre) or rho0 g H^2 W / 2 (3D), H = V / W
/// or V / W^2; the vertical loads of floor and walls together within 0.1 % of the weight
/// (momentum balance at rest); the floor alone near the weight (next to the corners the walls
/// pull the fluid down and the floor carries that too). Tolerances (side walls, floor) come
/// with the case: at the default boundary volume scale 1 %, 2 % in 2D and 5 %, 6 % in 3D (a
/// column 10 particles wide: the particles along the other walls carry 28-48 % too much
/// pressure, docs/validation.md); at scale 6 in 3D 1 % and 1.5 %, with `overrides` that close the
/// tank's corners again around its layers, now 1.9 R behind the surfaces.
fn wall_loads_match_hydrostatics(dim: u32, overrides: &[&str], (side_tol, floor_tol): (f64, f64)) {
    let Some(ctx) = common::gpu() else { return };
    let file = format!("scenes/validation/wall_load_{dim}d.toml");
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let setup = scene::load(&common::repo_file(&file), &overrides).unwrap();
    let volume_scale = setup.scene.pressure.boundary_volume_scale;
    let (out, _) = common::run_to_end(&ctx, &setup, &format!("wall_load_{dim}d_{volume_scale}"));
    // (probe, sign of the load on a wall pushed outwards)
    let sides: &[(&str, f64)] = if dim == 3 {
        &[
            ("left_load_x", -1.0),
            ("right_load_x", 1.0),
            ("back_load_z", -1.0),
            ("front_load_z", 1.0),
        ]
    } else {
        &[("left_load_x", -1.0), ("right_load_x", 1.0)]
    };
    let walls_y: &[&str] = if dim == 3 {
        &["left_load_y", "right_load_y", "back_load_y", "front_load_y"]
    } else {
        &["left_load_y", "right_load_y"]
    };
    let names: Vec<&str> = std::iter::once("floor_load_y")
        .chain(sides.iter().map(|s| s.0))
        .chain(walls_y.iter().copied())
        .collect();
    let m = probe_means(&out, &names, 0.5 * setup.scene.end_time);
    let (width, g) = (if dim == 3 { 0.25 } else { 0.4 }, setup.gravity.length());
    let mass = setup.fluid_positions.len() as f64 * setup.mass;
    let cross = if dim == 3 { width * width } else { width };
    let height = mass / setup.rest_density / cross;
    let side = setup.rest_density * g * height * height / 2.0 * if dim == 3 { width } else { 1.0 };
    let weight = mass * g;
    let floor = -m[0];
    let vertical = floor - m[1 + sides.len()..].iter().sum::<f64>();
    let side_errors: Vec<String> = sides
        .iter()
        .zip(&m[1..])
        .map(|((name, sign), load)| format!("{name} {:+.2} %", 100.0 * (sign * load / side - 1.0)))
        .collect();
    eprintln!(
        "{dim}D wall loads (boundary volume scale {volume_scale}) against {side:.1}: {}; floor {:+.2} % of the weight {weight:.1}, \
         walls' vertical {:?}, all vertical {:+.3} %",
        side_errors.join(", "),
        100.0 * (floor / weight - 1.0),
        &m[1 + sides.len()..],
        100.0 * (vertical / weight - 1.0),
    );
    for ((name, sign), load) in sides.iter().zip(&m[1..]) {
        assert!(
            (sign * load / side - 1.0).abs() < side_tol,
            "{dim}D {name}: {load} against {side}"
        );
    }
    assert!(
        (vertical / weight - 1.0).abs() < 1e-3,
        "{dim}D: vertical loads {vertical} against the weight {weight}"
    );
    assert!(
        (floor / weight - 1.0).abs() < floor_tol,
        "{dim}D floor: {floor} against the weight {weight}"
    );
}

#[test]
fn wall_loads_2d_match_hydrostatics() {
    wall_loads_match_hydrostatics(2, &[], (0.01, 0.02));
}

#[test]
fn wall_loads_3d_match_hydrostatics() {
    wall_loads_match_hydrostatics(3, &[], (0.05, 0.06));
}

/// With the walls' volumes counting 6 times the wall ring is down to about +14 %, and the 3D
/// loads come within 1 % (measured: side walls -0.35 to +0.05 %, floor +0.83 %). The layers
/// sit 1.9 R behind the surfaces, so the planes grow by 2R at their edges (the walls
/// downwards) to meet at the corners again.
#[test]
fn wall_loads_3d_match_hydrostatics_at_boundary_volume_scale_6() {
    wall_loads_match_hydrostatics(
        3,
        &[
            "pressure.boundary_volume_scale=6",
            "boundary.0.shape.size=[0.325,0.325]",
            "boundary.1.shape.size=[0.325,0.55]",
            "boundary.2.shape.size=[0.325,0.55]",
            "boundary.3.shape.size=[0.55,0.325]",
            "boundary.4.shape.size=[0.55,0.325]",
            "boundary.1.shape.point=[0.0,0.2375,0.125]",
            "boundary.2.shape.point=[0.25,0.2375,0.125]",
            "boundary.3.shape.point=[0.125,0.2375,0.0]",
            "boundary.4.shape.point=[0.125,0.2375,0.25]",
        ],
        (0.01, 0.015),
    );
}

/// The surge front against Martin & Moyce. Released at t = 0, the front runs 10-20 % ahead of
/// the table, by 0.26-0.36 a at every time from T = 1.19 on; it is converged in particle size
/// and time step (docs/validation.md). The experiment opened a gate: with one start delay fitted (at most
/// T = 0.35), the front must lie within 5 % of every table point from T = 1.0 on, and its speed
/// dZ/dT over T = 1.4 .. 2.96 within 5 % of the table's.
#[test]
fn dam_break_2d_front_matches_martin_moyce() {
    let Some(ctx) = common::gpu() else { return };
    let setup = scene::load(
        &common::repo_file("scenes/validation/dam_break_2d.toml"),
        &[],
    )
    .unwrap();
    let (a, g): (f64, f64) = (0.5, 9.81);
    let t_of = |big_t: f64| big_t / (2.0 * g / a).sqrt();
    let out = common::temp_dir("dam-break-2d");
    run(
        &ctx,
        &setup,
        &RunOptions {
            until: Some(t_of(3.0)),
            ..common::quiet_run(&out)
        },
    )
    .unwrap();
    let case = accuracy::CASES
        .iter()
        .find(|c| c.name == "dam_break_2d")
        .unwrap();
    let martin_moyce = fit::read_table(&accuracy::reference_path(
        &common::repo_file("scenes/validation"),
        case,
    ))
    .unwrap();
    let front = accuracy::dam_break_front(&setup, &out).unwrap();
    let window = |p: &(f64, f64)| (1.4..=2.96).contains(&p.0);
    let ours: Vec<_> = front.iter().copied().filter(window).collect();
    let theirs: Vec<_> = martin_moyce.iter().copied().filter(window).collect();
    assert!(
        ours.len() >= 10,
        "{} front samples in the window",
        ours.len()
    );
    let (s, s_ref) = (fit::slope(&ours), fit::slope(&theirs));
    for &(t, z) in martin_moyce.iter().filter(|p| p.0 >= 1.0) {
        let zs = fit::interpolate(&front, t).unwrap();
        println!(
            "T {t:.2}: Z {zs:.3} vs {z:.2} ({:+.1} %)",
            (zs / z - 1.0) * 100.0
        );
    }
    println!("front speed dZ/dT {s:.3} vs {s_ref:.3}");
    assert!(
        (s / s_ref - 1.0).abs() < 0.05,
        "front speed dZ/dT {s:.3} vs Martin & Moyce {s_ref:.3}"
    );
    let (delay, delayed) = fit::fitted_delay(&front, &martin_moyce, (1.0, 2.96), 0.35);
    println!(
        "with a gate delay of T = {delay:.3} ({:.1} ms): front within {:+.1} % (RMS {:.1} %)",
        1e3 * t_of(delay),
        100.0 * delayed.worst_relative,
        100.0 * delayed.rms_relative
    );
    assert!(
        delayed.worst_relative.abs() < 0.05 && delay < 0.35 && delayed.missing == 0,
        "with the best delay T = {delay:.3} the front is {:+.1} % off the table",
        100.0 * delayed.worst_relative
    );
}

/// Step control (sim::control): the 2D dam break at half the scene's radius (R = 5 mm, 50
/// particles across) runs at the default settings with every step's solves within their
/// tolerances (without step control 6 steps end above it), and its front from T = 1.0 to 2.96
/// lies within 2 % of the R = 10 mm run's (the lead over the experiment is converged, so this
/// checks the solve; at R = 2.5 mm, in `smelt bench accuracy`, the same holds: docs/validation.md).
#[test]
fn dam_break_2d_at_half_the_radius_runs_within_tolerance_and_keeps_the_front() {
    let Some(ctx) = common::gpu() else { return };
    let file = common::repo_file("scenes/validation/dam_break_2d.toml");
    let front = |overrides: &[String], name: &str| {
        let setup = scene::load(&file, overrides).unwrap();
        let (out, summary) = common::run_to_end(&ctx, &setup, name);
        (accuracy::dam_break_front(&setup, &out).unwrap(), summary)
    };
    let until = ["end_time=0.48".to_string()];
    let (coarse, _) = front(&until, "dam-break-coarse");
    let (fine, s) = front(
        &[until[0].clone(), "particle_radius=0.005".to_string()],
        "dam-break-fine",
    );
    assert_eq!(s.step_control.unconverged_steps, 0, "{:?}", s.step_control);
    let mut compared = 0;
    for &(t, z) in fine.iter().filter(|p| (1.0..=2.96).contains(&p.0)) {
        let zc = fit::interpolate(&coarse, t).unwrap();
        println!("T {t:.2}: Z {z:.3} at R = 5 mm, {zc:.3} at 10 mm");
        assert!(
            (z / zc - 1.0).abs() < 0.02,
            "T {t:.2}: the front at R = 5 mm, {z:.3}, is {:+.2} % off the R = 10 mm run's",
            100.0 * (z / zc - 1.0)
        );
        compared += 1;
    }
    assert!(compared >= 10, "{compared} front samples compared");
}
