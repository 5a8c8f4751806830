//! Charts of the benchmark, drawn with plotters: lines on linear or log axes, stacked bars and a
//! stable/unstable map, each written as PNG (plotters' bitmap backend with the text of
//! bitmap.rs, encoded with `image`) and as SVG beside it. Text is the embedded DejaVu Sans (render/font.rs), registered with
//! plotters as its sans-serif family, so no system font is read; the SVG names the family
//! `sans-serif` and leaves the glyphs to its viewer.

use super::bitmap::Bitmap;
use crate::error::OutputError;
use crate::render::font::{self, DEJAVU_SANS};
use image::RgbaImage;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::ops::Range;
use std::path::{Path, PathBuf};

const W: u32 = 800;
const H: u32 = 500;
/// The band above the plot for the title and the subtitle.
const HEAD: u32 = 52;
/// The band right of the plot for the legend.
const LEGEND: u32 = 230;
const INK: RGBColor = RGBColor(20, 20, 20);
const GREY: RGBColor = RGBColor(100, 100, 100);
const GRID: RGBColor = RGBColor(215, 215, 215);
/// The minor lines of a log axis (2 to 9 times a power of ten, where not labelled).
const FAINT: RGBColor = RGBColor(238, 238, 238);
/// Line colours (Okabe & Ito's colour-blind safe set, then grey and dark red).
const PALETTE: [RGBColor; 9] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
    RGBColor(150, 150, 150),
    RGBColor(140, 30, 30),
];
const STABLE: RGBColor = PALETTE[2];
const UNSTABLE: RGBColor = PALETTE[1];
/// Text sizes in pixels from ascent to descent: title, subtitle and axis names, tick labels and
/// legend.
const TITLE_PX: f64 = 17.0;
const NAME_PX: f64 = 14.0;
const LABEL_PX: f64 = 13.0;

/// One line of a chart: its legend label and (x, y) points, drawn in order.
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

/// An axis: its label and whether it is logarithmic.
pub struct Axis<'a> {
    pub label: &'a str,
    pub log: bool,
}

/// A chart to draw, made by [`lines`], [`stacked_bars`] or [`stability_map`]: as a picture
/// ([`Chart::png`]), as SVG text ([`Chart::svg`]), or as both files ([`Chart::write`]).
pub struct Chart {
    title: String,
    subtitle: String,
    body: Body,
}

enum Body {
    Lines {
        x: Scale,
        y: Scale,
        x_name: String,
        y_name: String,
        series: Vec<Series>,
        marked: Vec<(f64, f64)>,
    },
    Bars {
        y: Scale,
        y_name: String,
        bars: Vec<(String, Vec<(String, f64)>)>,
        /// The parts' names in order of first appearance: their colours and the legend.
        parts: Vec<String>,
    },
    Map {
        x_name: String,
        x_values: Vec<String>,
        y_name: String,
        y_values: Vec<String>,
        cells: Vec<(usize, usize, bool)>,
    },
}

/// The value range of an axis; plotted linearly in the value or in its log10.
struct Scale {
    lo: f64,
    hi: f64,
    log: bool,
}

impl Scale {
    fn new(values: impl Iterator<Item = f64>, log: bool) -> Scale {
        let (mut lo, mut hi) = values
            .filter(|v| v.is_finite() && (!log || *v > 0.0))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        if !lo.is_finite() {
            (lo, hi) = (1.0, 10.0);
        }
        if log {
            // out to the nearest 1-2-5 values
            (lo, hi) = (round_125(lo, false), round_125(hi, true));
            if hi <= lo {
                (lo, hi) = (round_125(lo * 0.99, false), round_125(hi * 1.01, true));
            }
        } else {
            let pad = ((hi - lo) * 0.05).max(hi.abs() * 0.05).max(1e-12);
            (lo, hi) = (lo - pad, hi + pad);
        }
        Scale { lo, hi, log }
    }

    /// Whether a value can be drawn on this axis.
    fn takes(&self, v: f64) -> bool {
        v.is_finite() && (!self.log || v > 0.0)
    }

    /// Where a value is plotted: the value, or its log10.
    fn at(&self, v: f64) -> f64 {
        if self.log {
            v.log10()
        } else {
            v
        }
    }

    /// The value plotted at `p`.
    fn value(&self, p: f64) -> f64 {
        if self.log {
            10f64.powf(p)
        } else {
            p
        }
    }

    fn range(&self) -> Range<f64> {
        self.at(self.lo)..self.at(self.hi)
    }

    /// Tick values: on a log axis the 1-2-5 values over up to two decades, else the decades;
    /// about six round steps on a linear one.
    fn ticks(&self) -> Vec<f64> {
        if self.log {
            let (a, b) = (
                self.lo.log10().floor() as i32,
                self.hi.log10().ceil() as i32,
            );
            let steps: &[f64] = if b - a <= 2 { &[1.0, 2.0, 5.0] } else { &[1.0] };
            return (a..=b)
                .flat_map(|e| steps.iter().map(move |m| m * 10f64.powi(e)))
                .filter(|t| *t >= self.lo * 0.999 && *t <= self.hi * 1.001)
                .collect();
        }
        let raw = (self.hi - self.lo) / 6.0;
        let mag = 10f64.powf(raw.log10().floor());
        let step = [1.0, 2.0, 5.0, 10.0]
            .iter()
            .map(|m| m * mag)
            .find(|s| *s >= raw)
            .unwrap_or(10.0 * mag);
        let mut t = (self.lo / step).ceil() * step;
        let mut out = Vec::new();
        while t <= self.hi + 1e-9 * step {
            // no "-0" from round-off
            out.push(if t.abs() < 1e-9 * step { 0.0 } else { t });
            t += step;
        }
        out
    }

    /// The minor values of a log axis: 2 to 9 times each power of ten that are not ticks.
    fn minor(&self) -> Vec<f64> {
        if !self.log {
            return Vec::new();
        }
        let ticks = self.ticks();
        let (a, b) = (
            self.lo.log10().floor() as i32,
            self.hi.log10().ceil() as i32,
        );
        (a..=b)
            .flat_map(|e| (2..10).map(move |m| m as f64 * 10f64.powi(e)))
            .filter(|t| *t > self.lo * 1.001 && *t < self.hi * 0.999)
            .filter(|t| !ticks.iter().any(|k| (k / t - 1.0).abs() < 1e-9))
            .collect()
    }

    /// The axis as plotted: the ticks as its labelled grid lines and, on a log axis, the minor
    /// values as light ones.
    fn coord(&self) -> Coord {
        let at = |v: f64| self.at(v);
        Coord {
            range: self.range(),
            ticks: self.ticks().into_iter().map(at).collect(),
            light: self.minor().into_iter().map(at).collect(),
        }
    }
}

/// A linear axis in plotted values (log10 on a log axis) whose grid lines are given:
/// plotters' own f64 axis takes given key points only without its default label format.
struct Coord {
    range: Range<f64>,
    ticks: Vec<f64>,
    light: Vec<f64>,
}

impl Ranged for Coord {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let f = (v - self.range.start) / (self.range.end - self.range.start);
        if !f.is_finite() {
            return (limit.0 + limit.1) / 2;
        }
        limit.0 + ((limit.1 - limit.0) as f64 * f + 1e-3).floor() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.range.clone()
    }
}

/// The nearest value of the 1-2-5 series below (or above) a positive `v`.
fn round_125(v: f64, up: bool) -> f64 {
    let e = v.log10().floor();
    let base = 10f64.powf(e);
    let steps = [1.0, 2.0, 5.0, 10.0];
    let m = v / base;
    let pick = if up {
        steps.iter().copied().find(|s| *s >= m * 0.999_999)
    } else {
        steps.iter().rev().copied().find(|s| *s <= m * 1.000_001)
    };
    pick.unwrap_or(1.0) * base
}

/// A tick label: up to 4 significant digits, no trailing zeros.
fn tick_label(v: f64) -> String {
    if v != 0.0 && (v.abs() >= 1e5 || v.abs() < 1e-3) {
        return format!("{v:.0e}");
    }
    let digits = (3 - v.abs().log10().floor() as i32).clamp(0, 6) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// An axis's name, with "(log)" on a log axis.
fn axis_name(label: &str, log: bool) -> String {
    format!("{label}{}", if log { " (log)" } else { "" })
}

/// Text in the embedded font at `px`, anchored at its top-left corner.
fn text(px: f64, colour: RGBColor) -> TextStyle<'static> {
    TextStyle {
        font: FontDesc::new(FontFamily::SansSerif, px, FontStyle::Normal),
        color: colour.to_backend_color(),
        pos: Pos::new(HPos::Left, VPos::Top),
    }
}

/// Hands the embedded font to plotters (once) as its sans-serif family.
fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let ok = plotters::style::register_font("sans-serif", FontStyle::Normal, DEJAVU_SANS);
        assert!(ok.is_ok(), "the embedded font parses");
    });
}

/// What stands before a legend's label.
enum Swatch {
    /// A line with a square marker (a series).
    Line(RGBColor),
    /// A dashed line with a ring (the marked points).
    Ring,
    /// A filled square (a bar's part, a map's cell).
    Block(RGBColor),
}

/// `label` cut with an ellipsis to fit `width` pixels at the legend's size.
fn fit(label: &str, width: u32) -> String {
    let px = LABEL_PX as f32;
    if font::text_width(label, px) <= width {
        return label.to_string();
    }
    let mut s: String = label.into();
    while !s.is_empty() && font::text_width(&format!("{s}…"), px) > width {
        s.pop();
    }
    format!("{s}…")
}

type Drawn<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// The legend: one row per entry, from the top of `area`.
fn legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    rows: &[(String, Swatch)],
) -> Drawn<DB> {
    let (x, top) = (14, 14);
    let (w, _) = area.dim_in_pixel();
    for (k, (label, swatch)) in rows.iter().enumerate() {
        let y = top + 21 * k as i32;
        let mid = y + (LABEL_PX * 0.45) as i32;
        match swatch {
            Swatch::Line(c) => {
                area.draw(&PathElement::new(
                    vec![(x, mid), (x + 24, mid)],
                    c.stroke_width(2),
                ))?;
                area.draw(&Rectangle::new(
                    [(x + 9, mid - 3), (x + 15, mid + 3)],
                    c.filled(),
                ))?;
            }
            Swatch::Ring => {
                area.draw(&DashedPathElement::new(
                    vec![(x, mid), (x + 24, mid)],
                    4,
                    3,
                    INK.stroke_width(1),
                ))?;
                area.draw(&Circle::new((x + 12, mid), 6, INK.stroke_width(1)))?;
            }
            Swatch::Block(c) => {
                area.draw(&Rectangle::new(
                    [(x + 5, mid - 6), (x + 19, mid + 6)],
                    c.filled(),
                ))?;
            }
        }
        let room = w.saturating_sub(x as u32 + 32 + 6);
        area.draw(&Text::new(
            fit(label, room),
            (x + 32, y),
            text(LABEL_PX, INK),
        ))?;
    }
    Ok(())
}

/// A thin frame around a chart's plotting area (the mesh draws only the left and bottom axes).
fn frame<DB: DrawingBackend, CT: CoordTranslate>(
    root: &DrawingArea<DB, Shift>,
    plot: &DrawingArea<DB, CT>,
) -> Drawn<DB> {
    // on the axes' lines, just outside the area
    let (xs, ys) = plot.get_pixel_range();
    root.draw(&Rectangle::new(
        [(xs.start - 1, ys.start - 1), (xs.end, ys.end)],
        INK.stroke_width(1),
    ))
}

/// A series with more points than this is drawn without markers.
const DENSE: usize = 60;

/// Lines with square markers (none on a dense series); points in `marked` get a ring (e.g. the
/// Pareto front), joined by a dashed line.
pub fn lines(
    title: &str,
    subtitle: &str,
    x_axis: Axis,
    y_axis: Axis,
    series: &[Series],
    marked: &[(f64, f64)],
) -> Chart {
    let all = || series.iter().flat_map(|s| s.points.iter());
    Chart {
        title: title.into(),
        subtitle: subtitle.into(),
        body: Body::Lines {
            x: Scale::new(all().map(|p| p.0), x_axis.log),
            y: Scale::new(all().map(|p| p.1), y_axis.log),
            x_name: axis_name(x_axis.label, x_axis.log),
            y_name: axis_name(y_axis.label, y_axis.log),
            series: series
                .iter()
                .map(|s| Series {
                    label: s.label.clone(),
                    points: s.points.clone(),
                })
                .collect(),
            marked: marked.to_vec(),
        },
    }
}

/// Stacked bars: one bar per (label, parts); parts keep their colour by name across bars.
pub fn stacked_bars(
    title: &str,
    subtitle: &str,
    y_label: &str,
    bars: &[(String, Vec<(String, f64)>)],
) -> Chart {
    let mut parts: Vec<String> = Vec::new();
    for (_, p) in bars {
        for (n, _) in p {
            if !parts.contains(n) {
                parts.push(n.clone());
            }
        }
    }
    let total = |p: &[(String, f64)]| p.iter().map(|q| q.1.max(0.0)).sum::<f64>();
    let top = bars.iter().map(|(_, p)| total(p)).fold(0.0, f64::max);
    let mut y = Scale::new([0.0, top].into_iter(), false);
    // bars stand on zero
    y.lo = 0.0;
    Chart {
        title: title.into(),
        subtitle: subtitle.into(),
        body: Body::Bars {
            y,
            y_name: y_label.into(),
            bars: bars.to_vec(),
            parts,
        },
    }
}

/// A map of stable (green) and unstable (red) runs over two parameters, by index; `cells` are
/// (column, row, stable).
pub fn stability_map(
    title: &str,
    subtitle: &str,
    x_label: &str,
    x_values: &[String],
    y_label: &str,
    y_values: &[String],
    cells: &[(usize, usize, bool)],
) -> Chart {
    Chart {
        title: title.into(),
        subtitle: subtitle.into(),
        body: Body::Map {
            x_name: x_label.into(),
            x_values: x_values.to_vec(),
            y_name: y_label.into(),
            y_values: y_values.to_vec(),
            cells: cells.to_vec(),
        },
    }
}

/// Categories 0..n on an axis, each labelled at its middle.
fn categories(n: usize) -> Coord {
    Coord {
        range: 0.0..n.max(1) as f64,
        ticks: (0..n).map(|k| k as f64 + 0.5).collect(),
        light: Vec::new(),
    }
}

/// The label of the category at plotted value `v`.
fn category(labels: &[String], v: f64) -> String {
    labels.get(v.max(0.0) as usize).cloned().unwrap_or_default()
}

impl Chart {
    /// The chart as an 800 x 500 picture.
    pub fn png(&self) -> Result<RgbaImage, String> {
        let mut rgb = vec![255u8; (W * H * 3) as usize];
        {
            let backend = BitMapBackend::with_buffer(&mut rgb, (W, H));
            let root = Bitmap(backend).into_drawing_area();
            self.draw(&root).map_err(|e| e.to_string())?;
            root.present().map_err(|e| e.to_string())?;
        }
        let img = image::RgbImage::from_raw(W, H, rgb).expect("W x H x 3 bytes");
        Ok(image::DynamicImage::ImageRgb8(img).into_rgba8())
    }

    /// The chart as an SVG document of 800 x 500 pixels.
    pub fn svg(&self) -> Result<String, String> {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (W, H)).into_drawing_area();
            self.draw(&root).map_err(|e| e.to_string())?;
            root.present().map_err(|e| e.to_string())?;
        }
        Ok(svg)
    }

    /// Writes the picture to `png` and the SVG beside it (the same name, .svg), each
    /// atomically; returns both paths.
    pub fn write(&self, png: &Path) -> Result<Vec<PathBuf>, OutputError> {
        let failed = |path: &Path, e: String| OutputError::Saved {
            path: path.to_path_buf(),
            reason: format!("cannot draw the chart: {e}"),
        };
        let img = self.png().map_err(|e| failed(png, e))?;
        crate::render::write_png(png, &img)?;
        let svg_path = png.with_extension("svg");
        let svg = self.svg().map_err(|e| failed(&svg_path, e))?;
        crate::output::write_atomic(&svg_path, svg.as_bytes())?;
        Ok(vec![png.to_path_buf(), svg_path])
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<DB> {
        register_font();
        root.fill(&WHITE)?;
        root.draw(&Text::new(
            self.title.as_str(),
            (10, 8),
            text(TITLE_PX, INK),
        ))?;
        root.draw(&Text::new(
            format!("{}, smelt {}", self.subtitle, env!("SMELT_COMMIT")),
            (10, 30),
            text(LABEL_PX, GREY),
        ))?;
        let (_, body) = root.split_vertically(HEAD);
        let (plot, side) = body.split_horizontally(W - LEGEND);
        let mut builder = ChartBuilder::on(&plot);
        builder
            .margin_top(6)
            .margin_left(6)
            .margin_right(14)
            .x_label_area_size(48)
            .y_label_area_size(72);
        match &self.body {
            Body::Lines {
                x,
                y,
                x_name,
                y_name,
                series,
                marked,
            } => {
                let mut chart = builder.build_cartesian_2d(x.coord(), y.coord())?;
                let (fx, fy) = (
                    |v: &f64| tick_label(x.value(*v)),
                    |v: &f64| tick_label(y.value(*v)),
                );
                mesh(&mut chart, x_name, y_name, &fx, &fy, true, true)?;
                frame(root, chart.plotting_area())?;
                let on = |p: &(f64, f64)| x.takes(p.0) && y.takes(p.1);
                let plotted = |pts: &[(f64, f64)]| -> Vec<(f64, f64)> {
                    pts.iter()
                        .filter(|p| on(p))
                        .map(|p| (x.at(p.0), y.at(p.1)))
                        .collect()
                };
                let mut rows = Vec::new();
                for (k, s) in series.iter().enumerate() {
                    let c = PALETTE[k % PALETTE.len()];
                    let pts = plotted(&s.points);
                    chart.draw_series(std::iter::once(PathElement::new(
                        pts.clone(),
                        c.stroke_width(2),
                    )))?;
                    // a dense series (a value per step) is a line only
                    if pts.len() <= DENSE {
                        chart.draw_series(pts.iter().map(|p| {
                            EmptyElement::at(*p) + Rectangle::new([(-3, -3), (3, 3)], c.filled())
                        }))?;
                    }
                    rows.push((s.label.clone(), Swatch::Line(c)));
                }
                let front = plotted(marked);
                if !front.is_empty() {
                    chart.draw_series(std::iter::once(DashedPathElement::new(
                        front.clone(),
                        4,
                        3,
                        INK.stroke_width(1),
                    )))?;
                    chart.draw_series(
                        front
                            .iter()
                            .map(|p| Circle::new(*p, 7, INK.stroke_width(1))),
                    )?;
                    rows.push(("Pareto front (ringed)".into(), Swatch::Ring));
                }
                legend(&side, &rows)
            }
            Body::Bars {
                y,
                y_name,
                bars,
                parts,
            } => {
                let mut chart = builder.build_cartesian_2d(categories(bars.len()), y.coord())?;
                let labels: Vec<String> = bars.iter().map(|b| b.0.clone()).collect();
                let (fx, fy) = (|v: &f64| category(&labels, *v), |v: &f64| tick_label(*v));
                mesh(&mut chart, "", y_name, &fx, &fy, false, true)?;
                frame(root, chart.plotting_area())?;
                let colour = |name: &str| {
                    PALETTE[parts.iter().position(|n| n == name).unwrap_or(0) % PALETTE.len()]
                };
                for (k, (_, stack)) in bars.iter().enumerate() {
                    let mut acc = 0.0;
                    for (name, v) in stack {
                        let top = acc + v.max(0.0);
                        let (a, b) = ((k as f64 + 0.2, acc), (k as f64 + 0.8, top));
                        chart.draw_series(std::iter::once(Rectangle::new(
                            [a, b],
                            colour(name).filled(),
                        )))?;
                        acc = top;
                    }
                }
                let rows: Vec<(String, Swatch)> = parts
                    .iter()
                    .map(|n| (n.clone(), Swatch::Block(colour(n))))
                    .collect();
                legend(&side, &rows)
            }
            Body::Map {
                x_name,
                x_values,
                y_name,
                y_values,
                cells,
            } => {
                let mut chart = builder
                    .build_cartesian_2d(categories(x_values.len()), categories(y_values.len()))?;
                let (fx, fy) = (
                    |v: &f64| category(x_values, *v),
                    |v: &f64| category(y_values, *v),
                );
                mesh(&mut chart, x_name, y_name, &fx, &fy, false, false)?;
                // cells 2 px inside their share of the plot
                for &(i, j, stable) in cells {
                    let a = chart.backend_coord(&(i as f64, j as f64 + 1.0));
                    let b = chart.backend_coord(&(i as f64 + 1.0, j as f64));
                    let c = if stable { STABLE } else { UNSTABLE };
                    root.draw(&Rectangle::new(
                        [(a.0 + 2, a.1 + 2), (b.0 - 2, b.1 - 2)],
                        c.filled(),
                    ))?;
                }
                legend(
                    &side,
                    &[
                        ("stable".into(), Swatch::Block(STABLE)),
                        ("unstable".into(), Swatch::Block(UNSTABLE)),
                    ],
                )
            }
        }
    }
}

/// The axes: tick labels by `fx` and `fy`, the axes' names, grid lines where asked.
fn mesh<DB: DrawingBackend>(
    chart: &mut ChartContext<DB, Cartesian2d<Coord, Coord>>,
    x_name: &str,
    y_name: &str,
    fx: &dyn Fn(&f64) -> String,
    fy: &dyn Fn(&f64) -> String,
    x_grid: bool,
    y_grid: bool,
) -> Drawn<DB> {
    let mut m = chart.configure_mesh();
    m.bold_line_style(GRID)
        .light_line_style(FAINT)
        .axis_style(INK)
        .label_style(text(LABEL_PX, INK))
        .axis_desc_style(text(NAME_PX, INK))
        .x_label_formatter(fx)
        .y_label_formatter(fy);
    if !x_name.is_empty() {
        m.x_desc(x_name);
    }
    m.y_desc(y_name);
    if !x_grid {
        m.disable_x_mesh();
    }
    if !y_grid {
        m.disable_y_mesh();
    }
    m.draw()
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Rgba;

    fn near(p: &Rgba<u8>, c: RGBColor) -> bool {
        let d = |a: u8, b: u8| (a as i32 - b as i32).abs() <= 8;
        d(p.0[0], c.0) && d(p.0[1], c.1) && d(p.0[2], c.2)
    }

    fn count(img: &RgbaImage, c: RGBColor) -> usize {
        img.pixels().filter(|p| near(p, c)).count()
    }

    #[test]
    fn lines_draw_each_series_in_its_colour_and_ring_the_front() {
        let s = [
            Series {
                label: "a".into(),
                points: vec![(1.0, 1.0), (10.0, 0.1)],
            },
            Series {
                label: "b".into(),
                points: vec![(2.0, 0.5), (20.0, 0.05)],
            },
        ];
        let chart = lines(
            "t",
            "",
            Axis {
                label: "x",
                log: true,
            },
            Axis {
                label: "y",
                log: true,
            },
            &s,
            &[(1.0, 1.0)],
        );
        let img = chart.png().unwrap();
        assert_eq!(img.dimensions(), (W, H));
        assert!(count(&img, PALETTE[0]) > 100 && count(&img, PALETTE[1]) > 100);
        // the lines lie inside the plot: left of the legend, below the title
        for (x, y, p) in img.enumerate_pixels() {
            if near(p, PALETTE[0]) && !(x < W - LEGEND + 20 && y > HEAD) {
                // the legend's swatch
                assert!(x > W - LEGEND && y < HEAD + 40, "({x}, {y})");
            }
        }
        let svg = chart.svg().unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("Pareto front") && svg.contains("x (log)"));
        // a log scale from 1.3 to 70 runs from 1 to 100, ticks at 1, 2, 5 per decade, minor
        // lines at the other multiples
        let x = Scale::new([1.3, 70.0].into_iter(), true);
        assert_eq!((x.lo, x.hi), (1.0, 100.0));
        assert_eq!(x.range(), 0.0..2.0);
        assert!((x.at(10.0) - 1.0).abs() < 1e-12 && (x.value(1.0) - 10.0).abs() < 1e-12);
        assert_eq!(x.ticks().len(), 7);
        assert_eq!(x.minor().len(), 12);
        assert_eq!((round_125(0.34, false), round_125(0.34, true)), (0.2, 0.5));
        assert_eq!(
            (tick_label(0.2), tick_label(1000.0), tick_label(2e-5)),
            ("0.2".into(), "1000".into(), "2e-5".into())
        );
        assert_eq!(tick_label(x.value(x.at(0.2))), "0.2");
    }

    #[test]
    fn stacked_bars_are_as_tall_as_their_sum() {
        let bars = vec![
            (
                "A".to_string(),
                vec![("p".to_string(), 2.0), ("q".to_string(), 2.0)],
            ),
            ("B".to_string(), vec![("p".to_string(), 1.0)]),
        ];
        let img = stacked_bars("t", "", "ms", &bars).png().unwrap();
        // bar A has twice bar B's height in colour p plus as much again in q (the legend's
        // two swatches alike)
        let (p, q) = (count(&img, PALETTE[0]), count(&img, PALETTE[1]));
        assert!(p > 1000 && q > 1000);
        assert!((q as f64 / p as f64 - 2.0 / 3.0).abs() < 0.15, "{p} {q}");
    }

    #[test]
    fn a_stability_map_has_a_cell_per_run_in_its_colour() {
        let labels = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let chart = stability_map(
            "heat: explicit",
            "adapter",
            "x",
            &labels(&["1", "2"]),
            "dt",
            &labels(&["a", "b", "c"]),
            &[(0, 0, true), (1, 0, true), (0, 1, true), (1, 2, false)],
        );
        let img = chart.png().unwrap();
        // three stable cells and one unstable one of the same size, the legend's squares aside
        let (g, r) = (count(&img, STABLE), count(&img, UNSTABLE));
        assert!(r > 5000, "{r}");
        assert!((g as f64 / r as f64 - 3.0).abs() < 0.2, "{g} {r}");
        // and text: dark anti-aliased pixels in the title band and under the plot
        let dark = |ys: Range<u32>| {
            img.enumerate_pixels()
                .filter(|(_, y, p)| ys.contains(y) && p.0[0] < 100)
                .count()
        };
        assert!(dark(0..HEAD) > 20 && dark(H - 48..H) > 20);
    }
}
