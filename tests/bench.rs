//! `smelt bench all --quick` (accuracy, scaling, stability, pairs, viscosity, volume), as a user runs it: the
//! files each writes and their columns (not the timings), and the one verdict a quick sweep
//! can check.

mod common;

use std::path::Path;
use std::process::Command;

fn smelt(args: &[&str]) {
    smelt_with(args, &[]);
}

fn smelt_with(args: &[&str], env: &[(&str, &str)]) {
    let out = Command::new(env!("CARGO_BIN_EXE_smelt"))
        .args(args)
        .envs(env.iter().copied())
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "smelt {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The CSV's data rows as maps from column name to value, after `#` comment lines.
fn csv(path: &Path, header: &str) -> Vec<std::collections::HashMap<String, String>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let head = lines.next().unwrap();
    assert_eq!(head, header, "{}", path.display());
    let names: Vec<&str> = head.split(',').collect();
    lines
        .map(|l| {
            // a quoted last column may hold commas
            let mut v: Vec<String> = l.splitn(names.len(), ',').map(String::from).collect();
            v.resize(names.len(), String::new());
            names.iter().map(|n| n.to_string()).zip(v).collect()
        })
        .collect()
}

/// A chart's PNG of 800 x 500 and, beside it, its SVG.
fn chart(path: &Path) {
    let img = image::open(path).unwrap();
    assert_eq!(
        (img.width(), img.height()),
        (800, 500),
        "{}",
        path.display()
    );
    let svg = path.with_extension("svg");
    let text = std::fs::read_to_string(&svg).unwrap_or_else(|e| panic!("{}: {e}", svg.display()));
    assert!(
        text.starts_with("<svg") && text.trim_end().ends_with("</svg>"),
        "{}",
        svg.display()
    );
}

#[test]
fn quick_accuracy_scaling_stability_and_pairs_write_their_files() {
    if common::gpu().is_none() {
        return;
    }
    let dir = common::temp_dir("bench-quick");
    let out = |s: &str| dir.join(s).to_string_lossy().into_owned();

    // the three suites in one command, each into its folder
    smelt(&["bench", "all", "--quick", "--out", dir.to_str().unwrap()]);
    let acc = dir.join("accuracy");
    let rows = csv(
        &acc.join("accuracy.csv"),
        "case,method,resolution_m,tolerance,tolerance_key,particles,steps,wall_s,gpu_s,error,error_metric",
    );
    // 3 fluid cases x 3 resolutions x 2 tolerances; 3 heat cases x 2 solvers x 3 x 2;
    // Poiseuille and Couette: 2 Laplacians x 1 resolution x 2 tolerances
    assert_eq!(rows.len(), 18 + 36 + 4 + 4);
    for r in &rows {
        let e: f64 = r["error"].parse().unwrap();
        assert!(e.is_finite() && e > 0.0, "{r:?}");
        assert!(r["wall_s"].parse::<f64>().unwrap() > 0.0);
        assert!(r["particles"].parse::<u32>().unwrap() > 0);
    }
    for (case, runs) in [
        ("hydrostatic_2d", 6),
        ("hydrostatic_3d", 6),
        ("dam_break_2d", 6),
        ("semi_infinite_conduction_2d", 12),
        ("stefan_2d", 12),
        ("wall_contact_2d", 12),
        ("poiseuille_2d", 4),
        ("couette_2d", 4),
    ] {
        chart(&acc.join(format!("accuracy_{case}.png")));
        assert_eq!(rows.iter().filter(|r| r["case"] == case).count(), runs);
        // the solution against the reference where it is a curve
        let solution = acc.join(format!("solution_{case}.png"));
        if [
            "hydrostatic_2d",
            "hydrostatic_3d",
            "dam_break_2d",
            "stefan_2d",
        ]
        .contains(&case)
        {
            chart(&solution);
        } else {
            assert!(!solution.exists(), "{}", solution.display());
        }
    }
    let md = std::fs::read_to_string(acc.join("accuracy.md")).unwrap();
    assert!(
        md.contains("## dam_break_2d") && md.contains("| yes |"),
        "{md}"
    );

    let sc = dir.join("scaling");
    let rows = csv(
        &sc.join("scaling.csv"),
        "radius_m,particles,steps,ms_per_step,particle_updates_per_s,pressure_iterations,divergence_iterations",
    );
    assert_eq!(rows.len(), 3);
    let text = std::fs::read_to_string(sc.join("scaling.csv")).unwrap();
    assert!(text.starts_with("# ms_per_step = "), "{text}");
    for f in ["scaling.png", "scaling_updates.png", "stages.png"] {
        chart(&sc.join(f));
    }

    // without timestamp queries, whole steps timed on the host
    smelt_with(
        &["bench", "scaling", "--quick", "--out", &out("host")],
        &[("SMELT_TIMESTAMPS", "0")],
    );
    let run_json =
        std::fs::read_to_string(dir.join("host").join("runs").join("r0.04").join("run.json"))
            .unwrap();
    let json: serde_json::Value = serde_json::from_str(&run_json).unwrap();
    let stages = json["stage_ms_per_step"].as_object().unwrap();
    assert_eq!(
        stages.keys().collect::<Vec<_>>(),
        vec![smelt::run::HOST_STAGE]
    );
    assert!(stages[smelt::run::HOST_STAGE].as_f64().unwrap() > 0.0);
    assert!(json["stage_timing"].as_str().unwrap().starts_with("host"));

    let st = dir.join("stability");
    let rows = csv(
        &st.join("stability.csv"),
        "sweep,method,parameter,value,dt_s,stable,steps,reason",
    );
    // viscosity: 3 methods x 2 values x 2 steps; heat: 2 methods x 1 value x 2 steps; pressure:
    // 3 methods x 1 value x 2 steps; surface tension: 3 methods x 1 value x 2 steps; volume
    // contraction: 5 methods x 1 value x 1 step
    assert_eq!(rows.len(), 33);
    let verdict_of = |sweep: &str, method: Option<&str>, value: &str, dt: &str| {
        rows.iter()
            .find(|r| {
                r["sweep"] == sweep
                    && method.is_none_or(|m| r["method"] == m)
                    && r["value"] == value
                    && r["dt_s"] == dt
            })
            .map(|r| r["stable"] == "true")
            .unwrap()
    };
    // explicit viscosity, either form: stable at mu = 10 Pa s and a small step; at 10^4 Pa s
    // (nu = 10 m^2/s, h^2 / nu = 0.6 ms for R = 20 mm) it blows up at either step; the
    // implicit Weiler 2018 holds at both
    for explicit in ["monaghan2005 (explicit)", "weiler2018 (explicit form)"] {
        let verdict = |value: &str, dt: &str| verdict_of("viscosity", Some(explicit), value, dt);
        assert!(verdict("10", "0.00025"), "{explicit}");
        assert!(!verdict("10000", "0.00025"), "{explicit}");
        assert!(!verdict("10000", "0.004"), "{explicit}");
    }
    for dt in ["0.00025", "0.004"] {
        assert!(verdict_of(
            "viscosity",
            Some("weiler2018 (implicit)"),
            "10000",
            dt
        ));
    }
    // conduction at lambda = 1 W/(m K), R = 1 mm: explicit stable at 0.25 s, not at 4 s
    // (4 alpha dt / h^2 = 1); implicit stable at both
    let explicit = Some("explicit (uncapped)");
    assert!(verdict_of("heat", explicit, "1", "0.25"));
    assert!(!verdict_of("heat", explicit, "1", "4"));
    assert!(verdict_of("heat", Some("implicit"), "1", "4"));
    // a water drop at rest at mu = 0.1 Pa s: the implicit cohesion without its step bound
    // stays at rest at 0.15 of the capillary bound, not at 2.4 times it
    let jeske = Some("jeske2023 frozen weights (no capillary bound)");
    assert!(verdict_of("surface_tension", jeske, "0.1", "0.00002"));
    assert!(!verdict_of("surface_tension", jeske, "0.1", "0.00032"));
    // the Figure 4 column over its first second: the radius from a target neighbour count
    // grows at the free surface until it passes the grid's reach (measured: step 138); capped,
    // and the geometric radius, hold
    let vc = |method: &str| verdict_of("volume_contraction", Some(method), "0.5", "0.002");
    assert!(!vc("winchenbach2017"));
    assert!(vc("winchenbach2017 cap"));
    assert!(vc("geometric (the seed)"));
    for f in [
        "stability_heat_1.png",
        "stability_heat_2.png",
        "stability_viscosity_1.png",
        "stability_viscosity_2.png",
        "stability_viscosity_3.png",
        "stability_pressure_1.png",
        "stability_pressure_2.png",
        "stability_pressure_3.png",
        "stability_surface_tension_1.png",
        "stability_surface_tension_2.png",
        "stability_surface_tension_3.png",
        "stability_volume_contraction_1.png",
        "stability_volume_contraction_5.png",
        "stability_volume_contraction_height.png",
        "stability_volume_contraction_support_radius_max_m.png",
    ] {
        chart(&st.join(f));
    }

    // one pass over the neighbours, six ways, each checked against the CPU sum
    let rows = csv(
        &dir.join("pairs").join("pairs.csv"),
        "variant,particles,neighbours,loop_length,ms_per_pass_best,ms_per_pass_median,max_error",
    );
    let variants: Vec<&str> = rows.iter().map(|r| r["variant"].as_str()).collect();
    assert_eq!(
        variants,
        [
            "list",
            "indices_only",
            "list_vec4",
            "fluid_neighbours",
            "block_union",
            "textures"
        ]
    );
    let num =
        |r: &std::collections::HashMap<String, String>, k: &str| -> f64 { r[k].parse().unwrap() };
    for r in &rows {
        assert_eq!(r["particles"], "1000", "{r:?}");
        // particles of the jittered lattice have up to 32 neighbours, 26 on average inside,
        // fewer at the surface (about 23 on average at 10^3)
        assert!((10.0..=32.0).contains(&num(r, "neighbours")), "{r:?}");
        assert!(
            num(r, "max_error") <= smelt::bench::pairs::TOLERANCE,
            "{r:?}"
        );
        assert!(num(r, "ms_per_pass_best") > 0.0, "{r:?}");
    }
    // a block of 8 visits the union of its members' neighbours: more than each one's own
    assert!(num(&rows[4], "loop_length") > num(&rows[0], "loop_length"));

    // the implicit viscosity's cost: one coarse size; at nu = 5 m^2/s the CG iterates, and its
    // stage takes part of the step's GPU time
    let rows = csv(
        &dir.join("viscosity").join("viscosity.csv"),
        "radius_m,particles,steps,ms_per_step,cg_iterations,viscosity_ms_per_step,\
         viscosity_share,ms_per_cg_iteration,pressure_iterations,ms_per_pressure_iteration",
    );
    assert_eq!(rows.len(), 1);
    let r = &rows[0];
    assert!(num(r, "cg_iterations") >= 1.0, "{r:?}");
    let share = num(r, "viscosity_share");
    assert!(share > 0.0 && share < 1.0, "{r:?}");
    assert!(dir.join("viscosity").join("viscosity.md").exists());

    // the seed's Figure 4 in 2D: one row per frame, the top following the rest density
    let vol = dir.join("volume");
    let rows = csv(
        &vol.join("volume.csv"),
        "scene,time_s,factor,top_m,top_at_rest_m,support_max_m",
    );
    assert_eq!(rows.len(), 101);
    let half = rows.iter().find(|r| num(r, "time_s") >= 2.4).unwrap();
    assert_eq!(num(half, "factor"), 0.5);
    let ratio = num(half, "top_m") / num(half, "top_at_rest_m");
    assert!((ratio - 2.0).abs() < 0.1, "{half:?}");
    chart(&vol.join("volume_height.png"));
    assert!(vol.join("fig4_column_2d.png").exists());
    // the two cooling melts' pictures and volume tables
    let md = std::fs::read_to_string(vol.join("volume.md")).unwrap();
    for (png, scene) in [
        ("shrinking_melt.png", "shrinking_melt_2d.toml"),
        ("solidifying_droplet.png", "solidifying_droplet_2d.toml"),
    ] {
        assert!(vol.join(png).exists(), "{png}");
        assert!(md.contains(scene), "volume.md without {scene}");
    }
}
