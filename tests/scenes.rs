//! Scene input: every shipped scene loads; bad input gives an error that names file, key and
//! reason; `--set` overrides are checked like the file.

mod common;

use common::case::{two_blocks, INSULATED};
use smelt::error::SceneError;
use smelt::scene;

const BASE: &str = r#"
dimension = 2
particle_radius = 0.01
end_time = 0.1
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]
[[fluid]]
shape = { type = "box", min = [0.0, 0.0], max = [0.2, 0.2] }
[[boundary]]
shape = { type = "box", min = [0.0, 0.0], max = [1.0, 1.0] }
"#;

fn error_of(name: &str, text: &str, overrides: &[&str]) -> String {
    let file = common::scene_file(name, text);
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    match scene::load(&file, &overrides) {
        Ok(_) => panic!("{name}: expected an error"),
        Err(e) => {
            let msg = e.to_string();
            if !matches!(e, SceneError::Override { .. }) {
                assert!(
                    msg.contains(&format!("{name}.toml")),
                    "{name}: message does not name the file: {msg}"
                );
            }
            msg
        }
    }
}

#[test]
fn shipped_scenes_load() {
    for dir in [
        "scenes",
        "scenes/validation",
        "scenes/bench",
        "scenes/figures",
    ] {
        for entry in std::fs::read_dir(common::repo_file(dir)).unwrap() {
            let path = entry.unwrap().path();
            let text = std::fs::read_to_string(&path).unwrap_or_default();
            if text.contains("[[axis]]") {
                // a parameter study: its points resolve (every point's scene is checked)
                let sweep = smelt::sweep::Sweep::load(&path).unwrap_or_else(|e| panic!("{e}"));
                assert!(!sweep.points.is_empty());
            } else if path.extension().is_some_and(|e| e == "toml") {
                let s = scene::load(&path, &[]).unwrap_or_else(|e| panic!("{e}"));
                assert!(!s.fluid_positions.is_empty());
            }
        }
    }
}

#[test]
fn unknown_key_names_key_and_line() {
    let msg = error_of(
        "unknown",
        &BASE.replace("end_time = 0.1", "end_time = 0.1\nviscosty = 3"),
        &[],
    );
    assert!(msg.contains("viscosty") && msg.contains("line 5"), "{msg}");
}

#[test]
fn wrong_type_names_key() {
    let msg = error_of(
        "wrongtype",
        &BASE.replace("end_time = 0.1", "end_time = \"soon\""),
        &[],
    );
    assert!(msg.contains("end_time") && msg.contains("line 4"), "{msg}");
}

#[test]
fn negative_radius_is_rejected() {
    let msg = error_of(
        "negative",
        &BASE.replace("particle_radius = 0.01", "particle_radius = -0.01"),
        &[],
    );
    assert!(
        msg.contains("`particle_radius`") && msg.contains("positive"),
        "{msg}"
    );
}

#[test]
fn body_outside_domain_is_rejected() {
    let msg = error_of(
        "outside",
        &BASE.replace("max = [0.2, 0.2]", "max = [1.5, 0.2]"),
        &[],
    );
    assert!(
        msg.contains("`fluid[0].shape`") && msg.contains("outside the domain"),
        "{msg}"
    );
    let msg = error_of(
        "outside_wall",
        &BASE.replace("max = [1.0, 1.0]", "max = [1.1, 1.0]"),
        &[],
    );
    assert!(
        msg.contains("`boundary[0].shape`") && msg.contains("outside the domain"),
        "{msg}"
    );
}

#[test]
fn wrong_vector_length_is_rejected() {
    let msg = error_of(
        "vector",
        &BASE.replace("max = [1.1, 1.1]", "max = [1.1, 1.1, 1.1]"),
        &[],
    );
    assert!(
        msg.contains("`domain.max`") && msg.contains("2 components"),
        "{msg}"
    );
}

#[test]
fn overrides_are_applied_and_checked() {
    let file = common::scene_file("override", BASE);
    let s = scene::load(
        &file,
        &[
            "particle_radius=0.02".into(),
            "fluid.0.velocity=[1.0, 0.0]".into(),
        ],
    )
    .unwrap();
    assert_eq!(s.radius, 0.02);
    assert_eq!(s.fluid_velocities[0].x, 1.0);
    let msg = error_of("override_bad", BASE, &["time.cfl_factr=2"]);
    assert!(
        msg.contains("--set time.cfl_factr=2") && msg.contains("cfl_factr"),
        "{msg}"
    );
    // a bad value from the command line is named as coming from there, not from the file
    let msg = error_of("override_neg", BASE, &["particle_radius=-1"]);
    assert!(
        msg.contains("`particle_radius`")
            && msg.contains("set on the command line by particle_radius=-1"),
        "{msg}"
    );
    let msg = error_of("override_vec", BASE, &["fluid.0.shape.max=[0.2, -5.0]"]);
    assert!(
        msg.contains("set on the command line by fluid.0.shape.max=[0.2, -5.0]"),
        "{msg}"
    );
    // the same value written in the file is not
    let msg = error_of("file_neg", &BASE.replace("0.01", "-1"), &[]);
    assert!(
        msg.contains("`particle_radius`") && !msg.contains("command line"),
        "{msg}"
    );
    // nor is an error in a key beside or below the one assigned
    let msg = error_of(
        "override_other",
        BASE,
        &["fluid.0.velocity=[0.0, 0.0]", "particle_radius=-1"],
    );
    assert!(
        msg.contains("by particle_radius=-1") && !msg.contains("velocity"),
        "{msg}"
    );
}

/// A scene larger than the adapter's buffer limits fails with a message naming the limit.
#[test]
fn scene_over_adapter_limits_is_rejected() {
    let Some(ctx) = common::gpu() else { return };
    let text = BASE
        .replace("max = [0.2, 0.2]", "max = [1.0, 1.0]")
        .replace("particle_radius = 0.01", "particle_radius = 0.0005");
    let file = common::scene_file("huge", &text);
    let setup = scene::load(&file, &["neighbours.capacity=4096".into()]).unwrap();
    let err = smelt::sim::Simulation::new(&ctx, &setup)
        .err()
        .expect("must not fit");
    let msg = err.to_string();
    assert!(
        msg.contains("max_storage_buffer_binding_size") && msg.contains("neighbour_lists"),
        "{msg}"
    );
}

/// A scene of 1e12 particles is refused from its shapes' sizes, before any particle is
/// sampled (sampling would run out of memory first), naming the count and the limit.
#[test]
fn scene_of_too_many_particles_is_refused_before_sampling() {
    let e = error_of("too_many", BASE, &["particle_radius=1e-7"]);
    assert!(
        e.contains("key `particle_radius`")
            && e.contains("about 1.")
            && e.contains("e12 particles")
            && e.contains("at most 2.0e9"),
        "{e}"
    );
}

/// A `[viscosity]` setting without a method would be read by nothing: it is refused.
#[test]
fn viscosity_setting_without_a_method_is_refused() {
    let text = format!("{BASE}[viscosity]\ntolerance = 0.1\n");
    let e = error_of("viscosity_no_method", &text, &[]);
    assert!(
        e.contains("key `viscosity.tolerance`") && e.contains("monaghan2005, weiler2018"),
        "{e}"
    );
    let e = error_of(
        "viscosity_none",
        &text.replace("[viscosity]\n", "[viscosity]\nmethod = \"none\"\n"),
        &[],
    );
    assert!(e.contains("key `viscosity.tolerance`"), "{e}");
}

/// A fluid cylinder reaches its radius across its axis, not along it: one that ends R short
/// of the domain's face along its axis is inside.
#[test]
fn fluid_cylinder_bounds_follow_its_axis() {
    let cylinder = |top: f64| {
        BASE.replace(
            "shape = { type = \"box\", min = [0.0, 0.0], max = [0.2, 0.2] }",
            &format!("shape = {{ type = \"cylinder\", base = [0.5, 0.0], axis = [0.0, {top}], radius = 0.1 }}"),
        )
    };
    let file = common::scene_file("cylinder_inside", &cylinder(1.09));
    scene::load(&file, &[]).unwrap();
    let e = error_of("cylinder_outside", &cylinder(1.2), &[]);
    assert!(e.contains("fluid[0].shape"), "{e}");
}

/// A scene whose neighbour lists would be ten times the adapter's largest storage binding
/// is refused from its shapes, before its particles are sampled, naming the estimate, the
/// bytes, the limit and the count the adapter holds.
#[test]
fn scene_over_adapter_limits_is_refused_before_sampling() {
    let Some(ctx) = common::gpu() else { return };
    let most = smelt::sim::max_fluid_particles(&ctx, 64) as f64;
    // a 0.2 m square of (0.2 / 2R)^2 particles, ten times what the adapter holds
    let radius = 0.1 / (10.0 * most).sqrt();
    let file = common::scene_file("over_adapter", BASE);
    let parsed = scene::parse(&file, &[format!("particle_radius={radius}")]).unwrap();
    let e = smelt::sim::precheck(&ctx, &parsed).unwrap_err().to_string();
    assert!(
        e.contains("estimated from the shapes")
            && e.contains("max_storage_buffer_binding_size")
            && e.contains(&format!("holds about {} fluid particles", most as u64)),
        "{e}"
    );
    // at a tenth of the limit it passes
    let parsed = scene::parse(&file, &[format!("particle_radius={}", radius * 10.0)]).unwrap();
    smelt::sim::precheck(&ctx, &parsed).unwrap();
}

#[test]
fn warm_start_outside_zero_one_is_rejected() {
    for bad in ["1.5", "-0.1"] {
        let msg = error_of(
            "warm_start",
            &format!("{BASE}[pressure]\nwarm_start = {bad}\n"),
            &[],
        );
        assert!(
            msg.contains("`pressure.warm_start`") && msg.contains("[0, 1]"),
            "{msg}"
        );
    }
}

/// The step control's settings are checked, each error naming its key and the range.
#[test]
fn step_control_settings_outside_their_ranges_are_rejected() {
    for (setting, key, range) in [
        ("retry_factor = 1.0", "time.retry_factor", "(0, 1)"),
        ("retry_factor = 0.0", "time.retry_factor", "(0, 1)"),
        ("max_retries = 11", "time.max_retries", "at most 10"),
        ("growth = 0.9", "time.growth", "at least 1"),
        ("grow_below = 0.0", "time.grow_below", "(0, 1]"),
        ("grow_below = 1.5", "time.grow_below", "(0, 1]"),
    ] {
        let msg = error_of("step_control", &format!("{BASE}[time]\n{setting}\n"), &[]);
        assert!(
            msg.contains(&format!("`{key}`")) && msg.contains(range),
            "{setting}: {msg}"
        );
    }
}

/// The implicit viscosity's settings are checked, each error naming its key and what it takes.
#[test]
fn weiler2018_settings_name_their_key() {
    for (setting, key, reason) in [
        ("tolerance = 0.0", "viscosity.tolerance", "between 0 and 1"),
        ("tolerance = 1.5", "viscosity.tolerance", "between 0 and 1"),
        (
            "max_iterations = 0",
            "viscosity.max_iterations",
            "1 to 10000",
        ),
        (
            "max_iterations = 20000",
            "viscosity.max_iterations",
            "1 to 10000",
        ),
        (
            "form = \"semi\"",
            "viscosity.form",
            "\"implicit\" or \"explicit\"",
        ),
        (
            "walls = \"sticky\"",
            "viscosity.walls",
            "\"no_slip\", \"at_rest\" or \"slip\"",
        ),
        (
            "operator = \"sph\"",
            "viscosity.operator",
            "\"weiler2018\" or \"morris1997\"",
        ),
        ("iterations = 5", "viscosity.iterations", "unknown field"),
    ] {
        let text = format!("{BASE}[viscosity]\nmethod = \"weiler2018\"\n{setting}\n");
        let msg = error_of("weiler2018", &text, &[]);
        assert!(
            msg.contains(&format!("`{key}`")) && msg.contains(reason),
            "{setting}: {msg}"
        );
    }
}

/// Periodic axes are axes of the scene, named once, along which the domain is at least three
/// support radii long (0.1 m at R = 0.01 m is under 0.12 m); a fluid box filling a periodic
/// length the spacing does not divide is warned of.
#[test]
fn periodic_axes_are_checked() {
    for (periodic, reason) in [
        ("[\"z\"]", "not an axis of this 2D scene"),
        ("[\"x\", \"x\"]", "names `x` twice"),
        ("[\"w\"]", "not an axis"),
    ] {
        let text = BASE.replace("[domain]\n", &format!("[domain]\nperiodic = {periodic}\n"));
        let msg = error_of("periodic", &text, &[]);
        assert!(
            msg.contains("`domain.periodic`") && msg.contains(reason),
            "{periodic}: {msg}"
        );
    }
    let short = "dimension = 2\nparticle_radius = 0.01\nend_time = 0.1\n[domain]\n\
                 min = [0.0, 0.0]\nmax = [0.1, 0.1]\nperiodic = [\"x\"]\n[[fluid]]\n\
                 shape = { type = \"box\", min = [0.0, 0.0], max = [0.1, 0.05] }\n";
    let msg = error_of("periodic_short", short, &[]);
    assert!(msg.contains("under three support radii"), "{msg}");
    // a fluid box filling the periodic length: 0.2 m is 10 spacings of 0.02 m, 0.21 m is not
    for (length, warned) in [(0.2, false), (0.21, true)] {
        let text = format!(
            "dimension = 2\nparticle_radius = 0.01\nend_time = 0.1\n[domain]\n\
             min = [0.0, 0.0]\nmax = [{length}, 0.2]\nperiodic = [\"x\"]\n[[fluid]]\n\
             shape = {{ type = \"box\", min = [0.0, 0.0], max = [{length}, 0.1] }}\n"
        );
        let setup = scene::load(&common::scene_file("periodic_fit", &text), &[]).unwrap();
        let w = scene::warnings(&setup);
        assert_eq!(
            !w.is_empty() && w[0].contains("fluid[0]") && w[0].contains("along x"),
            warned,
            "{length}: {w:?}"
        );
    }
}

/// The solver passes read the lists four slots at a time: the capacity must be a multiple
/// of 4 (and within 8..=4096).
#[test]
fn neighbour_capacity_must_be_a_multiple_of_four() {
    for bad in ["62", "4", "8192"] {
        let msg = error_of(
            "capacity",
            &format!("{BASE}[neighbours]\ncapacity = {bad}\n"),
            &[],
        );
        assert!(
            msg.contains("`neighbours.capacity`") && msg.contains("multiple of 4"),
            "{msg}"
        );
    }
    let file = common::scene_file(
        "capacity_ok",
        &format!("{BASE}[neighbours]\ncapacity = 68\n"),
    );
    assert_eq!(
        scene::load(&file, &[]).unwrap().scene.neighbours.capacity,
        68
    );
}

/// pressure.boundary_volume_scale: outside (0, 20] it is refused, and with [heat] anything
/// but 1; a scale too small for any offset to reach rest density names the scale and the
/// body. A larger scale moves the
/// default layer further back, and an offset given by hand still wins.
#[test]
fn boundary_volume_scale_is_checked_and_sets_the_default_offset() {
    for bad in ["0.0", "-1.0", "25.0", "nan"] {
        let msg = error_of(
            "volume_scale",
            &format!("{BASE}[pressure]\nboundary_volume_scale = {bad}\n"),
            &[],
        );
        assert!(
            msg.contains("`pressure.boundary_volume_scale`") && msg.contains("(0, 20]"),
            "{msg}"
        );
    }
    let msg = error_of(
        "volume_scale_small",
        &format!("{BASE}[pressure]\nboundary_volume_scale = 0.05\n"),
        &[],
    );
    assert!(
        msg.contains("`pressure.boundary_volume_scale`")
            && msg.contains("too small for boundary[0]"),
        "{msg}"
    );
    let msg = error_of(
        "volume_scale_heat",
        &format!("{BASE}[pressure]\nboundary_volume_scale = 6.0\n[heat]\n"),
        &[],
    );
    assert!(
        msg.contains("`pressure.boundary_volume_scale`") && msg.contains("[heat]"),
        "{msg}"
    );
    let file = common::scene_file("volume_scale_ok", BASE);
    // the tank's floor particles: the lowest y of the boundary
    let floor = |overrides: &[&str]| {
        let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
        let setup = scene::load(&file, &o).unwrap();
        setup
            .boundary_positions
            .iter()
            .map(|p| p.y)
            .fold(f64::INFINITY, f64::min)
    };
    let r = 0.01;
    assert!((floor(&[]) + 1.2 * r).abs() < 1e-9);
    let six = floor(&["pressure.boundary_volume_scale=6"]);
    assert!((six + 1.962 * r).abs() < 0.002 * r, "floor at {six}");
    let given = floor(&[
        "pressure.boundary_volume_scale=6",
        "boundary.0.offset=0.015",
    ]);
    assert!((given + 0.015).abs() < 1e-9, "floor at {given}");
}

#[test]
fn force_probe_needs_a_boundary_body_and_an_axis_of_the_scene() {
    let probe = |body: &str, axis: &str| {
        format!(
            "{BASE}[[probe]]\nname = \"load\"\ntype = \"force\"\nbody = \"{body}\"\naxis = \"{axis}\"\n"
        )
    };
    // the fluid body is not a boundary body
    let msg = error_of("force_fluid", &probe("fluid0", "y"), &[]);
    assert!(
        msg.contains("`probe[0].body`") && msg.contains("no boundary body named `fluid0`"),
        "{msg}"
    );
    let msg = error_of("force_z", &probe("boundary0", "z"), &[]);
    assert!(
        msg.contains("`probe[0].axis`") && msg.contains("no z axis"),
        "{msg}"
    );
    let msg = error_of(
        "force_no_flow",
        &format!("{}[flow]\nenabled = false\n", probe("boundary0", "y")),
        &[],
    );
    assert!(
        msg.contains("`probe[0].type`") && msg.contains("needs flow"),
        "{msg}"
    );
    let file = common::scene_file("force_ok", &probe("boundary0", "y"));
    let setup = scene::load(&file, &[]).unwrap();
    assert_eq!(setup.force_bodies, ["boundary0"]);
    assert!(setup.boundary_force_slot.iter().all(|&s| s == 0));
}

#[test]
fn boundary_names_are_unique() {
    // an explicit name that equals another body's default name
    let msg = error_of(
        "boundary_names",
        &format!(
            "{BASE}[[boundary]]\nname = \"boundary0\"\n\
             shape = {{ type = \"plane\", point = [0.5, 0.5], normal = [0.0, 1.0], size = [0.2] }}\n"
        ),
        &[],
    );
    assert!(
        msg.contains("`boundary[1].name`")
            && msg.contains("`boundary0` names another boundary body"),
        "{msg}"
    );
}

#[test]
fn missing_scene_file_is_reported_once_by_the_cli() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_smelt"))
        .args(["check", "scenes/no_such_scene.toml"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("scenes/no_such_scene.toml: cannot read:"),
        "the message names the file: {err}"
    );
    // the operating system's reason, once (not repeated by the error chain)
    let os = std::fs::read_to_string("scenes/no_such_scene.toml")
        .unwrap_err()
        .to_string();
    assert_eq!(err.matches(&os).count(), 1, "{err}");
}

#[test]
fn command_line_times_and_radii_must_be_positive_and_finite() {
    for args in [
        &["run", "scenes/dam_break.toml", "--until=-1"][..],
        &["run", "scenes/dam_break.toml", "--until", "nan"],
        &["run", "scenes/dam_break.toml", "--until", "inf"],
        &["bench", "--until", "0"],
        &["bench", "--radii", "0.02,-0.01"],
    ] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_smelt"))
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} was accepted");
        let flag = if args.contains(&"--radii") {
            "--radii"
        } else {
            "--until"
        };
        assert!(
            err.contains(flag) && err.contains("must be finite and above 0"),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn a_bad_smelt_adapter_value_is_an_error_not_a_missing_adapter() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_smelt"))
        .args(["check", "scenes/dam_break.toml"])
        .env("SMELT_ADAPTER", "bogus")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success(),
        "check passed with SMELT_ADAPTER=bogus"
    );
    assert!(
        err.contains("SMELT_ADAPTER=bogus is not one of auto, gpu, software")
            && !err.contains("no graphics adapter"),
        "{err}"
    );
}

#[test]
fn field_probe_point_must_lie_in_the_domain() {
    let probe = |p: &str| {
        format!("{BASE}\n[[probe]]\nname = \"p\"\ntype = \"field\"\nfield = \"pressure\"\npoint = {p}\n")
    };
    let msg = error_of("probe_out", &probe("[0.5, 2.0]"), &[]);
    assert!(
        msg.contains("probe[0].point") && msg.contains("outside the domain"),
        "{msg}"
    );
    let file = common::scene_file("probe_in", &probe("[0.5, 0.5]"));
    assert!(scene::load(&file, &[]).is_ok());
}

#[test]
fn one_property_of_a_builtin_material_can_be_set() {
    let file = common::scene_file("builtin_override", BASE);
    let s = scene::load(&file, &["materials.water.viscosity=2e-3".into()]).unwrap();
    // the built-in water's density stays; only its viscosity changed
    assert_eq!(s.rest_density, 1000.0);
    assert_eq!(
        s.scene.materials["water"].viscosity,
        scene::Property::Constant(2e-3)
    );
}

#[test]
fn the_first_step_keeps_to_the_cfl_bound_of_the_initial_velocity() {
    let file = common::scene_file("first_dt", BASE);
    // at rest: time.dt_initial (default 1e-3 s)
    let s = scene::load(&file, &[]).unwrap();
    assert_eq!(s.first_dt(), 1e-3);
    // launched at 10 m/s: 0.5 (default CFL factor) * 0.4 * 2R / v = 4e-4 s
    let s = scene::load(&file, &["fluid.0.velocity=[10.0, 0.0]".into()]).unwrap();
    let dt = s.first_dt();
    assert!((dt - 4e-4).abs() < 1e-12, "{dt}");
    // a velocity whose CFL bound is below time.dt_min would stop the run at step 1: refused
    let msg = error_of(
        "first_dt_fast",
        BASE,
        &["fluid.0.velocity=[1e4, 0.0]", "time.dt_min=1e-6"],
    );
    assert!(
        msg.contains("`time.dt_min`") && msg.contains("CFL bound"),
        "{msg}"
    );
    // with flow off nothing moves: no CFL bound on the first step
    let s = scene::load(
        &file,
        &[
            "fluid.0.velocity=[10.0, 0.0]".into(),
            "flow.enabled=false".into(),
        ],
    )
    .unwrap();
    assert_eq!(s.first_dt(), 1e-3);
}

#[test]
fn simulated_times_print_without_float_noise_but_exactly() {
    use smelt::output::csv::time;
    assert_eq!(time(0.0), "0");
    assert_eq!(time(0.055999999999999994), "0.056");
    assert_eq!(time(1e6 + 0.25), "1000000.25");
    // a step below a nanosecond keeps every digit
    assert_eq!(time(1.5e-10), "0.00000000015");
}

#[test]
fn solver_and_heat_settings_name_their_own_key() {
    let msg = error_of("min_it", BASE, &["pressure.min_iterations=200"]);
    assert!(msg.contains("`pressure.min_iterations`"), "{msg}");
    let msg = error_of("hold", BASE, &["fluid.0.hold_temperature=true"]);
    assert!(msg.contains("`fluid[0].hold_temperature`"), "{msg}");
}

#[test]
fn a_heat_source_below_the_particle_spacing_is_warned_of() {
    let source = |r: f64| {
        format!(
            "{BASE}\n[heat]\n[[heat_source]]\ntype = \"gaussian_surface\"\nefficiency = 0.5\n\
             voltage = 10.0\ncurrent = 100.0\nradius = {r}\nposition = [0.1, 0.5]\n"
        )
    };
    // spacing 2R = 0.02 m
    let file = common::scene_file("small_source", &source(0.005));
    let w = scene::warnings(&scene::load(&file, &[]).unwrap());
    assert!(
        w.len() == 1 && w[0].contains("heat_source[0]") && w[0].contains("standard deviation"),
        "{w:?}"
    );
    let file = common::scene_file("wide_source", &source(0.05));
    assert!(scene::warnings(&scene::load(&file, &[]).unwrap()).is_empty());
}

/// `--set render.field=...` drops the scene's `render.range` (its own field's unit) unless
/// the overrides give one.
#[test]
fn another_render_field_drops_the_scenes_range() {
    let file = common::scene_file(
        "render_range",
        &format!("{BASE}[render]\nfield = \"pressure\"\nrange = [0.0, 50.0]\n"),
    );
    let range = |o: &[&str]| {
        let o: Vec<String> = o.iter().map(|a| a.to_string()).collect();
        scene::load(&file, &o).unwrap().scene.render.range
    };
    assert_eq!(range(&[]), Some([0.0, 50.0]));
    assert_eq!(range(&["render.field=\"density\""]), None);
    assert_eq!(range(&["render.field=\"pressure\""]), Some([0.0, 50.0]));
    assert_eq!(
        range(&["render.range=[1.0, 2.0]", "render.field=\"density\""]),
        Some([1.0, 2.0])
    );
}

/// A step longer than the explicit viscosity's stable step 0.125 (2R)^2 / nu is warned of:
/// water (nu = 1e-6 m^2/s) at R = 0.01 m is stable up to 50 s, a 100 Pa s melt up to 0.5 ms;
/// weiler2018 has no such bound.
#[test]
fn a_step_past_the_explicit_viscosity_bound_is_warned_of() {
    let scene = |mu: f64, method: &str| {
        let text = format!(
            "{}[materials.melt]\ndensity = 1000.0\nviscosity = {mu}\n\
             [viscosity]\nmethod = \"{method}\"\n",
            BASE.replace(
                "max = [0.2, 0.2] }",
                "max = [0.2, 0.2] }\nmaterial = \"melt\""
            )
        );
        let file = common::scene_file(&format!("explicit_{method}_{mu}"), &text);
        scene::warnings(&scene::load(&file, &[]).unwrap())
    };
    let w = scene::warnings(
        &scene::load(
            &common::scene_file(
                "explicit_water",
                &format!("{BASE}[viscosity]\nmethod = \"monaghan2005\"\n"),
            ),
            &[],
        )
        .unwrap(),
    );
    assert!(w.is_empty(), "{w:?}");
    let w = scene(100.0, "monaghan2005");
    assert!(
        w.len() == 1 && w[0].contains("is explicit") && w[0].contains("5.000e-4 s"),
        "{w:?}"
    );
    assert!(scene(100.0, "weiler2018").is_empty());
}

/// Thermal input errors name the file, the key and the reason.
#[test]
fn bad_thermal_input_names_file_and_key() {
    let base = two_blocks(2, INSULATED, "m");
    let cases = [
        (
            "density = 1000.0\nheat_capacity = [[400.0, 1.0], [300.0, 2.0]]\nconductivity = 1.0",
            "materials.m.heat_capacity",
            "strictly increasing",
        ),
        (
            "density = 1000.0\nheat_capacity = [[300.0, 1.0], [300.0, 2.0]]\nconductivity = 1.0",
            "materials.m.heat_capacity",
            "without repeats",
        ),
        (
            "density = 1000.0\nheat_capacity = -5.0\nconductivity = 1.0",
            "materials.m.heat_capacity",
            "must be > 0",
        ),
        (
            "density = 1000.0\nheat_capacity = 1.0\nconductivity = 1.0\nlatent_heat = 1e5\nsolidus = 900.0\nliquidus = 800.0",
            "materials.m.solidus",
            "below the liquidus",
        ),
        (
            "density = 1000.0\nconductivity = 1.0",
            "materials.m.heat_capacity",
            "required",
        ),
        (
            "density = 1000.0\nheat_capacity = 1.0\nconductivity = 1.0\nviscosity = [[400.0, 1.0], [300.0, 2.0]]",
            "materials.m.viscosity",
            "strictly increasing",
        ),
        (
            "density = [[300.0, 1000.0], [400.0, 990.0]]\nheat_capacity = 1.0\nconductivity = 1.0",
            "materials.m.density",
            "needs [heat] and [volume_contraction]",
        ),
        (
            "density = 1000.0\nheat_capacity = 1.0\nconductivity = 1.0\nsurface_tension = -0.1",
            "materials.m.surface_tension",
            "must be > 0",
        ),
    ];
    // a Goldak source travelling along y, and temperatures in a scene without heat
    let goldak = "type = \"goldak\"\npower = 500.0\nposition = [0.0, 0.01, 0.0]\n\
        velocity = [0.0, 0.01, 0.0]\na_front = 0.002\na_rear = 0.004\nb = 0.003\nc = 0.002";
    for (k, (case, key, reason)) in [
        (
            two_blocks(3, INSULATED, "conductor").entry("heat_source", goldak),
            "heat_source[0].velocity",
            "travel along +x",
        ),
        (
            two_blocks(2, INSULATED, "conductor").replace("[heat]\n", ""),
            "fluid[0].temperature",
            "need [heat]",
        ),
        // conducting walls: an unknown material, one without thermal properties, no heat,
        // layers through an obstacle, no layers
        (
            two_blocks(2, "material = \"brass\"\n", "conductor"),
            "boundary[0].material",
            "no material named `brass`",
        ),
        (
            two_blocks(2, "material = \"bare\"\n", "conductor")
                .table("materials.bare", "density = 2000.0"),
            "materials.bare.heat_capacity",
            "required",
        ),
        (
            two_blocks(2, "material = \"wall\"\n", "conductor").without_heat(),
            "boundary[0].material",
            "needs [heat]",
        ),
        (
            two_blocks(2, INSULATED, "conductor").replace(
                "max = [0.2, 0.2] }",
                "max = [0.2, 0.2], inside = false }\nlayers = 30",
            ),
            "boundary[0].layers",
            "through the body",
        ),
        (
            two_blocks(2, "layers = 0\n", "conductor"),
            "boundary[0].layers",
            "at least 1",
        ),
        // fields that need heat, without it: a temperature picture, a liquid-fraction probe
        (
            two_blocks(2, INSULATED, "conductor")
                .without_heat()
                .table("render", "field = \"temperature\""),
            "render.field",
            "[heat]",
        ),
        (
            two_blocks(2, INSULATED, "conductor").without_heat().entry(
                "probe",
                "name = \"front\"\ntype = \"crossing\"\nfield = \"liquid_fraction\"\n\
                 value = 0.5\nfrom = [0.0, 0.05]\nto = [0.2, 0.05]",
            ),
            "probe[0].field",
            "[heat]",
        ),
        // mu(T) without temperatures
        (
            two_blocks(2, INSULATED, "316L")
                .without_heat()
                .table("viscosity", "method = \"monaghan2005\""),
            "materials.316L.viscosity",
            "needs [heat]",
        ),
    ]
    .iter()
    .enumerate()
    {
        let file = case.file(&format!("heat-bad-extra{k}"));
        let err = scene::load(&file, &[]).expect_err("an error").to_string();
        assert!(
            err.contains(file.to_str().unwrap()) && err.contains(key) && err.contains(reason),
            "case {k}: {err}"
        );
    }
    for (k, (material, key, reason)) in cases.iter().enumerate() {
        // both bodies of the two-block scene made of material m
        let file = base
            .clone()
            .table("materials.m", material)
            .file(&format!("heat-bad{k}"));
        let err = scene::load(&file, &[]).expect_err("an error").to_string();
        assert!(
            err.contains(file.to_str().unwrap()) && err.contains(key) && err.contains(reason),
            "case {k}: {err}"
        );
    }
}

/// A boundary body's motion: a path that leaves the domain before end_time names
/// `boundary[1].motion` and the time; a 2D angular velocity takes one value; an unknown key
/// inside `motion` is named; a path along a periodic axis wraps and is accepted.
#[test]
fn boundary_motion_is_checked() {
    let plate = |motion: &str| {
        format!(
            "{BASE}[[boundary]]\nshape = {{ type = \"plane\", point = [0.5, 0.5], normal = [0.0, 1.0], size = [0.2] }}\nmotion = {motion}\n"
        )
    };
    let msg = error_of("motion_out", &plate("{ velocity = [10.0, 0.0] }"), &[]);
    assert!(
        msg.contains("boundary[1].motion") && msg.contains("by t = 0.1 s"),
        "{msg}"
    );
    let msg = error_of(
        "motion_turn",
        &plate("{ angular_velocity = [0.0, 0.0, 1.0] }"),
        &[],
    );
    assert!(
        msg.contains("boundary[1].motion.angular_velocity") && msg.contains("one value"),
        "{msg}"
    );
    let msg = error_of("motion_key", &plate("{ speed = [1.0, 0.0] }"), &[]);
    assert!(msg.contains("speed"), "{msg}");
    // the same fast plate in a domain periodic along x runs round it
    let periodic = plate("{ velocity = [10.0, 0.0] }")
        .replace("max = [1.1, 1.1]", "max = [1.1, 1.1]\nperiodic = [\"x\"]");
    let file = common::scene_file("motion_periodic", &periodic);
    let setup = scene::load(&file, &[]).unwrap();
    assert_eq!(setup.boundary_motions.len(), 1);
    assert_eq!(setup.boundary_motions[0].velocity.x, 10.0);
}

/// `[surface_tension] method = "jeske2023"`: its settings name their key; the fluid's material
/// needs a surface tension (a table over temperature only with [heat]); the capillary bound
/// must not fall below dt_min; a wall's adhesion needs the surface tension and is >= 0.
#[test]
fn jeske2023_settings_and_material_name_their_key() {
    let table = "[surface_tension]\nmethod = \"jeske2023\"\n";
    for (extra, key, reason) in [
        (
            "tolerance = 2.0",
            "surface_tension.tolerance",
            "between 0 and 1",
        ),
        (
            "max_iterations = 0",
            "surface_tension.max_iterations",
            "1 to 10000",
        ),
        ("sigma = 5.0", "surface_tension.sigma", "unknown field"),
        (
            "capillary_factor = -1.0",
            "surface_tension.capillary_factor",
            ">= 0",
        ),
    ] {
        let msg = error_of("jeske2023", &format!("{BASE}{table}{extra}\n"), &[]);
        assert!(
            msg.contains(&format!("`{key}`")) && msg.contains(reason),
            "{extra}: {msg}"
        );
    }
    let melt = |line: &str| {
        format!(
            "{}{table}[materials.melt]\ndensity = 1000.0\n{line}\n",
            BASE.replace(
                "max = [0.2, 0.2] }",
                "max = [0.2, 0.2] }\nmaterial = \"melt\""
            )
        )
    };
    let msg = error_of("jeske2023_none", &melt(""), &[]);
    assert!(
        msg.contains("`materials.melt.surface_tension`") && msg.contains("needed by"),
        "{msg}"
    );
    let msg = error_of(
        "jeske2023_table",
        &melt("surface_tension = [[300.0, 0.07], [400.0, 0.06]]"),
        &[],
    );
    assert!(
        msg.contains("`materials.melt.surface_tension`") && msg.contains("needs [heat]"),
        "{msg}"
    );
    // the bound at 0.7 sqrt(rho0 (2R)^3 / (2 pi gamma)) against dt_min = 1e-5 s
    let msg = error_of("jeske2023_bound", &melt("surface_tension = 1.0e8"), &[]);
    assert!(
        msg.contains("`time.dt_min`") && msg.contains("capillary_factor"),
        "{msg}"
    );
    // a wall's adhesion needs the surface tension, and is >= 0
    let adhesive = BASE.replace("max = [1.0, 1.0] }", "max = [1.0, 1.0] }\nadhesion = 0.05");
    let msg = error_of("adhesion_alone", &adhesive, &[]);
    assert!(
        msg.contains("`boundary[0].adhesion`") && msg.contains("needs [surface_tension]"),
        "{msg}"
    );
    let msg = error_of(
        "adhesion_negative",
        &format!("{}{table}", adhesive.replace("0.05", "-1.0")),
        &[],
    );
    assert!(
        msg.contains("`boundary[0].adhesion`") && msg.contains(">= 0"),
        "{msg}"
    );
    let msg = error_of(
        "surface_tension_none",
        &format!("{BASE}[surface_tension]\ntolerance = 0.1\n"),
        &[],
    );
    assert!(
        msg.contains("`surface_tension.tolerance`") && msg.contains("without a method"),
        "{msg}"
    );
}

/// Volume contraction: bad settings name their key; a density table needs [heat] and the
/// method; a program and a table do not go together; the stages the baselines do not take
/// are refused; lists that may be too short are warned of.
#[test]
fn volume_contraction_settings_name_their_key() {
    let table = "[volume_contraction]\nmethod = \"geometric\"\n";
    for (extra, key, reason) in [
        ("", "volume_contraction.rest_density_scale", "missing"),
        (
            "rest_density_scale = [[0.0, 2.0]]",
            "volume_contraction.rest_density_scale",
            "not 1",
        ),
        (
            "rest_density_scale = [[0.0, 1.0], [0.0, 0.5]]",
            "volume_contraction.rest_density_scale",
            "does not increase",
        ),
        (
            "rest_density_scale = [[0.0, 1.0], [1.0, -0.5]]",
            "volume_contraction.rest_density_scale",
            "must be > 0",
        ),
        (
            "rest_density_scale = [[0.0, 1.0]]\nrest_density = 5.0",
            "volume_contraction.rest_density",
            "unknown field",
        ),
    ] {
        let msg = error_of("vc_settings", &format!("{BASE}{table}{extra}\n"), &[]);
        assert!(
            msg.contains(&format!("`{key}`")) && msg.contains(reason),
            "{extra}: {msg}"
        );
    }
    // the baselines whose radius follows the particle distribution
    for (extra, key, reason) in [
        (
            "method = \"li_density\"\nrest_density_scale = [[0.0, 1.0]]\nsupport_cap = 0.001",
            "volume_contraction.support_cap",
            "at least the sampled support radius",
        ),
        (
            "method = \"li_density\"\nrest_density_scale = [[0.0, 1.0]]\ntarget_neighbours = 9",
            "volume_contraction.target_neighbours",
            "only `winchenbach2017`",
        ),
        (
            "method = \"winchenbach2017\"\nrest_density_scale = [[0.0, 1.0]]\ntarget_neighbours = 1",
            "volume_contraction.target_neighbours",
            "more than 1",
        ),
        (
            "method = \"winchenbach2017\"",
            "volume_contraction.rest_density_scale",
            "missing",
        ),
        (
            "method = \"li_density\"\nrest_density_scale = [[0.0, 1.0]]\n[viscosity]\n\
             method = \"weiler2018\"",
            "volume_contraction.method",
            "viscosity monaghan2005",
        ),
        (
            "method = \"winchenbach2017\"\nrest_density_scale = [[0.0, 1.0]]\n\
             [surface_tension]\nmethod = \"akinci2013\"",
            "volume_contraction.method",
            "akinci2013",
        ),
        (
            "method = \"li_density\"\nrest_density_scale = [[0.0, 1.0]]\n\
             [surface_tension]\nmethod = \"jeske2023\"",
            "volume_contraction.method",
            "jeske2023",
        ),
    ] {
        let text = format!("{BASE}[volume_contraction]\n{extra}\n");
        let msg = error_of("vc_baselines", &text, &[]);
        assert!(
            msg.contains(&format!("`{key}`")) && msg.contains(reason),
            "{extra}: {msg}"
        );
    }
    let melt = |density: &str, heat: bool, method: bool| {
        format!(
            "{}{}{}[materials.melt]\ndensity = {density}\nheat_capacity = 1000.0\n\
             conductivity = 1.0\n",
            BASE.replace(
                "max = [0.2, 0.2] }",
                "max = [0.2, 0.2] }\nmaterial = \"melt\""
            ),
            if heat { "[heat]\n" } else { "" },
            if method { table } else { "" },
        )
    };
    let rho = "[[300.0, 1000.0], [400.0, 900.0]]";
    for (heat, method) in [(false, true), (true, false)] {
        let msg = error_of("vc_table", &melt(rho, heat, method), &[]);
        assert!(
            msg.contains("`materials.melt.density`") && msg.contains("needs [heat]"),
            "{msg}"
        );
    }
    let both = melt(rho, true, true).replace(
        "method = \"geometric\"\n",
        "method = \"geometric\"\nrest_density_scale = [[0.0, 1.0]]\n",
    );
    let msg = error_of("vc_both", &both, &[]);
    assert!(msg.contains("both set the rest density"), "{msg}");
    // sampled at rho0 of the initial temperature (293.15 K: held below the table's first row)
    let file = common::scene_file("vc_table_ok", &melt(rho, true, true));
    let setup = scene::load(&file, &[]).unwrap();
    assert_eq!(setup.rest_density, 1000.0);
    assert!((setup.support_max / setup.h - (1000.0f64 / 900.0).sqrt()).abs() < 1e-12);
    // the 3D Figure 4 column at the default capacity
    let fig4 = common::repo_file("scenes/figures/fig4_column.toml");
    assert!(scene::warnings(&scene::load(&fig4, &[]).unwrap()).is_empty());
    let w = scene::warnings(&scene::load(&fig4, &["neighbours.capacity=64".into()]).unwrap());
    assert!(
        w.len() == 1 && w[0].contains("neighbours.capacity = 64"),
        "{w:?}"
    );
}
