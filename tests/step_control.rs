//! Step control by the solvers (sim::control): a redone step starts from exactly the state of
//! the step's start, and a run that redoes steps resumes bitwise. The runs at resolutions that
//! need it are in tests/validation.rs.

mod common;

use smelt::scene;
use std::path::Path;

/// The 2D dam break (R = 10 mm, 1250 particles) with a constant-density solve held to 4
/// iterations, so that many steps end above its tolerance, for 0.1 s.
fn dam_break(settings: &[&str]) -> scene::Setup {
    let overrides: Vec<String> = ["pressure.max_iterations=4", "end_time=0.1"]
        .iter()
        .chain(settings)
        .map(|s| s.to_string())
        .collect();
    scene::load(
        &common::repo_file("scenes/validation/dam_break_2d.toml"),
        &overrides,
    )
    .unwrap()
}

/// stats.csv: the header and the rows, each split into its columns.
fn stats(dir: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(dir.join("stats.csv")).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

/// A step redone at the same dt gives bitwise the step it redoes: the restore from the sort's
/// scratch copies brings back every sorted field as the step found it. The retry factor
/// 1 - 1e-11 leaves the f32 dt of the GPU unchanged; with growth 1 and a fixed 3 ms step (no
/// CFL bound) both runs step at 3 ms. Every simulated column but the step's time and length
/// (in f64, 1e-11 apart) and the retries matches the run without step control.
fn assert_redone_steps_are_the_steps_they_redo(settings: &[&str], name: &str) {
    let Some(ctx) = common::gpu() else { return };
    let fixed = [
        "time.dt_max=3e-3",
        "time.dt_initial=3e-3",
        "time.cfl_factor=1e9",
    ];
    let plain = dam_break(&[&fixed[..], settings, &["time.control=false"]].concat());
    let (plain, _) = common::run_to_end(&ctx, &plain, &format!("{name}-plain"));
    let redone = dam_break(
        &[
            &fixed[..],
            settings,
            &["time.retry_factor=0.99999999999", "time.growth=1"],
        ]
        .concat(),
    );
    let (redone, s) = common::run_to_end(&ctx, &redone, &format!("{name}-redone"));
    assert!(
        s.step_control.retries > 0,
        "no step was redone: {:?}",
        s.step_control
    );
    let (header, a) = stats(&plain);
    let (_, b) = stats(&redone);
    assert_eq!(a.len(), b.len());
    let skip = ["time_s", "dt_s", "retries", "wall_ms"];
    for (ra, rb) in a.iter().zip(&b) {
        for (k, name) in header.iter().enumerate() {
            if !skip.contains(&name.as_str()) {
                assert_eq!(ra[k], rb[k], "{name} at step {}", ra[0]);
            }
        }
    }
}

#[test]
fn a_step_redone_at_the_same_dt_is_the_step_it_redoes() {
    assert_redone_steps_are_the_steps_they_redo(&[], "same-dt");
}

/// The same with the implicit viscosity's CG held to 2 iterations, so that its solve ends
/// above tolerance: a redone attempt starts from the step's warm start dv (sorted, restored
/// with the other fields), not from the failed attempt's solution.
#[test]
fn a_step_redone_with_implicit_viscosity_is_the_step_it_redoes() {
    assert_redone_steps_are_the_steps_they_redo(
        &[
            "viscosity.method=\"weiler2018\"",
            "viscosity.max_iterations=2",
            "materials.water.viscosity=20.0",
        ],
        "same-dt-weiler2018",
    );
}

/// A run whose steps are redone and whose dt the control holds resumes bitwise (the
/// checkpoint, written every 3 steps here, holds the next step's dt, which the control's
/// limit set), and run.json's counts cover the whole run.
#[test]
fn a_run_with_redone_steps_resumes_bitwise() {
    let Some(ctx) = common::gpu() else { return };
    let setup = dam_break(&["output.checkpoint_every=3"]);
    let (full, s) = common::run_to_end(&ctx, &setup, "control-full");
    assert!(s.step_control.retried_steps > 0, "{:?}", s.step_control);
    let (_, rows) = stats(&full);
    let stop: f64 = rows[rows.len() / 2][1].parse().unwrap();
    let part = common::temp_dir("control-part");
    let r = common::stop_and_resume(&ctx, &setup, &part, stop, None);
    assert_eq!(r.step_control, s.step_control);
    let (header, a) = stats(&full);
    let (_, b) = stats(&part);
    assert_eq!(a.len(), b.len(), "same number of steps");
    let wall = header.iter().position(|h| h == "wall_ms").unwrap();
    for (ra, rb) in a.iter().zip(&b) {
        for k in (0..header.len()).filter(|&k| k != wall) {
            assert_eq!(ra[k], rb[k], "{} at step {}", header[k], ra[0]);
        }
    }
}
