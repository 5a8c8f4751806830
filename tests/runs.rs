//! Whole runs, with and without heat: the output contract, resume from a checkpoint, and an
//! unstable run's diagnosis.

mod common;

use common::case::{two_blocks, Case, CONDUCTING_WALL};
use smelt::render::{colormap, SavedRun};
use smelt::run::{run, RunOptions};
use smelt::scene;
use smelt::sim::Simulation;

const SCENE: &str = r#"
dimension = 2
particle_radius = 0.01
end_time = 0.2
[domain]
min = [-0.1, -0.1]
max = [1.1, 0.8]
[[fluid]]
name = "column"
shape = { type = "box", min = [0.0, 0.0], max = [0.2, 0.4] }
[[boundary]]
shape = { type = "box", min = [0.0, 0.0], max = [1.0, 0.7] }
[output]
interval = 0.05
checkpoint_every = 20
[[probe]]
name = "front"
type = "extent"
axis = "x"
[[probe]]
name = "p_bottom"
type = "field"
field = "pressure"
point = [0.1, 0.03]
[[probe]]
name = "volume"
type = "total"
quantity = "volume"
[[probe]]
name = "tank_load_x"
type = "force"
body = "boundary0"
axis = "x"
"#;

fn rows(path: &std::path::Path) -> Vec<String> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(str::to_string)
        .collect()
}

#[test]
fn outputs_and_resume() {
    let Some(ctx) = common::gpu() else { return };
    let file = common::scene_file("resume", SCENE);
    let setup = scene::load(&file, &[]).unwrap();
    let full = common::temp_dir("resume-full");
    let s = run(&ctx, &setup, &common::quiet_run(&full)).unwrap();
    assert_eq!(s.status, "completed");
    for f in [
        "stats.csv",
        "probes.csv",
        "run.json",
        "checkpoint.bin",
        "frames/frames.pvd",
        "frames/frame_00000.vtp",
    ] {
        assert!(full.join(f).exists(), "missing {f}");
    }
    let probes = rows(&full.join("probes.csv"));
    assert_eq!(probes[0], "time_s,front,p_bottom,volume,tank_load_x");
    assert!(probes.len() >= 5, "one probe row per output time");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(full.join("run.json")).unwrap()).unwrap();
    assert_eq!(json["summary"]["fluid_particles"], 200);
    // stop part-way (the last checkpoint is at a multiple of 20 steps), then resume to the end
    let part = common::temp_dir("resume-part");
    let stop = rows(&full.join("stats.csv"))[50]
        .split(',')
        .nth(1)
        .unwrap()
        .parse::<f64>()
        .unwrap();
    let r = common::stop_and_resume(&ctx, &setup, &part, stop, None);
    // the means of run.json cover the whole run, the part before the checkpoint included
    assert_eq!(r.steps, s.steps);
    assert_eq!(r.mean_pressure_iterations, s.mean_pressure_iterations);
    assert_eq!(r.mean_divergence_iterations, s.mean_divergence_iterations);
    let a = rows(&full.join("stats.csv"));
    let b = rows(&part.join("stats.csv"));
    assert_eq!(a.len(), b.len(), "same number of steps");
    // the wall time column differs; every simulated column is identical: the grid orders each
    // cell by particle index, so nothing in the step depends on thread scheduling
    for (ra, rb) in a.iter().zip(&b).skip(1) {
        let (va, vb): (Vec<&str>, Vec<&str>) = (ra.split(',').collect(), rb.split(',').collect());
        assert_eq!(va.len(), vb.len());
        assert_eq!(
            va[..va.len() - 1],
            vb[..vb.len() - 1],
            "resumed run differs at step {}",
            va[0]
        );
    }
    // the probes too, the force probe's interval means included (the stop falls inside an
    // output interval: the checkpoint carries the running sum, and the extra final row of the
    // stopped run is gone)
    assert_eq!(
        rows(&full.join("probes.csv")),
        rows(&part.join("probes.csv")),
        "resumed probes differ"
    );
    // resuming a finished run changes nothing: no step, no file rewritten
    let files = [
        "stats.csv",
        "probes.csv",
        "run.json",
        "checkpoint.bin",
        "frames/frames.pvd",
        "frames/boundary.vtp",
    ];
    let read = |d: &std::path::Path| files.map(|f| std::fs::read(d.join(f)).unwrap());
    let before = read(&part);
    let resume = RunOptions {
        resume: true,
        ..common::quiet_run(&part)
    };
    let again = run(&ctx, &setup, &resume).unwrap();
    assert_eq!(again.steps, r.steps);
    assert_eq!(again.mean_pressure_iterations, r.mean_pressure_iterations);
    assert!(
        read(&part) == before,
        "a finished run was rewritten by --resume"
    );
}

/// The same column with implicit viscosity (Weiler 2018, mu = 5 Pa s, so that its CG iterates):
/// stopped at step 50 and resumed from the checkpoint before it, every simulated column of
/// stats.csv (CG iterations and residual included) is bitwise the same as the uninterrupted
/// run's: the solve's warm start (dv) is sorted with the particles and kept in the checkpoint.
#[test]
fn a_run_with_implicit_viscosity_resumes_bitwise() {
    let Some(ctx) = common::gpu() else { return };
    let file = common::scene_file("resume-viscous", SCENE);
    let overrides = [
        "viscosity={method=\"weiler2018\"}".to_string(),
        "materials.water.viscosity=5.0".to_string(),
    ];
    let setup = scene::load(&file, &overrides).unwrap();
    let (full, _) = common::run_to_end(&ctx, &setup, "resume-viscous-full");
    let a = rows(&full.join("stats.csv"));
    let header: Vec<&str> = a[0].split(',').collect();
    let wall = header.iter().position(|h| *h == "wall_ms").unwrap();
    let iterations = header
        .iter()
        .position(|h| *h == "viscosity_iterations")
        .unwrap();
    let stop: f64 = a[50].split(',').nth(1).unwrap().parse().unwrap();
    let part = common::temp_dir("resume-viscous-part");
    common::stop_and_resume(&ctx, &setup, &part, stop, None);
    let b = rows(&part.join("stats.csv"));
    assert_eq!(a.len(), b.len(), "same number of steps");
    let simulated = |row: &str| -> Vec<String> {
        row.split(',')
            .enumerate()
            .filter(|(k, _)| *k != wall)
            .map(|(_, v)| v.to_string())
            .collect()
    };
    let mut solved = 0;
    for (ra, rb) in a.iter().zip(&b).skip(1) {
        assert_eq!(simulated(ra), simulated(rb), "resumed run differs: {rb}");
        solved += (ra
            .split(',')
            .nth(iterations)
            .unwrap()
            .parse::<u32>()
            .unwrap()
            > 0) as u32;
    }
    assert!(solved > 40, "the CG iterated in only {solved} steps");
}

/// The error of resuming the run in `out`.
fn resume_error(
    ctx: &smelt::gpu::GpuContext,
    setup: &scene::Setup,
    out: &std::path::Path,
) -> String {
    run(
        ctx,
        setup,
        &RunOptions {
            resume: true,
            ..common::quiet_run(out)
        },
    )
    .unwrap_err()
    .to_string()
}

#[test]
fn resume_without_checkpoint_says_so_and_creates_nothing() {
    let Some(ctx) = common::gpu() else { return };
    let file = common::scene_file("resume-none", SCENE);
    let setup = scene::load(&file, &[]).unwrap();
    let out = common::temp_dir("resume-none-out").join("never-run");
    let err = resume_error(&ctx, &setup, &out);
    assert!(
        err.contains("checkpoint.bin") && err.contains("no run to resume"),
        "{err}"
    );
    assert!(
        !out.exists(),
        "nothing is created for a run that did not start"
    );
}

/// A checkpoint of an earlier layout (SMELTCK1: arrays unnamed; SMELTCK2: without the step
/// control's counts) is refused with the reason, not misread.
#[test]
fn a_checkpoint_of_an_earlier_layout_is_refused() {
    let Some(ctx) = common::gpu() else { return };
    let setup = scene::load(&common::scene_file("resume-old", SCENE), &[]).unwrap();
    for magic in [b"SMELTCK1", b"SMELTCK2"] {
        let out = common::temp_dir("resume-old-out");
        let mut bytes = magic.to_vec();
        bytes.extend_from_slice(&2u64.to_le_bytes());
        bytes.extend_from_slice(b"{}");
        std::fs::write(out.join("checkpoint.bin"), bytes).unwrap();
        let err = resume_error(&ctx, &setup, &out);
        assert!(
            err.contains("earlier smelt") && err.contains("without --resume"),
            "{err}"
        );
    }
}

#[test]
fn unstable_run_stops_with_diagnosis_and_keeps_last_good_frame() {
    let Some(ctx) = common::gpu() else { return };
    // a time step far beyond CFL: the column explodes
    let text = SCENE.replace("end_time = 0.2", "end_time = 1.0\n[time]\ndt_min = 0.02\ndt_max = 0.05\ndt_initial = 0.05\n[pressure]\nmax_iterations = 5");
    let file = common::scene_file("unstable", &text);
    let setup = scene::load(&file, &[]).unwrap();
    let out = common::temp_dir("unstable-out");
    let err = run(&ctx, &setup, &common::quiet_run(&out)).unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("unstable at step") && msg.contains("particle"),
        "{msg}"
    );
    assert!(out.join("frames/last_good.vtp").exists());
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(json["summary"]["status"], "unstable");
}

/// A column too deep for its pressure solve at the step it is given: the 2D hydrostatic
/// column at half its particle radius (R = 5 mm, 60 rows) without step control, so at
/// dt_max = 5 ms. 100 Jacobi iterations cannot build its pressure, it compresses and
/// springs back, and the rebound's energy comes from the solver. Nothing is non-finite and
/// the density error stays under the diverging limit, so only the energy check sees it: the
/// run stops within its first 20 steps, names the energy and the way out, and keeps the last
/// good frame. (Without the check this run went on to 2 s and 28 % more mechanical energy
/// than it started with. With step control, the default, it runs to its end, but not yet
/// within tolerance: docs/design.md, "Step control".)
#[test]
fn energy_growth_stops_the_run() {
    let Some(ctx) = common::gpu() else { return };
    let setup = scene::load(
        &common::repo_file("scenes/validation/hydrostatic_2d.toml"),
        &[
            "particle_radius=0.005".to_string(),
            "time.control=false".to_string(),
        ],
    )
    .unwrap();
    let out = common::temp_dir("energy-out");
    let err = run(
        &ctx,
        &setup,
        &RunOptions {
            until: Some(0.2),
            ..common::quiet_run(&out)
        },
    )
    .unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("mechanical energy grew") && msg.contains("time.dt_max"),
        "{msg}"
    );
    let step: u32 = msg
        .split("unstable at step ")
        .nth(1)
        .and_then(|t| t.split(' ').next())
        .and_then(|t| t.parse().ok())
        .unwrap_or_else(|| panic!("no step in: {msg}"));
    assert!(step <= 20, "stopped only at step {step}");
    assert!(out.join("frames/last_good.vtp").exists());
}

/// A resting column stays at rest, also at a small step: the 2D hydrostatic column at
/// dt = 0.25 ms for 10 ms keeps its kinetic energy under 1e-3 of its potential energy above
/// the floor (measured 0.086 J of 706 J). Its sampling leaves it up to 1.5 % compressed in
/// the corners; without the initial relaxation (`pressure.initial_relaxation = 0`) the first
/// steps turn that into a 100 J kick. The relaxation keeps every particle's initial velocity.
#[test]
fn resting_column_stays_at_rest_at_a_small_step() {
    let Some(ctx) = common::gpu() else { return };
    let file = common::repo_file("scenes/validation/hydrostatic_2d.toml");
    let small_step = [
        "time.dt_max=0.00025",
        "time.dt_min=0.00025",
        "time.dt_initial=0.00025",
    ];
    let overrides: Vec<String> = small_step.iter().map(|s| s.to_string()).collect();
    let setup = scene::load(&file, &overrides).unwrap();
    let out = common::temp_dir("at-rest-small-step");
    run(
        &ctx,
        &setup,
        &RunOptions {
            until: Some(0.01),
            ..common::quiet_run(&out)
        },
    )
    .unwrap();
    let text = std::fs::read_to_string(out.join("stats.csv")).unwrap();
    let ke_max = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(4).unwrap().parse::<f64>().unwrap())
        .fold(0.0, f64::max);
    let potential: f64 = setup
        .fluid_positions
        .iter()
        .map(|x| setup.mass * setup.gravity.length() * x.y)
        .sum();
    assert!(
        ke_max < 1e-3 * potential,
        "kinetic energy {ke_max} J against {potential} J"
    );

    // a velocity that differs from particle to particle, so that a mix-up of the order shows
    let mut setup = setup;
    for (i, v) in setup.fluid_velocities.iter_mut().enumerate() {
        *v = glam::DVec3::new(0.001 * i as f64, -0.5, 0.0);
    }
    let mut sim = smelt::sim::Simulation::new(&ctx, &setup).unwrap();
    sim.prepare().unwrap();
    let frame = sim.read_frame(false).unwrap();
    for (id, v) in frame.values("velocity").chunks_exact(3).enumerate() {
        let want = setup.fluid_velocities[id].as_vec3().to_array();
        assert_eq!(
            v, want,
            "particle {id}: the relaxation changed its velocity"
        );
    }
    // ... while it did move particles (those next to the walls)
    let moved = frame
        .pos
        .iter()
        .zip(&setup.fluid_positions)
        .map(|(p, x)| (glam::Vec3::from_array(*p) - x.as_vec3()).length())
        .fold(0.0, f32::max);
    assert!(moved > 1e-5, "the relaxation moved no particle ({moved} m)");
}

/// The shipped demo scenes run to their end time on the default settings: no particle leaves
/// the domain, nothing diverges. The melt drop on its conducting plate also keeps the
/// enthalpy of fluid plus plate (f32 sums: within 1e-5 of it) while heat flows into the plate.
#[test]
fn shipped_demo_scenes_run_to_their_end() {
    let Some(ctx) = common::gpu() else { return };
    for name in ["dam_break", "melt_on_cold_plate_2d"] {
        let setup = scene::load(&common::repo_file(&format!("scenes/{name}.toml")), &[]).unwrap();
        let out = common::temp_dir(&format!("demo-{name}"));
        let s =
            run(&ctx, &setup, &common::quiet_run(&out)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(
            s.time >= setup.scene.end_time,
            "{name}: stopped at {} s",
            s.time
        );
        if name == "melt_on_cold_plate_2d" {
            let text = std::fs::read_to_string(out.join("stats.csv")).unwrap();
            let mut lines = text.lines();
            let head: Vec<&str> = lines.next().unwrap().split(',').collect();
            let col = |c: &str| head.iter().position(|h| *h == c).unwrap();
            let (fluid, wall) = (col("enthalpy_J"), col("wall_enthalpy_J"));
            let rows: Vec<Vec<f64>> = lines
                .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
                .collect();
            let total = |r: &Vec<f64>| r[fluid] + r[wall];
            let (first, last) = (&rows[0], rows.last().unwrap());
            let drift = (total(last) - total(first)) / total(first).abs();
            assert!(drift.abs() < 1e-5, "enthalpy drift {drift}");
            assert!(
                last[wall] - first[wall] > 1e3,
                "no heat went into the plate"
            );
        }
    }
}

#[test]
fn a_fresh_run_replaces_the_frames_of_an_earlier_one() {
    let Some(ctx) = common::gpu() else { return };
    let file = common::scene_file("fresh", SCENE);
    let setup = scene::load(&file, &[]).unwrap();
    let out = common::temp_dir("fresh-out");
    let go = |until: f64| {
        run(
            &ctx,
            &setup,
            &RunOptions {
                until: Some(until),
                ..common::quiet_run(&out)
            },
        )
        .unwrap()
    };
    let frames = |d: &std::path::Path| {
        let mut v: Vec<String> = std::fs::read_dir(d.join("frames"))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with("frame_"))
            .collect();
        v.sort();
        v
    };
    go(0.2);
    assert_eq!(frames(&out).len(), 5, "frames at 0, 0.05, .., 0.2 s");
    let mine = out.join("frames").join("notes.txt");
    std::fs::write(&mine, "the user's").unwrap();
    // pictures `smelt render` made of the earlier run's frames, and one of the user's
    let render = out.join("render");
    std::fs::create_dir_all(&render).unwrap();
    for name in ["montage.png", "run.gif", "frame_00004.png", "mine.png"] {
        std::fs::write(render.join(name), "a picture").unwrap();
    }
    go(0.05);
    // the shorter run's frames only, as its frames.pvd lists them; the user's files stay
    assert_eq!(frames(&out), ["frame_00000.vtp", "frame_00001.vtp"]);
    let pvd = std::fs::read_to_string(out.join("frames/frames.pvd")).unwrap();
    assert_eq!(pvd.matches("frame_").count(), 2, "{pvd}");
    assert!(mine.exists());
    let left: Vec<String> = std::fs::read_dir(&render)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(left, ["mine.png"], "the earlier run's pictures stay");
    // a run that cannot start (its stats.csv cannot be written) leaves the earlier run whole
    let stats = out.join("stats.csv");
    std::fs::remove_file(&stats).unwrap();
    std::fs::create_dir(&stats).unwrap();
    let failed = run(&ctx, &setup, &common::quiet_run(&out));
    assert!(failed.is_err());
    assert_eq!(frames(&out), ["frame_00000.vtp", "frame_00001.vtp"]);
}

/// A run with heat writes temperature, enthalpy and liquid fraction into its frames and
/// stats.csv, and its live temperature picture equals the one rendered from the saved frame;
/// conducting walls are coloured by their temperature in both.
#[test]
fn heat_outputs_and_temperature_pictures() {
    let Some(ctx) = common::gpu() else { return };
    let file = two_blocks(2, CONDUCTING_WALL, "conductor")
        .table("output", "interval = 0.5")
        .table(
            "render",
            "field = \"temperature\"\nsize = [240, 160]\nrange = [290.0, 410.0]",
        )
        .file("heat-run");
    let setup = scene::load(&file, &[]).unwrap();
    let out = common::temp_dir("heat-run-out");
    run(
        &ctx,
        &setup,
        &RunOptions {
            until: Some(1.0),
            render: true,
            ..common::quiet_run(&out)
        },
    )
    .unwrap();
    let stats = std::fs::read_to_string(out.join("stats.csv")).unwrap();
    let header = stats.lines().next().unwrap();
    assert!(header.ends_with(
        "temperature_min_K,temperature_mean_K,temperature_max_K,enthalpy_J,liquid_fraction,heat_iterations,\
         wall_temperature_min_K,wall_temperature_max_K,wall_enthalpy_J"
    ));
    // the walls start at 400 K and give heat to the blocks (those far from them keep 400 K)
    let last_row: Vec<f64> = stats
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let n = last_row.len();
    assert!(
        last_row[n - 3] > 293.0 && last_row[n - 3] < 399.0 && last_row[n - 2] <= 400.001,
        "wall temperatures {:?}",
        &last_row[n - 3..]
    );
    let saved = SavedRun::open(&out, &[]).unwrap();
    let last = saved.frames.len() - 1;
    let frame = out.join("frames").join(&saved.frames[last].1);
    let (_, t) = smelt::output::vtk::read_frame(&frame, "temperature").unwrap();
    assert!(
        t.iter().all(|&t| (293.0..401.0).contains(&t)),
        "temperatures {t:?}"
    );
    smelt::output::vtk::read_frame(&frame, "liquid_fraction").unwrap();
    let mut r = saved.renderer(&ctx).unwrap();
    let boundary = saved.boundary(&ctx, &r).unwrap();
    let again = saved.render(&ctx, &mut r, boundary.as_ref(), last).unwrap();
    let png = frame.with_extension("png");
    let live = image::open(&png).unwrap().to_rgba8();
    let worst = common::worst_level(&live, &again);
    assert!(
        worst <= 1,
        "live and saved temperature pictures differ by {worst} levels"
    );
    // the bottom wall's particles, at their centres, in their temperature's colour
    let walls = out
        .join("frames")
        .join(saved.frames[last].1.replace("frame_", "walls_"));
    let (wpos, wt) = smelt::output::vtk::read_frame(&walls, "temperature").unwrap();
    let mut checked = 0;
    for (p, &t) in wpos.iter().zip(&wt) {
        if !(0.05..0.15).contains(&p[0]) || p[1] > -0.01 || p[1] < -0.02 {
            continue;
        }
        let (x, y, _) = r.view.project(glam::Vec3::from(*p), 240, 160);
        let got = live.get_pixel(x as u32, y as u32).0;
        let c = colormap::lookup(&r.table, (t - 290.0) / 120.0);
        for k in 0..3 {
            let want = colormap::to_u8(c[k]) as i32;
            assert!(
                (got[k] as i32 - want).abs() <= 2,
                "wall particle at {p:?} ({t} K): pixel {got:?}, colour map {c:?}"
            );
        }
        checked += 1;
    }
    assert!(checked >= 5, "{checked} wall particles checked");
}

/// With flow and heat (the sort permutes the thermal arrays), a held body and conducting walls
/// (their enthalpy checkpointed), a run resumed from a checkpoint gives the same stats, bit for
/// bit, as an uninterrupted one.
#[test]
fn heat_run_resumes_bitwise() {
    let Some(ctx) = common::gpu() else { return };
    let file = two_blocks(2, CONDUCTING_WALL, "conductor")
        .replace("[flow]\nenabled = false\n", "")
        .replace("dt_max = 1.0\n", "dt_max = 0.005\n")
        .replace(
            "temperature = 353.15\n",
            "temperature = 353.15\nhold_temperature = true\n",
        )
        .table("output", "interval = 0.1\ncheckpoint_every = 10")
        .file("heat-resume");
    let setup = scene::load(&file, &[]).unwrap();
    let rows = |dir: &std::path::Path| -> Vec<Vec<String>> {
        std::fs::read_to_string(dir.join("stats.csv"))
            .unwrap()
            .lines()
            .map(|l| l.split(',').map(String::from).collect())
            .collect()
    };
    let full = common::temp_dir("heat-resume-full");
    run(
        &ctx,
        &setup,
        &RunOptions {
            until: Some(0.3),
            ..common::quiet_run(&full)
        },
    )
    .unwrap();
    // the walls' thermal frames beside the fluid's: 0, 0.1, 0.2, 0.3 s
    let walls = std::fs::read_to_string(full.join("frames/walls.pvd")).unwrap();
    assert_eq!(walls.matches("walls_0000").count(), 4, "{walls}");
    let last = std::fs::read(full.join("frames/walls_00003.vtp")).unwrap();
    assert!(String::from_utf8_lossy(&last).contains("Name=\"temperature\""));
    let a = rows(&full);
    let wall = a[0].iter().position(|c| c == "wall_ms").unwrap();
    let stop: f64 = a[35][1].parse().unwrap();
    let part = common::temp_dir("heat-resume-part");
    common::stop_and_resume(&ctx, &setup, &part, stop, Some(0.3));
    let b = rows(&part);
    assert_eq!(a.len(), b.len(), "same number of steps");
    for (ra, rb) in a.iter().zip(&b).skip(1) {
        for (k, (x, y)) in ra.iter().zip(rb).enumerate() {
            assert!(
                k == wall || x == y,
                "step {}: column {} differs: {x} vs {y}",
                ra[0],
                a[0][k]
            );
        }
    }
}

/// A conducting wall that diverges (the explicit step 40 times over its limit, the slow fluid
/// beside it stable) stops the run with a diagnosis naming the wall temperature.
#[test]
fn diverging_wall_is_diagnosed() {
    let Some(ctx) = common::gpu() else { return };
    let file = Case::new(2, 0.01, 100.0)
        .domain(&[-0.1, -0.1], &[0.3, 0.3])
        .table("flow", "enabled = false")
        .table("heat", "explicit_dt_factor = 1.0")
        .table("time", "dt_max = 10.0")
        .table(
            "materials.slow",
            "density = 1000.0\nheat_capacity = 1000.0\nconductivity = 0.01",
        )
        .table(
            "materials.fast",
            "density = 1000.0\nheat_capacity = 1000.0\nconductivity = 1000.0",
        )
        .fluid_box(&[0.0, 0.0], &[0.2, 0.1])
        .line("material = \"slow\"\ntemperature = 350.0")
        .boundary_box(&[0.0, 0.0], &[0.2, 0.2])
        .line("material = \"fast\"\ntemperature = 300.0\nlayers = 3")
        .file("heat-wall-diverges");
    let setup = scene::load(&file, &[]).unwrap();
    let mut sim = Simulation::new(&ctx, &setup).unwrap();
    sim.prepare().unwrap();
    let err = (0..2000)
        .find_map(|_| sim.step().err())
        .expect("the wall diverges")
        .to_string();
    assert!(
        err.contains("conducting wall temperature out of range")
            && err.contains("explicit_dt_factor"),
        "{err}"
    );
}
