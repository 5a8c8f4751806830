//! `smelt render`: a run's saved frames drawn to PNG, a montage or an animated GIF.

use super::AdapterArg;
use anyhow::{Context, Result};
use std::path::PathBuf;

#[derive(clap::Args)]
#[command(group(clap::ArgGroup::new("sequence").args(["montage", "gif"])))]
pub struct RenderArgs {
    /// Run folders (several with --montage).
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    /// Frame index: 0 is the first, -1 (the default) the last.
    #[arg(long, allow_hyphen_values = true, conflicts_with_all = ["all", "montage", "gif"])]
    frame: Option<i64>,
    /// Every frame, into the --out folder.
    #[arg(long, conflicts_with_all = ["montage", "gif"])]
    all: bool,
    /// velocity | pressure | density | temperature | liquid_fraction (default: the scene's
    /// render.field).
    #[arg(long)]
    field: Option<String>,
    /// viridis | inferno | coolwarm.
    #[arg(long)]
    colormap: Option<String>,
    /// Colour range MIN:MAX in the field's unit (default: the scene's for its own field, else
    /// the frames').
    #[arg(long, value_name = "MIN:MAX", allow_hyphen_values = true)]
    range: Option<String>,
    /// A camera value, e.g. --camera position=4,3,5 --camera target=1,0.5,0.5 (keys: position,
    /// target, up, fov_deg, extent).
    #[arg(long, value_name = "KEY=VALUE")]
    camera: Vec<String>,
    /// Picture size WxH (pixels).
    #[arg(long, value_name = "WxH")]
    size: Option<String>,
    /// Output PNG (a folder with --all). Default: DIR/render/.
    #[arg(long)]
    out: Option<PathBuf>,
    /// One picture of several frames or runs side by side, labelled.
    #[arg(long)]
    montage: bool,
    /// Frame indices for --montage (default: the last frame of each run) or --gif (default: all).
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        requires = "sequence"
    )]
    frames: Vec<i64>,
    /// Montage columns. Default: about square.
    #[arg(long, requires = "montage")]
    columns: Option<u32>,
    /// An animated GIF of every frame (or of --frames), looping. Default file: DIR/render/run.gif.
    #[arg(long)]
    gif: bool,
    /// GIF frames per second (1 to 100).
    #[arg(long, default_value_t = 10.0)]
    fps: f64,
    /// Any render value by its path, e.g. --set render.clip.normal=[0,0,1].
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    #[command(flatten)]
    adapter: AdapterArg,
}

impl RenderArgs {
    /// The flags as `render.*` assignments, checked with the scene.
    fn overrides(&self) -> Result<Vec<String>> {
        let mut o = Vec::new();
        if let Some(f) = &self.field {
            o.push(format!("render.field=\"{f}\""));
        }
        if let Some(c) = &self.colormap {
            o.push(format!("render.colormap=\"{c}\""));
        }
        if let Some(r) = &self.range {
            let (lo, hi) = r
                .split_once(':')
                .with_context(|| format!("--range {r}: expected MIN:MAX"))?;
            o.push(format!("render.range=[{lo}, {hi}]"));
        }
        if let Some(sz) = &self.size {
            let (w, h) = sz
                .split_once(['x', 'X'])
                .with_context(|| format!("--size {sz}: expected WxH, e.g. 1920x1080"))?;
            o.push(format!("render.size=[{w}, {h}]"));
        }
        for c in &self.camera {
            let (k, v) = c
                .split_once('=')
                .with_context(|| format!("--camera {c}: expected KEY=VALUE"))?;
            let value = if v.contains(',') {
                format!("[{v}]")
            } else {
                v.to_string()
            };
            o.push(format!("render.camera.{k}={value}"));
        }
        o.extend(self.set.iter().cloned());
        Ok(o)
    }
}

/// A frame index (negative from the end) into `n` frames.
fn frame_index(i: i64, n: usize, dir: &std::path::Path) -> Result<usize> {
    let k = if i < 0 { n as i64 + i } else { i };
    if k < 0 || k >= n as i64 {
        anyhow::bail!(
            "{}: frame {i} does not exist (the run has {n} frames, 0..{})",
            dir.display(),
            n - 1
        );
    }
    Ok(k as usize)
}

pub fn render_command(a: RenderArgs) -> Result<()> {
    use smelt::render::{montage, write_png, SavedRun};
    let overrides = a.overrides()?;
    let ctx = a.adapter.context()?;
    let runs = a
        .dirs
        .iter()
        .map(|d| SavedRun::open(d, &overrides))
        .collect::<Result<Vec<_>, _>>()?;
    let default_dir = a.dirs[0].join("render");
    let mut written = Vec::new();
    if a.gif {
        if runs.len() > 1 {
            anyhow::bail!("--gif takes one run folder");
        }
        if !(1.0..=100.0).contains(&a.fps) {
            anyhow::bail!("--fps {}: give 1 to 100 frames per second", a.fps);
        }
        let run = &runs[0];
        let mut renderer = run.renderer(&ctx)?;
        let boundary = run.boundary(&ctx, &renderer)?;
        let picks: Vec<usize> = if a.frames.is_empty() {
            (0..run.frames.len()).collect()
        } else {
            a.frames
                .iter()
                .map(|&i| frame_index(i, run.frames.len(), &run.dir))
                .collect::<Result<_>>()?
        };
        let out = a.out.clone().unwrap_or(default_dir.join("run.gif"));
        create_parent(&out)?;
        let pictures = picks
            .into_iter()
            .map(|k| run.render(&ctx, &mut renderer, boundary.as_ref(), k));
        smelt::render::write_gif(&out, a.fps, pictures)?;
        written.push(out);
    } else if a.montage {
        let mut tiles = Vec::new();
        for run in &runs {
            let mut renderer = run.renderer(&ctx)?;
            let boundary = run.boundary(&ctx, &renderer)?;
            let picks = if a.frames.is_empty() {
                vec![-1]
            } else {
                a.frames.clone()
            };
            for i in picks {
                let k = frame_index(i, run.frames.len(), &run.dir)?;
                let img = run.render(&ctx, &mut renderer, boundary.as_ref(), k)?;
                let name = run
                    .dir
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default();
                // each picture carries its time already (render::finish)
                tiles.push((img, name));
            }
        }
        let columns = a
            .columns
            .unwrap_or((tiles.len() as f64).sqrt().ceil() as u32);
        let img = montage(&tiles, columns, runs[0].scene.render.background);
        let out = a.out.clone().unwrap_or(default_dir.join("montage.png"));
        create_parent(&out)?;
        write_png(&out, &img)?;
        written.push(out);
    } else {
        if runs.len() > 1 {
            anyhow::bail!("several run folders need --montage");
        }
        let run = &runs[0];
        let mut renderer = run.renderer(&ctx)?;
        let boundary = run.boundary(&ctx, &renderer)?;
        let picks: Vec<usize> = if a.all {
            (0..run.frames.len()).collect()
        } else {
            vec![frame_index(
                a.frame.unwrap_or(-1),
                run.frames.len(),
                &run.dir,
            )?]
        };
        for k in picks {
            let img = run.render(&ctx, &mut renderer, boundary.as_ref(), k)?;
            let file = run.frames[k].1.replace(".vtp", ".png");
            let out = match (&a.out, a.all) {
                (Some(dir), true) => dir.join(&file),
                (Some(f), false) => f.clone(),
                (None, _) => default_dir.join(&file),
            };
            create_parent(&out)?;
            write_png(&out, &img)?;
            written.push(out);
        }
    }
    for w in &written {
        println!("{}", w.display());
    }
    Ok(())
}

fn create_parent(path: &std::path::Path) -> Result<()> {
    if let Some(p) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(p).with_context(|| format!("cannot create {}", p.display()))?;
    }
    Ok(())
}
