//! `smelt bench stability`: the sweeps modules register, method x parameter x fixed time step
//! (the largest one, for a method under step control),
//! each run judged stable or not by one stated criterion. Writes stability.csv and a
//! stable/unstable map per sweep and method.

use super::chart::{self, Axis, Series};
use crate::error::{Error, SimError};
use crate::gpu::GpuContext;
use crate::scene;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The criterion, as the CSV and the charts state it.
pub const CRITERION: &str = "stable: the run reaches its end time without the solver's \
     instability diagnosis (NaN, density error diverging, energy growth, temperature out of range), its largest \
     speed over all steps stays under 3 sqrt(2 g H), H the domain's height (three times the \
     free-fall speed from the top), and with heat its temperatures over all steps stay within \
     the initial range of the scene (bodies and held walls) widened by 1 % of it (conduction \
     alone obeys a maximum principle); for a drop at rest without gravity, its largest speed \
     over the second half of the run stays under the sweep's quiet speed instead of the \
     free-fall bound (a drop that jitters is not at rest)";

/// A sweep: every method over every parameter value and fixed time step.
pub struct Sweep {
    pub name: &'static str,
    /// A scene of the cases' directory (scenes/validation/), or a path ending in `.toml`,
    /// relative to where the bench runs (the repository's root, as the README's commands).
    pub scene: &'static str,
    /// Particle radius as a multiple of the scene's (sweeps run coarse).
    pub radius_factor: f64,
    /// (label, the scene settings that select the method).
    pub methods: &'static [(&'static str, &'static [&'static str])],
    /// The swept scene value, by its dotted path, and its label with unit.
    pub parameter: &'static str,
    pub parameter_label: &'static str,
    /// The `--set` value of a swept value, where it is not the number itself.
    pub setting: Option<fn(f64) -> String>,
    pub values: &'static [f64],
    pub quick_values: &'static [f64],
    /// Fixed time steps (s).
    pub dts: &'static [f64],
    pub quick_dts: &'static [f64],
    /// Simulated time (s), full and --quick.
    pub until: f64,
    pub quick_until: f64,
    /// For a drop at rest without gravity: the largest speed (m/s) allowed over the second
    /// half of the run, in place of the free-fall bound.
    pub quiet: Option<f64>,
    /// Every method's run at one value and dt, drawn over time.
    pub timeline: Option<Timeline>,
}

/// The runs of a sweep at one value and time step, over time: a probe (probes.csv) and a
/// stats.csv column per method, one chart each.
pub struct Timeline {
    pub value: f64,
    pub dt: f64,
    /// Simulated time between the probes' rows (s).
    pub interval: f64,
    /// (column, file, label with unit).
    pub charts: &'static [(&'static str, &'static str, &'static str)],
}

/// A sweep's settings for a method under step control (sim::control): the swept dt is the
/// largest step, smaller ones are allowed, and the run starts at 1 ms.
const STEP_CONTROL: &[&str] = &["time.dt_min=1e-5", "time.dt_initial=1e-3"];

/// The sweeps, by name. Modules add theirs here.
pub const SWEEPS: &[Sweep] = &[
    // explicit viscosity is bounded by dt < C h^2 / nu: at high viscosity it fails first;
    // Weiler 2018 integrates the same Laplacian by backward Euler
    Sweep {
        name: "viscosity",
        scene: "hydrostatic_2d",
        radius_factor: 2.0,
        methods: &[
            (
                "monaghan2005 (explicit)",
                &["viscosity.method=\"monaghan2005\""],
            ),
            (
                "weiler2018 (explicit form)",
                &[
                    "viscosity.method=\"weiler2018\"",
                    "viscosity.form=\"explicit\"",
                ],
            ),
            (
                "weiler2018 (implicit)",
                &["viscosity.method=\"weiler2018\""],
            ),
        ],
        parameter: "materials.damped_water.viscosity",
        parameter_label: "dynamic viscosity mu (Pa s)",
        setting: None,
        values: &[10.0, 100.0, 1000.0, 10000.0],
        quick_values: &[10.0, 10000.0],
        dts: &[2.5e-4, 5e-4, 1e-3, 2e-3, 4e-3],
        quick_dts: &[2.5e-4, 4e-3],
        until: 0.3,
        quick_until: 0.02,
        quiet: None,
        timeline: None,
    },
    // explicit conduction is bounded by dt < C rho cp h^2 / lambda; backward Euler is not
    Sweep {
        name: "heat",
        scene: "semi_infinite_conduction_2d",
        radius_factor: 2.0,
        methods: &[
            (
                "explicit (uncapped)",
                &["heat.solver=\"explicit\"", "heat.explicit_dt_factor=1e9"],
            ),
            ("implicit", &["heat.solver=\"implicit\""]),
        ],
        parameter: "materials.slab.conductivity",
        parameter_label: "conductivity lambda (W/(m K)), rho cp = 1e6 J/(m^3 K)",
        setting: None,
        values: &[0.1, 1.0, 10.0],
        quick_values: &[1.0],
        dts: &[0.25, 1.0, 4.0, 16.0],
        quick_dts: &[0.25, 4.0],
        until: 64.0,
        quick_until: 8.0,
        quiet: None,
        timeline: None,
    },
    // the divergence-free solver is what lets DFSPH take large steps
    Sweep {
        name: "pressure",
        scene: "dam_break_2d",
        radius_factor: 2.0,
        methods: &[
            ("dfsph", &[]),
            (
                "dfsph without divergence solver",
                &["pressure.divergence_solver=false"],
            ),
            // dt is the largest step: the step control redoes a step at half its dt where the
            // solve does not converge
            ("dfsph with step control", STEP_CONTROL),
        ],
        parameter: "pressure.density_error_percent",
        parameter_label: "density error tolerance (%)",
        setting: None,
        values: &[0.5, 0.05],
        quick_values: &[0.5],
        dts: &[2e-3, 4e-3, 8e-3, 1.2e-2, 1.6e-2],
        quick_dts: &[1e-3, 8e-3],
        until: 0.5,
        quick_until: 0.03,
        quiet: None,
        timeline: None,
    },
    // a water drop at rest (r_d = 1.5 mm, R = 0.1 mm, capillary bound
    // sqrt(rho0 (2R)^3 / (2 pi gamma)) = 1.3e-4 s) under the implicit cohesion with its weights
    // frozen over the step and linearised (the paper's), and the explicit Akinci 2013. Quiet:
    // a quarter of the capillary speed at the particle scale, sqrt(gamma / (rho0 R)) =
    // 0.85 m/s; the pressure solve's own noise at its tolerance stays near 0.1 m/s
    Sweep {
        name: "surface_tension",
        scene: "young_laplace_2d",
        radius_factor: 1.0,
        methods: &[
            (
                "jeske2023 frozen weights (no capillary bound)",
                &["surface_tension.capillary_factor=0"],
            ),
            (
                "jeske2023 linearised weights (no capillary bound)",
                &[
                    "surface_tension.capillary_factor=0",
                    "surface_tension.weights=\"linearised\"",
                ],
            ),
            (
                "akinci2013 (explicit)",
                &["surface_tension.method=\"akinci2013\""],
            ),
        ],
        parameter: "materials.melt.viscosity",
        parameter_label: "dynamic viscosity mu (Pa s), gamma = 0.0728 N/m",
        setting: None,
        values: &[0.001, 0.01, 0.1, 1.0],
        quick_values: &[0.1],
        dts: &[1e-5, 2e-5, 4e-5, 8e-5, 1.6e-4, 3.2e-4],
        quick_dts: &[2e-5, 3.2e-4],
        until: 0.05,
        quick_until: 0.01,
        quiet: Some(0.2),
        timeline: None,
    },
    // the seed's Figure 4 (section 3.3): support radii that follow the particle distribution
    // against the geometric one, over how far the program lowers the rest density; "cap":
    // support_cap at the largest geometric radius of the strongest program, sqrt(2) h =
    // 0.0566 m
    Sweep {
        name: "volume_contraction",
        scene: "scenes/figures/fig4_column_2d.toml",
        radius_factor: 1.0,
        methods: &[
            ("geometric (the seed)", &[]),
            ("li_density", &["volume_contraction.method=\"li_density\""]),
            (
                "li_density cap",
                &[
                    "volume_contraction.method=\"li_density\"",
                    "volume_contraction.support_cap=0.0566",
                ],
            ),
            (
                "winchenbach2017",
                &["volume_contraction.method=\"winchenbach2017\""],
            ),
            (
                "winchenbach2017 cap",
                &[
                    "volume_contraction.method=\"winchenbach2017\"",
                    "volume_contraction.support_cap=0.0566",
                ],
            ),
        ],
        parameter: "volume_contraction.rest_density_scale",
        parameter_label: "the program's smallest rest density, rho0 / rho0_ref",
        setting: Some(column_program),
        values: &[0.9, 0.7, 0.5],
        quick_values: &[0.5],
        dts: &[1e-3, 2e-3, 4e-3],
        quick_dts: &[2e-3],
        until: 5.0,
        quick_until: 1.0,
        quiet: None,
        timeline: Some(Timeline {
            value: 0.5,
            dt: 2e-3,
            interval: 0.05,
            charts: &[
                ("height", "probes.csv", "the column's highest particle (m)"),
                (
                    "support_radius_max_m",
                    "stats.csv",
                    "the largest support radius (m)",
                ),
            ],
        }),
    },
];

/// The Figure 4 column's program with `factor` at its low: at rest for 0.5 s, lowered over
/// 1.5 s, held 0.5 s, raised back over 1.5 s, held.
fn column_program(factor: f64) -> String {
    format!("[[0.0, 1.0], [0.5, 1.0], [2.0, {factor}], [2.5, {factor}], [4.0, 1.0]]")
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct StabilityRow {
    pub sweep: String,
    pub method: String,
    pub parameter: String,
    pub value: f64,
    pub dt: f64,
    pub stable: bool,
    pub steps: u64,
    /// Why a run counts as unstable; empty when stable.
    pub reason: String,
}

/// Runs one sweep; each run's outputs go to out/runs/<sweep>/.
pub fn run_sweep(
    ctx: &GpuContext,
    cases_dir: &Path,
    sweep: &Sweep,
    quick: bool,
    out: &Path,
) -> Result<Vec<StabilityRow>, Error> {
    let file = scene_file(cases_dir, sweep);
    let base = scene::load(&file, &[])?;
    let (values, dts, until) = if quick {
        (sweep.quick_values, sweep.quick_dts, sweep.quick_until)
    } else {
        (sweep.values, sweep.dts, sweep.until)
    };
    let height = base.domain_max.y - base.domain_min.y;
    let (speed_limit, from) = match sweep.quiet {
        Some(v) => (v, 0.5 * until),
        None => (3.0 * (2.0 * base.gravity.length() * height).sqrt(), 0.0),
    };
    let mut rows = Vec::new();
    for (m, (method, settings)) in sweep.methods.iter().enumerate() {
        for &value in values {
            for &dt in dts {
                let set = sweep.setting.map_or(format!("{value}"), |f| f(value));
                let interval = match &sweep.timeline {
                    Some(t) if t.value == value && t.dt == dt => t.interval,
                    _ => until,
                };
                let mut overrides: Vec<String> = vec![
                    format!("particle_radius={}", base.radius * sweep.radius_factor),
                    format!("{}={set}", sweep.parameter),
                    // a fixed step: the CFL bound never binds, and step control cannot
                    // shorten a step below dt_min (a method's settings may allow it)
                    format!("time.dt_min={dt}"),
                    format!("time.dt_max={dt}"),
                    format!("time.dt_initial={dt}"),
                    "time.cfl_factor=1e9".into(),
                    format!("output.interval={interval}"),
                ];
                overrides.extend(settings.iter().map(|s| s.to_string()));
                let dir = run_dir(out, sweep, m, value, dt);
                let (setup, result) = super::run_scene(ctx, &file, overrides, &dir, Some(until))?;
                let (stable, steps, reason) = match result {
                    Ok(s) => {
                        let v_max = extreme(&dir, "v_max_m_s", f64::max, from)?.unwrap_or(0.0);
                        let v_ok = v_max < speed_limit;
                        let bounds = match (
                            initial_range(&setup),
                            extreme(&dir, "temperature_min_K", f64::min, 0.0)?,
                            extreme(&dir, "temperature_max_K", f64::max, 0.0)?,
                        ) {
                            (Some((lo0, hi0)), Some(lo), Some(hi)) => {
                                let slack = 0.01 * (hi0 - lo0);
                                let outside = !(lo >= lo0 - slack && hi <= hi0 + slack);
                                outside.then(|| {
                                    format!("temperatures {lo:.4e}..{hi:.4e} K left {lo0:.4e}..{hi0:.4e} K")
                                })
                            }
                            _ => None,
                        };
                        if !v_ok {
                            (
                                false,
                                s.steps,
                                format!("speed {v_max:.3e} m/s over {speed_limit:.3e}"),
                            )
                        } else if let Some(b) = bounds {
                            (false, s.steps, b)
                        } else {
                            (true, s.steps, String::new())
                        }
                    }
                    Err(Error::Sim(SimError::Unstable {
                        step, diagnosis, ..
                    })) => (false, step, diagnosis),
                    Err(e) => return Err(e),
                };
                rows.push(StabilityRow {
                    sweep: sweep.name.into(),
                    method: method.to_string(),
                    parameter: sweep.parameter.into(),
                    value,
                    dt,
                    stable,
                    steps,
                    reason,
                });
            }
        }
    }
    Ok(rows)
}

fn scene_file(cases_dir: &Path, sweep: &Sweep) -> PathBuf {
    match sweep.scene.ends_with(".toml") {
        true => PathBuf::from(sweep.scene),
        false => cases_dir.join(format!("{}.toml", sweep.scene)),
    }
}

/// Where the run of method number `m` at `value` and `dt` writes.
fn run_dir(out: &Path, sweep: &Sweep, m: usize, value: f64, dt: f64) -> PathBuf {
    out.join("runs")
        .join(sweep.name)
        .join(format!("m{m}_{value}_{dt}"))
}

/// The largest (`pick` = max) or smallest value of column `name` over every row of the run's
/// stats.csv from time `from` (s) on; None where the run has no such column.
fn extreme(
    dir: &Path,
    name: &str,
    pick: fn(f64, f64) -> f64,
    from: f64,
) -> Result<Option<f64>, Error> {
    let Some(series) = super::csv_series(&dir.join("stats.csv"), name)? else {
        return Ok(None);
    };
    let mut best: Option<f64> = None;
    // a row without a time counts
    for (_, v) in series.into_iter().filter(|(t, _)| t.is_nan() || *t >= from) {
        // a NaN makes the run unstable: keep it
        best = Some(match best {
            Some(b) if v.is_nan() || b.is_nan() => f64::NAN,
            Some(b) => pick(b, v),
            None => v,
        });
    }
    Ok(best)
}

/// The range of the scene's initial temperatures (bodies and walls held at one), with heat.
fn initial_range(setup: &scene::Setup) -> Option<(f64, f64)> {
    let t = setup.thermal.as_ref()?;
    let mut temps: Vec<f64> = setup
        .scene
        .fluids
        .iter()
        .map(|b| b.temperature.unwrap_or(scene::DEFAULT_TEMPERATURE))
        .collect();
    temps.extend(t.boundary_temperature.iter().filter(|x| x.is_finite()));
    let lo = temps.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = temps.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Some((lo, hi))
}

/// Writes stability.csv and stability_<sweep>_<method number>.png into `out`: the CSV keeps
/// the rows of the sweeps not run this time from the one already there, the charts are this
/// run's.
pub fn write(out: &Path, rows: &[StabilityRow], adapter: &str) -> Result<Vec<PathBuf>, Error> {
    const HEADER: &str = "sweep,method,parameter,value,dt_s,stable,steps,reason";
    let mut csv = format!("# {CRITERION}\n{HEADER}\n");
    let path = out.join("stability.csv");
    let earlier = std::fs::read_to_string(&path).unwrap_or_default();
    let kept = earlier.lines().filter(|line| {
        let sweep = line.split(',').next().unwrap_or("");
        !line.starts_with('#')
            && *line != HEADER
            && !sweep.is_empty()
            && !rows.iter().any(|r| r.sweep == sweep)
    });
    for line in kept {
        writeln!(csv, "{line}").expect("write to a String");
    }
    for r in rows {
        writeln!(
            csv,
            "{},{},{},{},{},{},{},\"{}\"",
            r.sweep,
            r.method,
            r.parameter,
            r.value,
            r.dt,
            r.stable,
            r.steps,
            r.reason.replace('"', "'")
        )
        .expect("write to a String");
    }
    let mut written = vec![path];
    crate::output::write_atomic(&written[0], csv.as_bytes())?;
    for sweep in SWEEPS {
        for (m, (method, _)) in sweep.methods.iter().enumerate() {
            let mine: Vec<&StabilityRow> = rows
                .iter()
                .filter(|r| r.sweep == sweep.name && r.method == *method)
                .collect();
            if mine.is_empty() {
                continue;
            }
            let mut values: Vec<f64> = mine.iter().map(|r| r.value).collect();
            let mut dts: Vec<f64> = mine.iter().map(|r| r.dt).collect();
            for v in [&mut values, &mut dts] {
                v.sort_by(f64::total_cmp);
                v.dedup();
            }
            let cells: Vec<(usize, usize, bool)> = mine
                .iter()
                .map(|r| {
                    let i = values.iter().position(|v| *v == r.value).unwrap_or(0);
                    let j = dts.iter().position(|v| *v == r.dt).unwrap_or(0);
                    (i, j, r.stable)
                })
                .collect();
            let chart = chart::stability_map(
                &format!("{}: {method}", sweep.name),
                adapter,
                sweep.parameter_label,
                &values.iter().map(|v| format!("{v}")).collect::<Vec<_>>(),
                "time step (ms; the largest one with step control)",
                &dts.iter()
                    .map(|v| format!("{}", v * 1e3))
                    .collect::<Vec<_>>(),
                &cells,
            );
            let png = out.join(format!("stability_{}_{}.png", sweep.name, m + 1));
            written.extend(chart.write(&png)?);
        }
        if let Some(t) = &sweep.timeline {
            written.extend(timeline(out, sweep, t, rows, adapter)?);
        }
    }
    Ok(written)
}

/// The timeline's charts, stability_<sweep>_<column>.png: each method's run at the timeline's
/// value and dt, where this run has it; a run that stopped ends where it stopped.
fn timeline(
    out: &Path,
    sweep: &Sweep,
    t: &Timeline,
    rows: &[StabilityRow],
    adapter: &str,
) -> Result<Vec<PathBuf>, Error> {
    let mut written = Vec::new();
    for (column, file, label) in t.charts {
        let mut series = Vec::new();
        for (m, (method, _)) in sweep.methods.iter().enumerate() {
            let Some(row) = rows.iter().find(|r| {
                r.sweep == sweep.name && r.method == *method && r.value == t.value && r.dt == t.dt
            }) else {
                continue;
            };
            let path = run_dir(out, sweep, m, t.value, t.dt).join(file);
            let points = super::csv_series(&path, column)?.ok_or_else(|| {
                super::accuracy::saved(&path, format!("no `{column}` column against time_s"))
            })?;
            let end = match row.stable {
                true => "",
                false => ", unstable",
            };
            series.push(Series {
                label: format!("{method}{end}"),
                points,
            });
        }
        if series.is_empty() {
            continue;
        }
        let chart = chart::lines(
            &format!(
                "{}: {} = {}, dt = {} ms",
                sweep.name,
                sweep.parameter_label,
                t.value,
                t.dt * 1e3
            ),
            adapter,
            Axis {
                label: "time (s)",
                log: false,
            },
            Axis { label, log: false },
            &series,
            &[],
        );
        let png = out.join(format!("stability_{}_{column}.png", sweep.name));
        written.extend(chart.write(&png)?);
    }
    Ok(written)
}
