//! `smelt bench volume`: the seed's Figure 4, a fluid column in a closed tank whose rest
//! density is halved and doubled back (scenes/figures/fig4_column_2d.toml and
//! fig4_column.toml; volume contraction with the geometric support radius). Per scene, from
//! its frames: the column's top (its highest particle plus that particle's radius h_i / 4)
//! against what the program asks (the top at rest over the density factor: the tank's
//! cross-section is fixed), and the largest support radius; a row of pictures at six times.
//! The reference is the same column without the program at the same time (the sampled column
//! settles by 1-2 % over its first seconds). Writes volume.csv, volume_height.png (and .svg),
//! one fig4_<scene>.png per scene and volume.md.

use super::chart::{self, Axis, Series};
use crate::error::Error;
use crate::gpu::GpuContext;
use crate::output::vtk;
use crate::render::{montage, write_png, SavedRun};
use crate::scene::table_at;
use crate::sim::volume_contraction::SUPPORT_RADIUS;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The scenes: the 2D column, and the 3D one (not with --quick).
pub const SCENES: [&str; 2] = [
    "scenes/figures/fig4_column_2d.toml",
    "scenes/figures/fig4_column.toml",
];

/// The scene of the lists' cost with mixed radii (mixed_radii.rs).
pub const LISTS_SCENE: &str = "scenes/bench/dam_break_3d.toml";

/// The pictures of a row: at these fractions of the run.
const PICTURES: [f64; 6] = [0.0, 0.2, 0.4, 0.5, 0.7, 1.0];

/// One frame of one scene.
#[derive(Clone, Debug)]
pub struct VolumeRow {
    pub scene: String,
    pub time: f64,
    /// rho0(t) / rho0_ref.
    pub factor: f64,
    /// The column's top (m).
    pub top: f64,
    /// The same column's top without the program, at the same time (m).
    pub reference: f64,
    /// The largest support radius (m).
    pub support_max: f64,
}

/// How one scene's run went.
#[derive(Clone, Debug)]
pub struct VolumeRun {
    pub scene: String,
    pub particles: u32,
    pub steps: u64,
    pub wall_s: f64,
    /// Steps whose solves ended above tolerance, and steps redone.
    pub unconverged: u64,
    pub redone: u64,
    pub status: String,
}

/// The top of a frame's column (m) and its largest support radius (m).
fn top_of(frame: &Path) -> Result<(f64, f64), Error> {
    let (pos, h) =
        vtk::read_frame(frame, SUPPORT_RADIUS).map_err(|e| super::accuracy::saved(frame, e))?;
    let top = pos
        .iter()
        .zip(&h)
        .map(|(p, h)| p[1] as f64 + 0.25 * *h as f64)
        .fold(f64::MIN, f64::max);
    Ok((top, h.iter().copied().fold(0.0, f32::max) as f64))
}

/// The program's rows of a scene (`volume_contraction.rest_density_scale`).
fn program(setup: &crate::scene::Setup) -> Result<Vec<[f64; 2]>, Error> {
    let rows = setup
        .scene
        .volume_contraction
        .as_ref()
        .and_then(|t| t.get("rest_density_scale"))
        .cloned()
        .and_then(|v| v.try_into().ok());
    rows.ok_or_else(|| {
        super::accuracy::saved(
            &setup.file,
            "no volume_contraction.rest_density_scale".into(),
        )
    })
}

/// What `run` measured: a row per frame of each scene, how each run went, and the pictures
/// it wrote.
pub struct VolumeResults {
    pub rows: Vec<VolumeRow>,
    pub runs: Vec<VolumeRun>,
    pub pictures: Vec<PathBuf>,
}

/// Runs each scene into out/runs/<name> (and without its program into <name>_at_rest), reads
/// its frames and draws its row of pictures.
pub fn run(ctx: &GpuContext, scenes: &[PathBuf], out: &Path) -> Result<VolumeResults, Error> {
    let (mut rows, mut runs, mut written) = (Vec::new(), Vec::new(), Vec::new());
    for file in scenes {
        let name = file
            .file_stem()
            .map_or("scene".into(), |s| s.to_string_lossy().into_owned());
        let dir = out.join("runs").join(&name);
        let (setup, summary) = super::run_scene(ctx, file, Vec::new(), &dir, None)?;
        let summary = summary?;
        let reference = out.join("runs").join(format!("{name}_at_rest"));
        let keep = "volume_contraction.rest_density_scale=[[0.0,1.0]]".to_string();
        super::run_scene(ctx, file, vec![keep], &reference, None)?.1?;
        let rows_of = program(&setup)?;
        let saved = SavedRun::open(&dir, &[])?;
        let at_rest = SavedRun::open(&reference, &[])?;
        for ((t, f), (_, g)) in saved.frames.iter().zip(&at_rest.frames) {
            let (top, h) = top_of(&dir.join("frames").join(f))?;
            rows.push(VolumeRow {
                scene: name.clone(),
                time: *t,
                factor: table_at(&rows_of, *t),
                top,
                reference: top_of(&reference.join("frames").join(g))?.0,
                support_max: h,
            });
        }
        let png = out.join(format!("fig4_{}.png", name.trim_start_matches("fig4_")));
        picture_row(ctx, &saved, &PICTURES, &png, |t| {
            let rho0 = setup.rest_density * table_at(&rows_of, t);
            format!("t = {t:.1} s, rho0 = {rho0:.0} kg/m^3")
        })?;
        written.push(png);
        runs.push(VolumeRun {
            scene: name,
            particles: summary.fluid_particles,
            steps: summary.steps,
            wall_s: summary.wall_s,
            unconverged: summary.step_control.unconverged_steps,
            redone: summary.step_control.retried_steps,
            status: summary.status,
        });
    }
    Ok(VolumeResults {
        rows,
        runs,
        pictures: written,
    })
}

/// A row of pictures of a saved run at `fractions` of its time, each labelled by `label(t)`,
/// into `png`.
fn picture_row(
    ctx: &GpuContext,
    saved: &SavedRun,
    fractions: &[f64],
    png: &Path,
    label: impl Fn(f64) -> String,
) -> Result<(), Error> {
    let mut renderer = saved.renderer(ctx)?;
    let boundary = saved.boundary(ctx, &renderer)?;
    let last = saved.frames.last().map_or(0.0, |f| f.0);
    let mut tiles = Vec::new();
    for p in fractions {
        let want = p * last;
        let k = (0..saved.frames.len())
            .min_by(|&a, &b| {
                (saved.frames[a].0 - want)
                    .abs()
                    .total_cmp(&(saved.frames[b].0 - want).abs())
            })
            .unwrap_or(0);
        let img = saved.render(ctx, &mut renderer, boundary.as_ref(), k)?;
        tiles.push((img, label(saved.frames[k].0)));
    }
    write_png(png, &montage(&tiles, tiles.len() as u32, [1.0; 3]))?;
    Ok(())
}

/// A melt that cools and freezes with its rest density from a density table, measured by
/// `cooling`.
pub struct Cooling {
    pub file: &'static str,
    /// The picture row's file, <name>.png.
    pub name: &'static str,
    /// The row's pictures at these fractions of the run.
    pub pictures: &'static [f64],
    /// What volume.md says of it.
    pub what: &'static str,
    /// How far `--quick` runs it (s).
    pub quick: f64,
}

/// The melt in a cup without surface tension, and the droplet on a plate with it.
pub const COOLING: [Cooling; 2] = [
    Cooling {
        file: "scenes/shrinking_melt_2d.toml",
        name: "shrinking_melt",
        pictures: &[0.0, 0.1, 0.3, 1.0],
        what: "Molten 316L at 1800 K cooling in a cold cup (scenes/shrinking_melt_2d.toml)",
        quick: 0.1,
    },
    Cooling {
        file: "scenes/solidifying_droplet_2d.toml",
        name: "solidifying_droplet",
        pictures: &[0.0, 0.2, 0.5, 1.0],
        what: "A molten 316L droplet at 1800 K on a cold plate, with surface tension and \
               adhesion (scenes/solidifying_droplet_2d.toml)",
        quick: 0.002,
    },
];

/// A cooling melt's volume at one time against its start, three ways.
#[derive(Clone, Debug)]
pub struct Shrinkage {
    pub time: f64,
    /// sum m / rho_i, the SPH density's volume (what the particles fill).
    pub sph: f64,
    /// sum m / rho0_i, the particles' rest volumes (the frames' rest_density, from the radii
    /// the GPU gave).
    pub rest: f64,
    /// sum m / rho0(T_i), the density table at the particles' temperatures (on the host).
    pub table: f64,
    /// sum m / rho_i of the same melt at its start's constant rest density (a run without
    /// volume contraction): what the free surface, the cohesion and the freezing surrogate do
    /// to the filled volume by themselves.
    pub constant: f64,
    /// The share of particles frozen (liquid fraction 0).
    pub frozen: f64,
}

/// Runs a cooling melt (to `until`, else its end time) into out/runs/, and again at its
/// start's constant rest density (<scene>_constant), measures each frame's volumes
/// (Shrinkage, each over the first frame's) and draws a row of pictures coloured by rest
/// density, <name>.png.
pub fn cooling(
    ctx: &GpuContext,
    scene: &Cooling,
    until: Option<f64>,
    out: &Path,
) -> Result<(Vec<Shrinkage>, PathBuf), Error> {
    let file = Path::new(scene.file);
    let stem = file
        .file_stem()
        .map_or("run".into(), |s| s.to_string_lossy());
    let dir = out.join("runs").join(stem.as_ref());
    let (setup, summary) = super::run_scene(ctx, file, Vec::new(), &dir, until)?;
    summary?;
    let material = setup.scene.fluids.first().map(|f| f.material.clone());
    let density = material
        .as_ref()
        .map(|m| setup.scene.materials[m].density.clone());
    let (Some(material), Some(crate::scene::Property::Table(table))) = (material, density) else {
        return Err(super::accuracy::saved(
            file,
            "the melt has no density table".into(),
        ));
    };
    // the fluid's material as a copy at the start's density, so that walls of the same
    // material keep the table (and store their heat as in the run with it); the geometric
    // method with a program that keeps the rest density (bitwise the constant path), which a
    // wall's table needs
    let mut fixed = setup.scene.materials[&material].clone();
    fixed.density = crate::scene::Property::Constant(setup.rest_density);
    let fixed = toml::Value::try_from(&fixed).map_err(|e| {
        super::accuracy::saved(file, format!("the material does not serialise: {e}"))
    })?;
    let mut constant = vec![
        // toml writes a table value inline, as an override takes it
        format!("materials.{material}_constant={fixed}"),
        "volume_contraction.rest_density_scale=[[0.0, 1.0]]".into(),
        "render.field=\"temperature\"".into(),
    ];
    for (k, body) in setup.scene.fluids.iter().enumerate() {
        if body.material == material {
            constant.push(format!("fluid.{k}.material=\"{material}_constant\""));
        }
    }
    let constant_dir = out.join("runs").join(format!("{stem}_constant"));
    let (_, summary) = super::run_scene(ctx, file, constant, &constant_dir, until)?;
    summary?;
    let constant_frames = SavedRun::open(&constant_dir, &[])?.frames;
    let saved = SavedRun::open(&dir, &[])?;
    // frames are written at the first step past each output time: within a step of it
    let near = 0.05 * setup.scene.output.interval;
    let paired = saved.frames.len() == constant_frames.len()
        && saved
            .frames
            .iter()
            .zip(&constant_frames)
            .all(|(a, b)| (a.0 - b.0).abs() < near);
    if !paired {
        return Err(super::accuracy::saved(
            &constant_dir,
            format!("its frames are not within {near:.3e} s of the run with the table's"),
        ));
    }
    let mut rows: Vec<Shrinkage> = Vec::new();
    for ((t, f), (_, c)) in saved.frames.iter().zip(&constant_frames) {
        let path = dir.join("frames").join(f);
        let data = vtk::read_frame_data(
            &path,
            &["density", "rest_density", "temperature", "liquid_fraction"],
        )
        .map_err(|e| super::accuracy::saved(&path, e))?;
        let sum = |v: &mut dyn Iterator<Item = f64>| v.map(|x| setup.mass / x).sum::<f64>();
        let values = |name: &str| data.values(name).iter().map(|v| *v as f64);
        let temperatures: Vec<f64> = values("temperature").collect();
        let frozen = values("liquid_fraction").filter(|l| *l <= 0.0).count();
        let path = constant_dir.join("frames").join(c);
        let twin = vtk::read_frame_data(&path, &["density"])
            .map_err(|e| super::accuracy::saved(&path, e))?;
        rows.push(Shrinkage {
            time: *t,
            sph: sum(&mut values("density")),
            rest: sum(&mut values("rest_density")),
            table: sum(&mut temperatures.iter().map(|t| table_at(&table, *t))),
            // the twin's particles have the same mass (the same rest density at the start)
            constant: sum(&mut twin.values("density").iter().map(|v| *v as f64)),
            frozen: frozen as f64 / temperatures.len().max(1) as f64,
        });
    }
    if let Some(first) = rows.first().cloned() {
        for r in &mut rows {
            r.sph /= first.sph;
            r.rest /= first.rest;
            r.table /= first.table;
            r.constant /= first.constant;
        }
    }
    let png = out.join(format!("{}.png", scene.name));
    picture_row(ctx, &saved, scene.pictures, &png, |t| {
        format!("t = {t:.2} s")
    })?;
    Ok((rows, png))
}

/// volume.csv, the height chart and volume.md (with the lists' cost of mixed_radii.rs).
pub fn write(
    out: &Path,
    rows: &[VolumeRow],
    runs: &[VolumeRun],
    lists: &[super::mixed_radii::ListCost],
    shrinkage: &[(&Cooling, Vec<Shrinkage>)],
    adapter: &str,
) -> Result<Vec<PathBuf>, Error> {
    let mut csv = String::from("scene,time_s,factor,top_m,top_at_rest_m,support_max_m\n");
    for r in rows {
        writeln!(
            csv,
            "{},{},{},{},{},{}",
            r.scene, r.time, r.factor, r.top, r.reference, r.support_max
        )
        .expect("write to a String");
    }
    let path = out.join("volume.csv");
    crate::output::write_atomic(&path, csv.as_bytes())?;
    let mut written = vec![path];
    let mut series = Vec::new();
    for run in runs {
        let mine: Vec<&VolumeRow> = rows.iter().filter(|r| r.scene == run.scene).collect();
        series.push(Series {
            label: run.scene.clone(),
            points: mine.iter().map(|r| (r.time, r.top / r.reference)).collect(),
        });
        if series.len() == 1 {
            series.push(Series {
                label: "rho0_ref / rho0(t)".into(),
                points: mine.iter().map(|r| (r.time, 1.0 / r.factor)).collect(),
            });
        }
    }
    let chart = chart::lines(
        "The seed's Figure 4: the column's top against its rest density",
        adapter,
        Axis {
            label: "time (s)",
            log: false,
        },
        Axis {
            label: "top / top of the column at rest",
            log: false,
        },
        &series,
        &[],
    );
    written.extend(chart.write(&out.join("volume_height.png"))?);
    let mut md = format!(
        "# Volume contraction: the seed's Figure 4\n\n{adapter}. The column's top (highest \
         particle plus its radius h_i / 4) at the end of the hold at half the rest density and \
         at the end of the run, over the same column's without the program at the same \
         time.\n\n\
         | scene | particles | steps | wall (s) | unconverged | redone | top at half density | top at the end | status |\n\
         |---|---|---|---|---|---|---|---|---|\n"
    );
    for run in runs {
        let mine: Vec<&VolumeRow> = rows.iter().filter(|r| r.scene == run.scene).collect();
        let ratio = |r: &VolumeRow| r.top / r.reference;
        let half = mine
            .iter()
            .rev()
            .find(|r| r.factor <= 0.5 + 1e-9)
            .map_or(f64::NAN, |r| ratio(r));
        let end = mine.last().map_or(f64::NAN, |r| ratio(r));
        writeln!(
            md,
            "| {} | {} | {} | {:.1} | {} | {} | {half:.3} | {end:.3} | {} |",
            run.scene,
            run.particles,
            run.steps,
            run.wall_s,
            run.unconverged,
            run.redone,
            run.status
        )
        .expect("write to a String");
    }
    if let Some(first) = lists.first() {
        write!(
            md,
            "\nThe neighbour sort and lists of the bench dam break's block at rest ({} particles, \
             384 list slots each), wall ms per build, interleaved rounds \
             (src/bench/mixed_radii.rs): without volume contraction, and with it, the grid's \
             cells then 2h wide for every set of radii:\n\n\
             | radii | neighbours per particle | ms per build | against the first |\n\
             |---|---|---|---|\n",
            first.particles
        )
        .expect("write to a String");
        for l in lists {
            writeln!(
                md,
                "| {} | {:.1} | {:.2} | {:.2} |",
                l.radii,
                l.neighbours,
                l.ms,
                l.ms / first.ms
            )
            .expect("write to a String");
        }
    }
    for (scene, shrinkage) in shrinkage.iter().filter(|(_, s)| !s.is_empty()) {
        write!(
            md,
            "\n{}, its rest density from the density table: the volume over the start's \
             three ways: what the particles fill (sum m / rho_i), their rest volumes from the \
             radii the GPU gave (sum m / rho0_i) and the table at their temperatures \
             (sum m / rho0(T_i), host); and the filled volume over that of the same run at \
             the start's constant rest density (what the free surface, the cohesion and the \
             freezing surrogate do by themselves). Frozen particles are held still, so the \
             filled volume follows the rest volume only while the melt is liquid.\n\n\
             | t (s) | frozen | filled | rest volumes | table | filled / at constant density |\n\
             |---|---|---|---|---|---|\n",
            scene.what
        )
        .expect("write to a String");
        // about ten rows, the last one included
        let every = (shrinkage.len() / 10).max(1);
        let last = shrinkage.len() - 1;
        for r in shrinkage
            .iter()
            .enumerate()
            .filter(|(k, _)| k % every == 0 || *k == last)
            .map(|(_, r)| r)
        {
            writeln!(
                md,
                "| {:.2} | {:.0} % | {:.4} | {:.4} | {:.4} | {:.4} |",
                r.time,
                100.0 * r.frozen,
                r.sph,
                r.rest,
                r.table,
                r.sph / r.constant
            )
            .expect("write to a String");
        }
    }
    let path = out.join("volume.md");
    crate::output::write_atomic(&path, md.as_bytes())?;
    written.push(path);
    Ok(written)
}
