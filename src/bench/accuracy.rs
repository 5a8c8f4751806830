//! `smelt bench accuracy`: each validation case over a ladder of resolutions and solver
//! tolerances, its error against the case's reference, and what the error cost. Writes
//! accuracy.csv, one chart per case (error against wall time, log-log, the Pareto front ringed),
//! for the cases whose solution is a curve one chart of it against the reference at each
//! resolution (solution_<case>.png), and accuracy.md.

use super::chart::{self, Axis, Series};
use super::{fit, reference};
use crate::error::{Error, OutputError};
use crate::gpu::GpuContext;
use crate::output::vtk;
use crate::run::RunSummary;
use crate::scene::{self, FluidShape, Setup};
use crate::sim::FrameData;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// How a case measures its error.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Metric {
    /// Relative L2 error of the core's pressure profile against rho0 g (H - y), averaged over
    /// the last ten frames (reference::hydrostatic_profile, core_l2).
    HydrostaticPressure,
    /// RMS relative error of the surge front Z = x_front / a against Martin & Moyce's table
    /// (the case's reference file) at T = t sqrt(2 g / a) from 1.0 to 2.96.
    MartinMoyceFront,
    /// Largest error of T against the erfc solution on the middle rows of the second body, a
    /// fraction of T_s - T_i (reference::semi_infinite_error).
    SemiInfiniteErfc,
    /// Relative error of the melt front against the one-phase Stefan solution
    /// (reference::stefan_error).
    StefanFront,
    /// Largest error of T in the body and its conducting wall against the contact solution,
    /// a fraction of T_1 - T_2 (reference::wall_contact_error).
    WallContact,
    /// Relative L2 error of the velocity over every frame of the transient against Morris'
    /// series (reference::poiseuille_error).
    PoiseuilleVelocity,
    /// Relative L2 error of the velocity over every frame of the transient against the
    /// Couette series (reference::couette_error).
    CouetteVelocity,
}

/// A method of a case: its label and the scene settings that select it.
pub type Method = (&'static str, &'static [&'static str]);

const DFSPH: &[Method] = &[("dfsph", &[])];
const HEAT_SOLVERS: &[Method] = &[
    ("explicit", &["heat.solver=\"explicit\""]),
    ("implicit", &["heat.solver=\"implicit\""]),
];

/// The implicit viscosity (Weiler 2018) with each of its Laplacians: its own and Morris 1997's.
const VISCOSITY_OPERATORS: &[Method] = &[
    ("weiler2018", &[]),
    ("morris1997", &["viscosity.operator=\"morris1997\""]),
];

/// A validation case of scenes/validation/.
pub struct Case {
    pub name: &'static str,
    pub metric: Metric,
    /// What the error is, for tables and charts.
    pub error_name: &'static str,
    /// Particle radii as multiples of the scene's: the full ladder, then the --quick one.
    pub ladder: &'static [f64],
    pub quick_ladder: &'static [f64],
    /// Simulated time (s): None for the scene's end_time (full), and the --quick one.
    pub until: Option<f64>,
    pub quick_until: f64,
    pub methods: &'static [Method],
    /// The solver tolerance the ladder varies: its scene key, unit and two values (the
    /// second the default).
    pub tolerance_key: &'static str,
    pub tolerance_unit: &'static str,
    pub tolerances: [f64; 2],
}

/// The cases, by name. Modules add theirs here.
pub const CASES: &[Case] = &[
    Case {
        name: "hydrostatic_2d",
        metric: Metric::HydrostaticPressure,
        error_name: "core pressure L2 (relative)",
        // down to half the scene's radius (60 rows), which its pressure solve does not carry
        // yet (docs/design.md, "Step control")
        ladder: &[2.0, 1.5, 1.0, 0.5],
        // at most 2.5 R: the core (2h from each wall) needs a column 4h = 16 R wide
        quick_ladder: &[2.5, 2.25, 2.0],
        until: None,
        quick_until: 0.5,
        methods: DFSPH,
        tolerance_key: DENSITY_TOLERANCE,
        tolerance_unit: "%",
        tolerances: DENSITY_TOLERANCES,
    },
    Case {
        name: "hydrostatic_3d",
        metric: Metric::HydrostaticPressure,
        error_name: "core pressure L2 (relative)",
        ladder: &[1.6, 1.25, 1.0],
        quick_ladder: &[1.6, 1.4, 1.25],
        until: None,
        quick_until: 0.3,
        methods: DFSPH,
        tolerance_key: DENSITY_TOLERANCE,
        tolerance_unit: "%",
        tolerances: DENSITY_TOLERANCES,
    },
    Case {
        name: "dam_break_2d",
        metric: Metric::MartinMoyceFront,
        error_name: "front position RMS (relative)",
        // down to a quarter of the scene's radius (100 particles across), which needs the
        // step control
        ladder: &[2.0, 1.5, 1.0, 0.5, 0.25],
        quick_ladder: &[3.0, 2.5, 2.0],
        // T = t sqrt(2 g / a) = 3 with a = 0.5 m
        until: Some(0.48),
        quick_until: 0.45,
        methods: DFSPH,
        tolerance_key: DENSITY_TOLERANCE,
        tolerance_unit: "%",
        tolerances: DENSITY_TOLERANCES,
    },
    Case {
        name: "semi_infinite_conduction_2d",
        metric: Metric::SemiInfiniteErfc,
        error_name: "T error against erfc (of T_s - T_i)",
        ..HEAT_CASE
    },
    Case {
        name: "stefan_2d",
        metric: Metric::StefanFront,
        error_name: "melt front (relative)",
        ..HEAT_CASE
    },
    Case {
        name: "wall_contact_2d",
        metric: Metric::WallContact,
        error_name: "T error, body and wall (of T_1 - T_2)",
        ..HEAT_CASE
    },
    Case {
        name: "poiseuille_2d",
        metric: Metric::PoiseuilleVelocity,
        error_name: "velocity L2 over the transient (relative)",
        // 20, 40 and 80 particles across the gap
        ladder: &[2.0, 1.0, 0.5],
        quick_ladder: &[2.0],
        until: None,
        quick_until: 0.1,
        methods: VISCOSITY_OPERATORS,
        tolerance_key: "viscosity.tolerance",
        tolerance_unit: "",
        tolerances: [0.001, 0.01],
    },
    Case {
        name: "couette_2d",
        metric: Metric::CouetteVelocity,
        error_name: "velocity L2 over the transient (relative)",
        // 20, 40 and 80 particles across the gap
        ladder: &[2.0, 1.0, 0.5],
        quick_ladder: &[2.0],
        until: None,
        quick_until: 0.1,
        methods: VISCOSITY_OPERATORS,
        tolerance_key: "viscosity.tolerance",
        tolerance_unit: "",
        tolerances: [0.001, 0.01],
    },
];

/// What the heat cases share: R = 2, 1.5, 1 times the scene's (0.5 mm; 1 mm for
/// wall_contact_2d), both solvers, the
/// implicit tolerance 0.1 and 0.001 K.
const HEAT_CASE: Case = Case {
    name: "",
    metric: Metric::SemiInfiniteErfc,
    error_name: "",
    ladder: &[2.0, 1.5, 1.0],
    quick_ladder: &[4.0, 3.0, 2.0],
    until: None,
    quick_until: 20.0,
    methods: HEAT_SOLVERS,
    tolerance_key: "heat.tolerance",
    tolerance_unit: "K",
    tolerances: [0.1, 0.001],
};

/// The constant-density solver's tolerance (average density error, % of rho0): its key and
/// values, the second the scenes' default.
const DENSITY_TOLERANCE: &str = "pressure.density_error_percent";
const DENSITY_TOLERANCES: [f64; 2] = [0.5, 0.05];

/// One run of a case.
#[derive(Clone, Debug, serde::Serialize)]
pub struct AccuracyRow {
    pub case: String,
    pub method: String,
    /// Particle radius (m).
    pub resolution: f64,
    /// The case's solver tolerance (its `tolerance_key`, in its unit).
    pub tolerance: f64,
    pub particles: u32,
    pub steps: u64,
    pub wall_s: f64,
    /// Sum of the timed GPU stages (s); None without timestamp queries.
    pub gpu_s: Option<f64>,
    /// The case's error metric; NaN where it could not be taken (see `note`).
    pub error: f64,
    pub note: String,
    /// The run's solution beside the reference, for the cases that draw one (`solution`);
    /// drawn, not written to the tables.
    #[serde(skip)]
    pub solution: Option<Solution>,
}

/// A run's solution as a curve, with the case's reference on the same axes.
#[derive(Clone, Debug)]
pub struct Solution {
    pub x_label: &'static str,
    pub y_label: &'static str,
    pub curve: Vec<(f64, f64)>,
    pub reference_label: &'static str,
    pub reference: Vec<(f64, f64)>,
}

/// The case's scene in `cases_dir`.
pub fn scene_path(cases_dir: &Path, case: &Case) -> PathBuf {
    cases_dir.join(format!("{}.toml", case.name))
}

/// Runs `case` over its ladder and both tolerances; each run's outputs go to out/runs/<case>/.
pub fn run_case(
    ctx: &GpuContext,
    cases_dir: &Path,
    case: &Case,
    quick: bool,
    out: &Path,
) -> Result<Vec<AccuracyRow>, Error> {
    let file = scene_path(cases_dir, case);
    let base = scene::load(&file, &[])?;
    let (ladder, until) = if quick {
        (case.quick_ladder, Some(case.quick_until))
    } else {
        (case.ladder, case.until)
    };
    let mut rows = Vec::new();
    for (m, (method, settings)) in case.methods.iter().enumerate() {
        for tol in case.tolerances {
            for &f in ladder {
                // to six significant digits, for readable file names and tables
                let r: f64 = format!("{:.5e}", base.radius * f)
                    .parse()
                    .expect("a number");
                let mut overrides: Vec<String> = settings.iter().map(|s| s.to_string()).collect();
                overrides.extend([
                    format!("particle_radius={r}"),
                    format!("{}={tol}", case.tolerance_key),
                ]);
                let dir = out
                    .join("runs")
                    .join(case.name)
                    .join(format!("m{m}_r{r}_tol{tol}"));
                let (setup, s) = super::run_scene(ctx, &file, overrides, &dir, until)?;
                let s = s?;
                let (error, note) = match measure(case, &setup, &dir, cases_dir, s.time) {
                    Ok(e) => (e, String::new()),
                    Err(reason) => (f64::NAN, reason),
                };
                let mut row = row(case, method, &s, r, tol, error, note);
                // the curves of the first method at the default tolerance
                if m == 0 && tol == case.tolerances[1] {
                    row.solution = solution(case, &setup, &dir, cases_dir).unwrap_or(None);
                }
                rows.push(row);
            }
        }
    }
    Ok(rows)
}

fn row(
    case: &Case,
    method: &str,
    s: &RunSummary,
    r: f64,
    tol: f64,
    error: f64,
    note: String,
) -> AccuracyRow {
    let gpu_ms: f64 = s.stage_ms.values().sum();
    let timed_on_gpu = !s.stage_ms.is_empty() && !s.stage_ms.contains_key(crate::run::HOST_STAGE);
    AccuracyRow {
        case: case.name.into(),
        method: method.into(),
        resolution: r,
        tolerance: tol,
        particles: s.fluid_particles,
        steps: s.steps,
        wall_s: s.wall_s,
        gpu_s: timed_on_gpu.then_some(gpu_ms * 1e-3),
        error,
        note,
        solution: None,
    }
}

/// The error of a finished run of `case` in `dir` that ended at `time` (s).
pub fn measure(
    case: &Case,
    setup: &Setup,
    dir: &Path,
    cases_dir: &Path,
    time: f64,
) -> Result<f64, String> {
    match case.metric {
        Metric::HydrostaticPressure => {
            let frames = last_frames(dir, 10)?;
            Ok(reference::hydrostatic_profile(setup, &frames)?.core_l2)
        }
        Metric::MartinMoyceFront => {
            let reference = reference_path(cases_dir, case);
            let table =
                fit::read_table(&reference).map_err(|e| format!("{}: {e}", reference.display()))?;
            Ok(martin_moyce_error(setup, dir, &table)?.rms_relative)
        }
        Metric::SemiInfiniteErfc => reference::semi_infinite_error(setup, &last_frame(dir)?, time),
        Metric::StefanFront => reference::stefan_error(setup, &last_frame(dir)?, time),
        Metric::WallContact => {
            let (fluid, wall) =
                reference::wall_contact_error(setup, &last_frame(dir)?, &last_walls(dir)?, time)?;
            Ok(fluid.max(wall))
        }
        Metric::PoiseuilleVelocity => {
            reference::poiseuille_error(setup, &timed_frames(dir, &["velocity"])?)
        }
        Metric::CouetteVelocity => {
            reference::couette_error(setup, &timed_frames(dir, &["velocity"])?)
        }
    }
}

/// Every frame a run wrote with its time and velocities.
/// The run's solution and the reference as curves, for the cases whose solution is a curve
/// (the dam-break front against the experiment's, the hydrostatic core profile, the Stefan
/// melt front over time); None for the others.
pub fn solution(
    case: &Case,
    setup: &Setup,
    dir: &Path,
    cases_dir: &Path,
) -> Result<Option<Solution>, String> {
    Ok(match case.metric {
        Metric::MartinMoyceFront => {
            let reference = reference_path(cases_dir, case);
            Some(Solution {
                x_label: "T = t sqrt(2 g / a)",
                y_label: "front Z = x / a",
                curve: dam_break_front(setup, dir)?,
                reference_label: "Martin & Moyce 1952",
                reference: fit::read_table(&reference)
                    .map_err(|e| format!("{}: {e}", reference.display()))?,
            })
        }
        Metric::HydrostaticPressure => {
            let p = reference::hydrostatic_profile(setup, &last_frames(dir, 10)?)?;
            let g = setup.gravity.length();
            let exact = |y: f64| setup.rest_density * g * (p.height - y);
            let ends = [p.core[0].0, p.core[p.core.len() - 1].0];
            Some(Solution {
                x_label: "height y (m)",
                y_label: "pressure (Pa), core mean over the last 1 s",
                curve: p.core.clone(),
                reference_label: "rho0 g (H - y)",
                reference: ends.iter().map(|&y| (y, exact(y))).collect(),
            })
        }
        Metric::StefanFront => {
            let frames = timed_frames(dir, &["liquid_fraction"])?;
            let curve = frames
                .iter()
                .filter(|(t, _)| *t > 0.0)
                .map(|(t, f)| Ok((*t, 1e3 * reference::stefan_front(setup, f)?)))
                .collect::<Result<Vec<_>, String>>()?;
            let end = curve.last().map_or(0.0, |c| c.0);
            let reference = (1..=50)
                .map(|k| {
                    let t = end * k as f64 / 50.0;
                    Ok((t, 1e3 * reference::stefan_exact(setup, t)?))
                })
                .collect::<Result<Vec<_>, String>>()?;
            Some(Solution {
                x_label: "time (s)",
                y_label: "melt front (mm)",
                curve,
                reference_label: "2 lambda sqrt(alpha t)",
                reference,
            })
        }
        _ => None,
    })
}

/// Every frame of the run with its time, holding the arrays `fields`.
pub fn timed_frames(dir: &Path, fields: &[&str]) -> Result<Vec<(f64, FrameData)>, String> {
    let pvd = dir.join("frames").join(vtk::FRAMES_COLLECTION);
    vtk::read_collection(&pvd)?
        .into_iter()
        .map(|(t, file)| {
            Ok((
                t,
                vtk::read_frame_data(&dir.join("frames").join(file), fields)?,
            ))
        })
        .collect()
}

pub fn last_walls(dir: &Path) -> Result<reference::WallFrame, String> {
    let pvd = dir
        .join("frames")
        .join(crate::output::vtk::WALLS_COLLECTION);
    let frames = crate::output::vtk::read_collection(&pvd)?;
    let (_, file) = frames.last().ok_or("the run wrote no wall frames")?;
    let path = dir.join("frames").join(file);
    let (pos, temperature) = crate::output::vtk::read_frame(&path, "temperature")?;
    let (_, conducts) = crate::output::vtk::read_frame(&path, "conducts")?;
    Ok(reference::WallFrame {
        pos,
        temperature,
        conducts,
    })
}

/// The last frame a run wrote, with its temperatures.
fn last_frame(dir: &Path) -> Result<FrameData, String> {
    let pvd = dir
        .join("frames")
        .join(crate::output::vtk::FRAMES_COLLECTION);
    let frames = crate::output::vtk::read_collection(&pvd)?;
    let (_, file) = frames.last().ok_or("the run wrote no frames")?;
    let path = dir.join("frames").join(file);
    vtk::read_frame_data(&path, &["temperature", "liquid_fraction"])
}

/// The last `count` frames a run wrote, but no more than its second half (density and
/// pressure; no velocities): a short run is not judged by its start.
pub fn last_frames(dir: &Path, count: usize) -> Result<Vec<FrameData>, String> {
    let frames_dir = dir.join("frames");
    let mut files: Vec<_> = std::fs::read_dir(&frames_dir)
        .map_err(|e| format!("{}: {e}", frames_dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            let name = p.file_name().unwrap_or_default().to_string_lossy();
            name.starts_with("frame_") && name.ends_with(".vtp")
        })
        .collect();
    files.sort();
    files[files.len() - count.min(files.len().div_ceil(2))..]
        .iter()
        .map(|f| vtk::read_frame_data(f, &["density", "pressure"]))
        .collect()
}

/// The case's reference data file, kept beside its scene.
pub fn reference_path(cases_dir: &Path, case: &Case) -> PathBuf {
    cases_dir.join(format!("{}.reference.csv", case.name))
}

/// The front Z(T) of a dam-break run from its probes.csv (probe `front`, the outermost
/// particle centre, plus R for its edge), in Martin & Moyce's units: the column width a is the
/// first fluid box's x extent.
pub fn dam_break_front(setup: &Setup, dir: &Path) -> Result<Vec<(f64, f64)>, String> {
    let Some(FluidShape::Box { min, max }) = setup.scene.fluids.first().map(|f| &f.shape) else {
        return Err("the dam break needs a box of fluid".into());
    };
    let a = max[0] - min[0];
    let g = setup.gravity.length();
    let path = dir.join("probes.csv");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "front")
        .ok_or_else(|| format!("{}: no `front` column", path.display()))?;
    lines
        .map(|l| {
            let v: Vec<f64> = l
                .split(',')
                .map(|x| x.parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|e| format!("{}: {e}", path.display()))?;
            Ok((
                v[0] * (2.0 * g / a).sqrt(),
                (v[col] - min[0] + setup.radius) / a,
            ))
        })
        .collect()
}

/// The front against the table, from T = 1.0 (the gate of the experiment delays the early
/// front) to the table's end or the run's.
pub fn martin_moyce_error(
    setup: &Setup,
    dir: &Path,
    table: &[(f64, f64)],
) -> Result<fit::CurveError, String> {
    let front = dam_break_front(setup, dir)?;
    let end = front
        .last()
        .map_or(0.0, |p| p.0)
        .min(table.last().map_or(0.0, |p| p.0));
    if end < 1.5 {
        return Err(format!("the run ends at T = {end:.2}, before T = 1.5"));
    }
    Ok(fit::curve_error(&front, table, (1.0, end)))
}

const CSV_HEADER: &str =
    "case,method,resolution_m,tolerance,tolerance_key,particles,steps,wall_s,gpu_s,error,error_metric";

/// Writes accuracy.csv, accuracy_<case>.png per case, solution_<case>.png where the case has
/// one, and accuracy.md into `out` (each chart also as .svg).
pub fn write(out: &Path, rows: &[AccuracyRow], adapter: &str) -> Result<Vec<PathBuf>, Error> {
    let mut csv = format!("{CSV_HEADER}\n");
    for r in rows {
        let case = CASES.iter().find(|c| c.name == r.case);
        writeln!(
            csv,
            "{},{},{},{},{},{},{},{:.3},{},{},{}",
            r.case,
            r.method,
            r.resolution,
            r.tolerance,
            case.map_or("", |c| c.tolerance_key),
            r.particles,
            r.steps,
            r.wall_s,
            r.gpu_s.map_or(String::new(), |g| format!("{g:.3}")),
            r.error,
            case.map_or("", |c| c.error_name)
        )
        .expect("write to a String");
    }
    let mut written = vec![out.join("accuracy.csv")];
    crate::output::write_atomic(&written[0], csv.as_bytes())?;
    let mut md = format!("# Accuracy against cost\n\nadapter: {adapter}\n\n");
    for case in CASES {
        let mine: Vec<&AccuracyRow> = rows.iter().filter(|r| r.case == case.name).collect();
        if mine.is_empty() {
            continue;
        }
        let mine_ref = &mine;
        let series: Vec<Series> = case
            .methods
            .iter()
            .flat_map(|(method, _)| {
                case.tolerances.iter().map(move |&tol| Series {
                    label: format!("{method}, {tol} {}", case.tolerance_unit),
                    points: mine_ref
                        .iter()
                        .filter(|r| r.method == *method && r.tolerance == tol)
                        .map(|r| (r.wall_s, r.error))
                        .collect(),
                })
            })
            .collect();
        let points: Vec<(f64, f64)> = mine.iter().map(|r| (r.wall_s, r.error)).collect();
        let front: Vec<(f64, f64)> = fit::pareto(&points)
            .into_iter()
            .map(|k| points[k])
            .collect();
        let png = out.join(format!("accuracy_{}.png", case.name));
        let chart = chart::lines(
            &format!("{}: {} against wall time", case.name, case.error_name),
            adapter,
            Axis {
                label: "wall time (s)",
                log: true,
            },
            Axis {
                label: case.error_name,
                log: true,
            },
            &series,
            &front,
        );
        written.extend(chart.write(&png)?);
        let solved: Vec<&&AccuracyRow> = mine.iter().filter(|r| r.solution.is_some()).collect();
        if let Some(first) = solved.first().and_then(|r| r.solution.as_ref()) {
            let mut series: Vec<Series> = solved
                .iter()
                .map(|r| Series {
                    label: format!("R = {} m", r.resolution),
                    points: r.solution.as_ref().expect("filtered").curve.clone(),
                })
                .collect();
            series.push(Series {
                label: first.reference_label.into(),
                points: first.reference.clone(),
            });
            let chart = chart::lines(
                &format!(
                    "{}: the solution against the reference ({} {})",
                    case.name, case.tolerances[1], case.tolerance_unit
                ),
                adapter,
                Axis {
                    label: first.x_label,
                    log: false,
                },
                Axis {
                    label: first.y_label,
                    log: false,
                },
                &series,
                &[],
            );
            written.extend(chart.write(&out.join(format!("solution_{}.png", case.name)))?);
        }
        writeln!(md, "## {}\n\n{}\n", case.name, case.error_name).expect("write to a String");
        writeln!(
            md,
            "| method | R (m) | {} ({}) | particles | steps | wall (s) | GPU (s) | error | Pareto |",
            case.tolerance_key, case.tolerance_unit
        )
        .expect("write to a String");
        md.push_str("|---|---|---|---|---|---|---|---|---|\n");
        let on_front = fit::pareto(&points);
        for (k, r) in mine.iter().enumerate() {
            let err = if r.error.is_finite() {
                format!("{:.4}", r.error)
            } else {
                format!("n/a: {}", r.note)
            };
            writeln!(
                md,
                "| {} | {} | {} | {} | {} | {:.1} | {} | {err} | {} |",
                r.method,
                r.resolution,
                r.tolerance,
                r.particles,
                r.steps,
                r.wall_s,
                r.gpu_s.map_or("n/a".into(), |g| format!("{g:.1}")),
                if on_front.contains(&k) { "yes" } else { "" }
            )
            .expect("write to a String");
        }
        md.push('\n');
    }
    let md_path = out.join("accuracy.md");
    crate::output::write_atomic(&md_path, md.as_bytes())?;
    written.push(md_path);
    Ok(written)
}

/// A saved-output error with its file.
pub fn saved(path: &Path, reason: String) -> Error {
    OutputError::Saved {
        path: path.to_path_buf(),
        reason,
    }
    .into()
}
