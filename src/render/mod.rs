//! Offscreen particle pictures, headless, on any adapter: sphere impostors (discs in 2D)
//! coloured by a field through a perceptual colour map, with a colour bar and the simulated
//! time, written as PNG. Pictures come from the live GPU buffers during a run
//! (`smelt run --render`) or from saved frames (`smelt render DIR`), through the same draw.
//!
//! camera.rs: the view; gpu.rs: pipelines, targets, the draw; colormap.rs: the colour tables;
//! font.rs: the embedded font and its rasteriser; overlay.rs: text and colour bar on the host;
//! this file: pictures, saved runs, montages.

pub mod camera;
pub mod colormap;
pub mod font;
pub mod gpu;
pub mod overlay;

pub use gpu::{ParticleSet, RawPicture, Renderer, SetKind};

use crate::error::{Error, GpuError, OutputError};
use crate::gpu::GpuContext;
use crate::output::{vtk, write_atomic};
use crate::scene::{self, RenderField, Scene};
use crate::sim::volume_contraction::SUPPORT_RADIUS;
use crate::sim::Reduce;
use image::{Rgba, RgbaImage};
use std::path::{Path, PathBuf};

/// The picture from what the GPU drew: the time in a corner and the colour bar.
pub fn finish(renderer: &Renderer, raw: RawPicture, time: f64) -> RgbaImage {
    let s = &renderer.settings;
    let mut img = RgbaImage::from_raw(s.size[0], s.size[1], raw.pixels).expect("w x h x 4 bytes");
    let ink = overlay::ink(s.background);
    let (name, unit) = s.field.label();
    overlay::colour_bar(&mut img, &renderer.table, raw.range, name, unit, ink);
    overlay::time_label(&mut img, time, ink);
    img
}

/// Draws a picture: the fluid coloured by its field, conducting walls coloured alike
/// (`walls`), the boundary, the overlay.
pub fn picture(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    fluid: &ParticleSet,
    walls: Option<&ParticleSet>,
    boundary: Option<&ParticleSet>,
    time: f64,
) -> Result<RgbaImage, GpuError> {
    let raw = renderer.draw(ctx, fluid, walls, boundary)?;
    Ok(finish(renderer, raw, time))
}

/// The automatic colour range as shaders/render_field.wgsl `value_range` takes it, on the CPU
/// (for tests): min..max, or with `clip` > 0 the range that leaves out that fraction of the
/// values at each end, by a 256-bin histogram, refined once if the edges found span fewer than
/// 32 bins; an end stays where it was (the min or max, or the first round's edge) when its cut
/// falls into the end bin.
pub fn clipped_range(values: &[f32], clip: f32) -> [f32; 2] {
    const BINS: usize = 256;
    let mut e = values
        .iter()
        .fold([f32::MAX, f32::MIN], |[a, b], &x| [a.min(x), b.max(x)]);
    let cut = (clip * values.len() as f32).floor() as u32;
    for _ in 0..2 {
        if cut == 0 || e[1] <= e[0] {
            break;
        }
        let w = (e[1] - e[0]) / BINS as f32;
        let mut hist = [0u32; BINS];
        for &x in values {
            let k = (((x - e[0]) / w).floor() as i32).clamp(0, BINS as i32 - 1);
            hist[k as usize] += 1;
        }
        let mut below = 0;
        let mut k0 = 0;
        while k0 < BINS - 1 {
            below += hist[k0];
            if below > cut {
                break;
            }
            k0 += 1;
        }
        let mut above = 0;
        let mut k1 = BINS - 1;
        while k1 > 0 {
            above += hist[k1];
            if above > cut {
                break;
            }
            k1 -= 1;
        }
        let low = if k0 == 0 { e[0] } else { e[0] + k0 as f32 * w };
        let high = if k1 == BINS - 1 {
            e[1]
        } else {
            e[0] + (k1 + 1) as f32 * w
        };
        if high > low {
            e = [low, high];
        }
        if k1 >= k0 + 32 {
            break;
        }
    }
    e
}

/// A picture as PNG bytes.
pub fn encode_png(img: &RgbaImage) -> Result<Vec<u8>, image::ImageError> {
    let mut bytes = Vec::new();
    img.write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Png,
    )?;
    Ok(bytes)
}

/// Writes a picture as PNG (atomically: a reader never sees half a file).
pub fn write_png(path: &Path, img: &RgbaImage) -> Result<(), OutputError> {
    let bytes = encode_png(img).map_err(|e| OutputError::Saved {
        path: path.to_path_buf(),
        reason: format!("cannot encode PNG: {e}"),
    })?;
    write_atomic(path, &bytes)
}

/// Writes pictures as one looping animated GIF at `fps` frames per second (atomically, once all
/// are encoded; each picture is quantised to its own 256 colours). Returns how many frames.
pub fn write_gif(
    path: &Path,
    fps: f64,
    pictures: impl IntoIterator<Item = Result<RgbaImage, Error>>,
) -> Result<usize, Error> {
    use image::codecs::gif::{GifEncoder, Repeat};
    let failed = |e: image::ImageError| OutputError::Saved {
        path: path.to_path_buf(),
        reason: format!("cannot encode GIF: {e}"),
    };
    let mut bytes = Vec::new();
    let mut count = 0;
    {
        // speed 10 of 1..30: NeuQuant's sampling; 1 is slowest and finest
        let mut gif = GifEncoder::new_with_speed(&mut bytes, 10);
        gif.set_repeat(Repeat::Infinite).map_err(failed)?;
        let delay = image::Delay::from_numer_denom_ms(1000, fps.round().max(1.0) as u32);
        for img in pictures {
            gif.encode_frame(image::Frame::from_parts(img?, 0, 0, delay))
                .map_err(failed)?;
            count += 1;
        }
    }
    write_atomic(path, &bytes)?;
    Ok(count)
}

/// The view a picture's field shows, and what it takes from it (the speed: the velocity's
/// length).
pub fn source(field: RenderField) -> (&'static str, Reduce) {
    match field {
        RenderField::Velocity => ("velocity", Reduce::Magnitude),
        RenderField::Pressure => ("pressure", Reduce::Value),
        RenderField::Density => ("density", Reduce::Value),
        RenderField::Temperature => ("temperature", Reduce::Value),
        RenderField::LiquidFraction => ("liquid_fraction", Reduce::Value),
        RenderField::RestDensity => ("rest_density", Reduce::Value),
    }
}

/// Particles for a draw: positions (m) and (value, radius in m) pairs.
pub type Particles = (Vec<[f32; 3]>, Vec<[f32; 2]>);

/// The value that colours each particle of a saved frame, as the live path computes it
/// (shaders/render_field.wgsl), with the particle radius (m).
pub fn frame_values(
    path: &Path,
    field: RenderField,
    radius: f32,
) -> Result<Particles, OutputError> {
    let saved = |reason: String| OutputError::Saved {
        path: path.to_path_buf(),
        reason,
    };
    let (name, reduce) = source(field);
    let frame = vtk::read_frame_data(path, &[name]).map_err(saved)?;
    let values = frame.scalars(name, reduce).unwrap_or_default();
    let pos = frame.pos;
    if values.len() != pos.len() {
        return Err(saved(format!(
            "{} values of `{name}` for {} points",
            values.len(),
            pos.len()
        )));
    }
    // with volume contraction each particle is drawn at its own radius, h_i / 4
    let own = vtk::read_frame(path, SUPPORT_RADIUS)
        .ok()
        .map(|(_, h)| h)
        .filter(|h| h.len() == pos.len());
    let radii: Vec<f32> = match own {
        Some(h) => h.iter().map(|h| 0.25 * h).collect(),
        None => vec![radius; pos.len()],
    };
    Ok((
        pos,
        values.into_iter().zip(radii).map(|(v, r)| [v, r]).collect(),
    ))
}

/// A finished run folder: its scene (from run.json, with `render.*` overrides), its frames.
pub struct SavedRun {
    pub dir: PathBuf,
    pub scene: Scene,
    /// (time in s, file name in frames/)
    pub frames: Vec<(f64, String)>,
    /// The picture colours the conducting walls: a thermal field, and wall frames with their
    /// `conducts` flag (runs written before walls were coloured draw them grey).
    coloured_walls: bool,
}

impl SavedRun {
    pub fn open(dir: &Path, overrides: &[String]) -> Result<SavedRun, Error> {
        let json_path = dir.join("run.json");
        let saved = |path: &Path, reason: String| OutputError::Saved {
            path: path.to_path_buf(),
            reason,
        };
        let text = std::fs::read_to_string(&json_path).map_err(|e| {
            saved(
                &json_path,
                format!("cannot read ({e}); is {} a run folder?", dir.display()),
            )
        })?;
        let json: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| saved(&json_path, format!("not JSON: {e}")))?;
        let scene: Scene = serde_json::from_value(json["scene"].clone())
            .map_err(|e| saved(&json_path, format!("key `scene`: {e}")))?;
        let scene = scene::override_render(&json_path, &scene, overrides)?;
        let pvd = dir
            .join("frames")
            .join(crate::output::vtk::FRAMES_COLLECTION);
        let frames = vtk::read_collection(&pvd).map_err(|e| saved(&pvd, e))?;
        if frames.is_empty() {
            return Err(saved(&pvd, "the run wrote no frames".into()).into());
        }
        let thermal = matches!(
            scene.render.field,
            RenderField::Temperature | RenderField::LiquidFraction
        );
        let first = dir.join("frames").join(vtk::walls_name(&frames[0].1));
        let tag = b"Name=\"conducts\"";
        let coloured_walls =
            thermal && std::fs::read(&first).is_ok_and(|b| b.windows(tag.len()).any(|w| w == tag));
        Ok(SavedRun {
            dir: dir.to_path_buf(),
            scene,
            frames,
            coloured_walls,
        })
    }

    /// A renderer for this run's scene.
    pub fn renderer(&self, ctx: &GpuContext) -> Result<Renderer, GpuError> {
        let d = &self.scene.domain;
        let v = |x: &[f64]| glam::DVec3::new(x[0], x[1], x.get(2).copied().unwrap_or(0.0));
        Renderer::new(
            ctx,
            &self.scene.render,
            self.scene.dimension,
            v(&d.min),
            v(&d.max),
        )
    }

    /// The walls' thermal frame beside frame `index` (walls_NNNNN.vtp) when the picture
    /// colours the conducting walls.
    fn walls_file(&self, index: usize) -> Option<PathBuf> {
        let file = vtk::walls_name(&self.frames.get(index)?.1);
        self.coloured_walls
            .then(|| self.dir.join("frames").join(file))
    }

    /// Per wall particle: 1 if its wall conducts (from a walls_NNNNN.vtp), `n` of them.
    fn conducting(path: &Path, n: usize) -> Result<Vec<f32>, OutputError> {
        let saved = |reason: String| OutputError::Saved {
            path: path.to_path_buf(),
            reason,
        };
        let (_, flags) = vtk::read_frame(path, "conducts").map_err(saved)?;
        if flags.len() != n {
            return Err(saved(format!(
                "{} wall particles where boundary.vtp has {n}",
                flags.len()
            )));
        }
        Ok(flags)
    }

    /// The boundary particles drawn grey, if the run wrote them (without the conducting
    /// walls where those are coloured).
    pub fn boundary(
        &self,
        ctx: &GpuContext,
        renderer: &Renderer,
    ) -> Result<Option<ParticleSet>, OutputError> {
        let path = self.dir.join("frames").join(vtk::BOUNDARY_FILE);
        if !path.exists() {
            return Ok(None);
        }
        Ok(Some(self.grey_boundary(
            ctx,
            renderer,
            &path,
            self.walls_file(0),
        )?))
    }

    /// The boundary particles of `path` drawn grey, without the conducting walls of `walls`.
    fn grey_boundary(
        &self,
        ctx: &GpuContext,
        renderer: &Renderer,
        path: &Path,
        walls: Option<PathBuf>,
    ) -> Result<ParticleSet, OutputError> {
        let (pos, _) = vtk::read_frame(path, "points").map_err(|reason| OutputError::Saved {
            path: path.to_path_buf(),
            reason,
        })?;
        let r = self.scene.particle_radius as f32;
        let mut values = vec![[0.0, r]; pos.len()];
        if let Some(walls) = walls {
            for (v, c) in values.iter_mut().zip(Self::conducting(&walls, pos.len())?) {
                if c > 0.0 {
                    v[1] = 0.0;
                }
            }
        }
        Ok(renderer.upload(ctx, SetKind::Boundary, &pos, &values))
    }

    /// Renders frame `index` (an index into `frames`), with the boundary where that frame has
    /// it (boundary_NNNNN.vtp: a body moves), else with `boundary`.
    pub fn render(
        &self,
        ctx: &GpuContext,
        renderer: &mut Renderer,
        boundary: Option<&ParticleSet>,
        index: usize,
    ) -> Result<RgbaImage, Error> {
        let (time, file) = &self.frames[index];
        let path = self.dir.join("frames").join(file);
        let (pos, values) = frame_values(
            &path,
            renderer.settings.field,
            self.scene.particle_radius as f32,
        )?;
        let fluid = renderer.upload(ctx, SetKind::Fluid, &pos, &values);
        let walls = match self.walls_file(index) {
            Some(path) => {
                let r = self.scene.particle_radius as f32;
                let (pos, mut values) = frame_values(&path, renderer.settings.field, r)?;
                for (v, c) in values.iter_mut().zip(Self::conducting(&path, pos.len())?) {
                    if c == 0.0 {
                        v[1] = 0.0;
                    }
                }
                Some(renderer.upload(ctx, SetKind::Fluid, &pos, &values))
            }
            None => None,
        };
        let moved = self.dir.join("frames").join(vtk::boundary_name(file));
        let moved = match moved.exists() {
            true => Some(self.grey_boundary(ctx, renderer, &moved, self.walls_file(index))?),
            false => None,
        };
        Ok(picture(
            ctx,
            renderer,
            &fluid,
            walls.as_ref(),
            moved.as_ref().or(boundary),
            *time,
        )?)
    }
}

/// Tiles in a grid of `columns`, each with its label under it.
pub fn montage(tiles: &[(RgbaImage, String)], columns: u32, background: [f64; 3]) -> RgbaImage {
    let columns = columns.clamp(1, tiles.len().max(1) as u32);
    let rows = (tiles.len() as u32).div_ceil(columns);
    let (tw, th) = tiles.iter().fold((1, 1), |(w, h), (t, _)| {
        (w.max(t.width()), h.max(t.height()))
    });
    let px = overlay::text_px(th);
    let label_h = (px * 1.4).ceil() as u32;
    let gap = (px / 3.0).ceil() as u32;
    let bg = Rgba([
        colormap::to_u8(background[0] as f32),
        colormap::to_u8(background[1] as f32),
        colormap::to_u8(background[2] as f32),
        255,
    ]);
    let ink = overlay::ink(background);
    let mut img = RgbaImage::from_pixel(
        columns * (tw + gap) + gap,
        rows * (th + label_h + gap) + gap,
        bg,
    );
    for (k, (tile, label)) in tiles.iter().enumerate() {
        let (col, row) = (k as u32 % columns, k as u32 / columns);
        let x = gap + col * (tw + gap);
        let y = gap + row * (th + label_h + gap);
        image::imageops::replace(&mut img, tile, x as i64, y as i64);
        let lx = x + tw.saturating_sub(font::text_width(label, px)) / 2;
        let ly = y + th + (px * 0.2).round() as u32;
        font::draw(&mut img, lx as i64, ly as i64, label, px, ink);
    }
    img
}

/// Pictures of a running simulation, drawn from its own buffers.
pub struct LiveRender {
    renderer: Renderer,
    fluid: ParticleSet,
    /// Conducting walls, coloured with a thermal field.
    walls: Option<ParticleSet>,
    boundary: ParticleSet,
}

impl LiveRender {
    pub fn new(
        ctx: &GpuContext,
        setup: &crate::scene::Setup,
        sim: &crate::sim::Simulation,
    ) -> Result<LiveRender, GpuError> {
        let renderer = Renderer::new(
            ctx,
            &setup.scene.render,
            setup.dim,
            setup.domain_min,
            setup.domain_max,
        )?;
        let r = setup.radius as f32;
        let (name, reduce) = source(setup.scene.render.field);
        let view =
            sim.views.iter().find(|v| v.name == name).ok_or_else(|| {
                GpuError::Readback(format!("the simulation has no field `{name}`"))
            })?;
        let fluid = renderer
            .live_fluid(ctx, &sim.fields, view, reduce, r, setup.variable_support)
            .ok_or_else(|| GpuError::Readback(format!("`{name}` cannot be drawn live")))?;
        let thermal = matches!(
            setup.scene.render.field,
            RenderField::Temperature | RenderField::LiquidFraction
        );
        let pos = sim.fields.buffer(crate::sim::boundary::akinci2012::POS);
        let n = sim.n_boundary();
        let conducting = setup.thermal.as_ref().is_some_and(|t| t.conducting_walls());
        let (walls, boundary) = if thermal && conducting {
            let state = sim
                .fields
                .buffer(crate::sim::thermal::enthalpy::WALL_THERMAL);
            let (walls, grey) = renderer.live_walls(ctx, pos, state, n, r);
            (Some(walls), grey)
        } else {
            (None, renderer.live_boundary(ctx, pos, n, r))
        };
        Ok(LiveRender {
            renderer,
            fluid,
            walls,
            boundary,
        })
    }

    pub fn render(&mut self, ctx: &GpuContext, time: f64) -> Result<RgbaImage, GpuError> {
        picture(
            ctx,
            &mut self.renderer,
            &self.fluid,
            self.walls.as_ref(),
            Some(&self.boundary),
            time,
        )
    }
}
