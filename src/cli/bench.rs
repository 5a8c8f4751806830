//! `smelt bench`: the reference 3D dam break at several sizes (or offscreen pictures), and the
//! suites: accuracy, scaling, stability, pairs, all.

use super::{positive_radius, positive_time, AdapterArg};
use anyhow::{Context, Result};
use clap::Subcommand;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct BenchArgs {
    #[command(subcommand)]
    suite: Option<BenchSuite>,
    #[arg(long, default_value = "scenes/bench/dam_break_3d.toml")]
    scene: PathBuf,
    /// Particle radii (m), separated by commas: `--radii 0.025,0.016`.
    #[arg(long, value_delimiter = ',', value_parser = positive_radius, default_values_t = vec![0.025, 0.016, 0.0125])]
    radii: Vec<f64>,
    /// Simulated time per size (s, > 0). Default: the scene's end_time.
    #[arg(long, value_parser = positive_time)]
    until: Option<f64>,
    /// Folder for the runs' outputs and bench.json.
    #[arg(long, default_value = "out/bench")]
    out: PathBuf,
    /// Time offscreen pictures of this many particles at 1920x1080 (supersampling 1x1 and
    /// 2x2) instead.
    #[arg(long, value_name = "PARTICLES")]
    render: Option<u32>,
    #[command(flatten)]
    adapter: AdapterArg,
}

#[derive(Subcommand)]
pub enum BenchSuite {
    /// Each validation case over a ladder of resolutions and solver tolerances: its error
    /// against the reference, and the cost. Writes accuracy.csv, accuracy_<case>.png (and .svg),
    /// accuracy.md.
    Accuracy {
        /// Cases by name (default: all): hydrostatic_2d, hydrostatic_3d, dam_break_2d,
        /// semi_infinite_conduction_2d, stefan_2d, wall_contact_2d, poiseuille_2d, couette_2d.
        cases: Vec<String>,
        #[command(flatten)]
        common: SuiteArgs,
    },
    /// The 3D dam break over particle counts: ms/step and particle updates/s against N with
    /// the fitted growth exponent, GPU ms per stage. Writes scaling.csv and charts (PNG and SVG).
    Scaling {
        #[arg(long, default_value = "scenes/bench/dam_break_3d.toml")]
        scene: PathBuf,
        #[command(flatten)]
        common: SuiteArgs,
    },
    /// The registered stability sweeps (method x parameter x fixed dt): a stable/unstable map
    /// per method. Writes stability.csv and stability_<sweep>_<n>.png (and .svg).
    Stability {
        /// Sweeps by name (default: all): viscosity, heat, pressure.
        sweeps: Vec<String>,
        #[command(flatten)]
        common: SuiteArgs,
    },
    /// The implicit viscosity (Weiler 2018) in a viscous 3D dam break (nu = 5 m^2/s, the
    /// reference's block) at two sizes: CG iterations and GPU ms per step, its share of the
    /// step, ms per CG iteration against ms per pressure iteration. Writes viscosity.csv and
    /// viscosity.md.
    Viscosity {
        #[arg(long, default_value = "scenes/bench/dam_break_3d.toml")]
        scene: PathBuf,
        #[command(flatten)]
        common: SuiteArgs,
    },
    /// The seed's Figure 4: a column whose rest density is halved and doubled back (volume
    /// contraction), in 2D and 3D (--quick: 2D): its top over time against the program's, a
    /// row of pictures per scene. Writes volume.csv, volume_height.png (and .svg),
    /// fig4_<scene>.png, volume.md.
    Volume {
        #[command(flatten)]
        common: SuiteArgs,
    },
    /// One pass over the neighbours (a DFSPH Jacobi-type sum, 8000 particles on a jittered
    /// lattice, 1000 with --quick) read six ways: per-particle lists, indices only, vec4 lists in nested loops
    /// and through the pair passes' loop, union lists per 8 particles, textures; each checked
    /// against a CPU sum. Writes pairs.csv and pairs.md.
    Pairs {
        #[command(flatten)]
        common: SuiteArgs,
    },
    /// accuracy, scaling, stability, pairs, viscosity and volume in turn, into DIR/accuracy,
    /// DIR/scaling, DIR/stability, DIR/pairs, DIR/viscosity, DIR/volume (the committed figures: `smelt bench all --out benches/results`).
    All {
        #[arg(long, default_value = "scenes/bench/dam_break_3d.toml")]
        scene: PathBuf,
        #[command(flatten)]
        common: SuiteArgs,
    },
}

#[derive(clap::Args, Clone)]
pub struct SuiteArgs {
    /// Sizes for a quick check (CI): coarse, short, few runs. The committed figures come from
    /// the full mode.
    #[arg(long)]
    quick: bool,
    /// Folder for the results (CSV, charts, summary); the runs go to its runs/. Default:
    /// out/bench/<suite>.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Where the validation cases' scenes and reference data are.
    #[arg(long, default_value = "scenes/validation")]
    cases_dir: PathBuf,
    #[command(flatten)]
    adapter: AdapterArg,
}

impl SuiteArgs {
    fn out(&self, suite: &str) -> Result<PathBuf> {
        let out = self
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("out/bench").join(suite));
        std::fs::create_dir_all(&out)
            .with_context(|| format!("cannot create {}", out.display()))?;
        Ok(out)
    }
}

/// Picks registered entries by name (all when none are named).
fn pick<'a, T>(
    all: &'a [T],
    names: &[String],
    name: fn(&T) -> &str,
    what: &str,
) -> Result<Vec<&'a T>> {
    if names.is_empty() {
        return Ok(all.iter().collect());
    }
    names
        .iter()
        .map(|n| {
            all.iter().find(|c| name(c) == n).ok_or_else(|| {
                let known: Vec<&str> = all.iter().map(name).collect();
                anyhow::anyhow!("no {what} `{n}`; known: {}", known.join(", "))
            })
        })
        .collect()
}

fn bench_suite(suite: BenchSuite) -> Result<()> {
    use smelt::bench::{self, accuracy, stability};
    let mut written = Vec::new();
    match suite {
        BenchSuite::Accuracy { cases, common } => {
            let picked = pick(accuracy::CASES, &cases, |c| c.name, "case")?;
            let ctx = common.adapter.context()?;
            let out = common.out("accuracy")?;
            let mut rows = Vec::new();
            for case in picked {
                eprintln!("accuracy: {} ...", case.name);
                rows.extend(accuracy::run_case(
                    &ctx,
                    &common.cases_dir,
                    case,
                    common.quick,
                    &out,
                )?);
            }
            written.extend(accuracy::write(&out, &rows, &ctx.describe())?);
        }
        BenchSuite::Scaling { scene, common } => {
            let ctx = common.adapter.context()?;
            let out = common.out("scaling")?;
            let (radii, until) = if common.quick {
                (&bench::QUICK_SCALING_RADII[..], bench::QUICK_SCALING_UNTIL)
            } else {
                (&bench::SCALING_RADII[..], bench::SCALING_UNTIL)
            };
            let rows = bench::dam_break(&ctx, &scene, radii, Some(until), &out.join("runs"))?;
            let (b, _) = bench::growth(&rows);
            println!("{}", bench::table(&rows, &ctx.describe()));
            println!("ms per step grows as N^{b:.3}");
            written.extend(bench::write_scaling(&out, &rows, &ctx.describe())?);
        }
        BenchSuite::Viscosity { scene, common } => {
            use smelt::bench::viscosity;
            let ctx = common.adapter.context()?;
            let out = common.out("viscosity")?;
            let (radii, until) = if common.quick {
                (&viscosity::QUICK_RADII[..], viscosity::QUICK_UNTIL)
            } else {
                (&viscosity::RADII[..], viscosity::UNTIL)
            };
            let rows = viscosity::run_sizes(&ctx, &scene, radii, until, &out)?;
            written.extend(viscosity::write(&out, &rows, &ctx.describe())?);
        }
        BenchSuite::All { scene, common } => {
            let root = common
                .out
                .clone()
                .unwrap_or_else(|| PathBuf::from("out/bench"));
            let inside = |name: &str| SuiteArgs {
                out: Some(root.join(name)),
                ..common.clone()
            };
            bench_suite(BenchSuite::Accuracy {
                cases: Vec::new(),
                common: inside("accuracy"),
            })?;
            bench_suite(BenchSuite::Scaling {
                scene: scene.clone(),
                common: inside("scaling"),
            })?;
            bench_suite(BenchSuite::Stability {
                sweeps: Vec::new(),
                common: inside("stability"),
            })?;
            bench_suite(BenchSuite::Pairs {
                common: inside("pairs"),
            })?;
            bench_suite(BenchSuite::Viscosity {
                scene,
                common: inside("viscosity"),
            })?;
            bench_suite(BenchSuite::Volume {
                common: inside("volume"),
            })?;
        }
        BenchSuite::Volume { common } => {
            use smelt::bench::volume;
            let ctx = common.adapter.context()?;
            let out = common.out("volume")?;
            let count = if common.quick {
                1
            } else {
                volume::SCENES.len()
            };
            let scenes: Vec<PathBuf> = volume::SCENES[..count].iter().map(PathBuf::from).collect();
            let results = volume::run(&ctx, &scenes, &out)?;
            written.extend(results.pictures);
            // the bench block at 29 791 particles, 3 rounds of 10 builds; --quick: 1000
            let (radius, rounds, builds) = if common.quick {
                (0.05, 1, 2)
            } else {
                (0.016, 3, 10)
            };
            let lists = smelt::bench::mixed_radii::run(
                &ctx,
                std::path::Path::new(volume::LISTS_SCENE),
                Some(radius),
                rounds,
                builds,
            )?;
            // the cooling melts to their ends, or with --quick to their `quick`
            let mut shrinkage = Vec::new();
            for scene in &volume::COOLING {
                let until = common.quick.then_some(scene.quick);
                let (rows, picture) = volume::cooling(&ctx, scene, until, &out)?;
                written.push(picture);
                shrinkage.push((scene, rows));
            }
            written.extend(volume::write(
                &out,
                &results.rows,
                &results.runs,
                &lists,
                &shrinkage,
                &ctx.describe(),
            )?);
        }
        BenchSuite::Pairs { common } => {
            use smelt::bench::pairs;
            let ctx = common.adapter.context()?;
            let out = common.out("pairs")?;
            // 10^3 or 20^3 particles, 3 or 15 timed submissions of 20 passes
            let (side, repeats) = if common.quick { (10, 3) } else { (20, 15) };
            let rows = pairs::run(&ctx, side, repeats)?;
            println!("{}", pairs::table(&rows, &ctx.describe()));
            written.extend(pairs::write(&out, &rows, &ctx.describe())?);
            if let Some(bad) = rows.iter().find(|r| r.max_error > pairs::TOLERANCE) {
                anyhow::bail!(
                    "bench pairs: variant {} deviates from the CPU sum by {:.2e} (tolerance {:.0e})",
                    bad.variant,
                    bad.max_error,
                    pairs::TOLERANCE
                );
            }
        }
        BenchSuite::Stability { sweeps, common } => {
            let picked = pick(stability::SWEEPS, &sweeps, |s| s.name, "sweep")?;
            let ctx = common.adapter.context()?;
            let out = common.out("stability")?;
            let mut rows = Vec::new();
            for sweep in picked {
                eprintln!("stability: {} ...", sweep.name);
                rows.extend(stability::run_sweep(
                    &ctx,
                    &common.cases_dir,
                    sweep,
                    common.quick,
                    &out,
                )?);
            }
            written.extend(stability::write(&out, &rows, &ctx.describe())?);
        }
    }
    for w in written {
        println!("{}", w.display());
    }
    Ok(())
}

pub fn bench_command(a: BenchArgs) -> Result<()> {
    let BenchArgs {
        suite,
        scene,
        radii,
        until,
        out,
        render,
        adapter,
    } = a;
    if let Some(suite) = suite {
        return bench_suite(suite);
    }
    let ctx = adapter.context()?;
    if let Some(n) = render {
        for ss in [1, 2] {
            let b = smelt::bench::render(&ctx, n, [1920, 1080], ss, 5)?;
            println!(
                "{} particles at {}x{} (supersampling {ss}x{ss}) on {}: {:.0} ms per picture, \
                 {:.0} ms with PNG encoding; {} drawn after culling \
                 ({:.0} ms per picture with all drawn)",
                b.particles,
                b.width,
                b.height,
                ctx.describe(),
                b.ms_per_picture,
                b.ms_per_png,
                b.drawn,
                b.ms_per_picture_unculled
            );
        }
        return Ok(());
    }
    let rows = smelt::bench::dam_break(&ctx, &scene, &radii, until, &out)?;
    println!("{}", smelt::bench::table(&rows, &ctx.describe()));
    let json = serde_json::json!({ "adapter": ctx.describe(), "rows": rows });
    std::fs::write(out.join("bench.json"), serde_json::to_string_pretty(&json)?)?;
    for f in smelt::bench::write_stages(&out, &rows, &ctx.describe())? {
        println!("{}", f.display());
    }
    Ok(())
}
