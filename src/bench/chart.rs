//! Charts of the benchmark as PNG, drawn on the host with the pictures' bitmap font: lines on
//! linear or log axes, stacked bars, and a stable/unstable map.

use crate::render::overlay::{self, put};
use image::{Rgba, RgbaImage};

const W: u32 = 800;
const H: u32 = 500;
// the plot area inside the picture
const LEFT: i64 = 90;
const RIGHT: i64 = 230;
const TOP: i64 = 56;
const BOTTOM: i64 = 60;
const INK: Rgba<u8> = Rgba([20, 20, 20, 255]);
const GRID: Rgba<u8> = Rgba([225, 225, 225, 255]);
/// Line colours (Okabe & Ito's colour-blind safe set, then grey and dark red).
const PALETTE: [Rgba<u8>; 9] = [
    Rgba([0, 114, 178, 255]),
    Rgba([213, 94, 0, 255]),
    Rgba([0, 158, 115, 255]),
    Rgba([204, 121, 167, 255]),
    Rgba([230, 159, 0, 255]),
    Rgba([86, 180, 233, 255]),
    Rgba([0, 0, 0, 255]),
    Rgba([150, 150, 150, 255]),
    Rgba([140, 30, 30, 255]),
];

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

struct Scale {
    lo: f64,
    hi: f64,
    log: bool,
    from: f64,
    to: f64,
}

impl Scale {
    fn new(values: impl Iterator<Item = f64>, log: bool, from: f64, to: f64) -> Scale {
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
        Scale {
            lo,
            hi,
            log,
            from,
            to,
        }
    }

    fn map(&self, v: f64) -> f64 {
        let f = if self.log {
            (v.log10() - self.lo.log10()) / (self.hi.log10() - self.lo.log10())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        };
        self.from + f * (self.to - self.from)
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

fn line(img: &mut RgbaImage, a: (f64, f64), b: (f64, f64), c: Rgba<u8>, width: i64, dashed: bool) {
    let n = ((b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil() as i64).max(1);
    for k in 0..=n {
        if dashed && (k / 6) % 2 == 1 {
            continue;
        }
        let f = k as f64 / n as f64;
        let (x, y) = (a.0 + (b.0 - a.0) * f, a.1 + (b.1 - a.1) * f);
        for dy in 0..width {
            for dx in 0..width {
                put(img, x as i64 + dx - width / 2, y as i64 + dy - width / 2, c);
            }
        }
    }
}

fn square(img: &mut RgbaImage, x: f64, y: f64, half: i64, c: Rgba<u8>) {
    for dy in -half..=half {
        for dx in -half..=half {
            put(img, x as i64 + dx, y as i64 + dy, c);
        }
    }
}

fn ring(img: &mut RgbaImage, x: f64, y: f64, r: f64, c: Rgba<u8>) {
    for k in 0..64 {
        let a = k as f64 * std::f64::consts::TAU / 64.0;
        square(img, x + r * a.cos(), y + r * a.sin(), 0, c);
    }
}

/// A white picture with the title and, under it, a second line (the adapter).
fn blank(title: &str, subtitle: &str) -> RgbaImage {
    let mut img = RgbaImage::from_pixel(W, H, Rgba([255, 255, 255, 255]));
    overlay::text(&mut img, 8, 8, title, 1, INK);
    overlay::text(&mut img, 8, 20, subtitle, 1, Rgba([110, 110, 110, 255]));
    img
}

fn axes(img: &mut RgbaImage, x: &Scale, y: &Scale, xa: &Axis, ya: &Axis) {
    let (x0, x1) = (LEFT, W as i64 - RIGHT);
    let (y0, y1) = (H as i64 - BOTTOM, TOP);
    for t in x.ticks() {
        let px = x.map(t);
        line(img, (px, y0 as f64), (px, y1 as f64), GRID, 1, false);
        let s = tick_label(t);
        let w = overlay::text_width(&s, 1) as i64;
        overlay::text(img, px as i64 - w / 2, y0 + 6, &s, 1, INK);
    }
    for t in y.ticks() {
        let py = y.map(t);
        line(img, (x0 as f64, py), (x1 as f64, py), GRID, 1, false);
        let s = tick_label(t);
        let w = overlay::text_width(&s, 1) as i64;
        overlay::text(img, x0 - w - 6, py as i64 - 4, &s, 1, INK);
    }
    let frame = [(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)];
    for k in 0..4 {
        let (a, b) = (frame[k], frame[k + 1]);
        line(
            img,
            (a.0 as f64, a.1 as f64),
            (b.0 as f64, b.1 as f64),
            INK,
            1,
            false,
        );
    }
    let xl = format!("{}{}", xa.label, if xa.log { " (log)" } else { "" });
    let w = overlay::text_width(&xl, 1) as i64;
    overlay::text(img, (x0 + x1) / 2 - w / 2, y0 + 26, &xl, 1, INK);
    let yl = format!("{}{}", ya.label, if ya.log { " (log)" } else { "" });
    overlay::text(img, 8, TOP - 14, &yl, 1, INK);
}

fn legend(img: &mut RgbaImage, rows: &[(String, Rgba<u8>)]) {
    let x = W as i64 - RIGHT + 14;
    for (k, (label, c)) in rows.iter().enumerate() {
        let y = TOP + 6 + 16 * k as i64;
        line(
            img,
            (x as f64, y as f64 + 3.0),
            (x as f64 + 16.0, y as f64 + 3.0),
            *c,
            2,
            false,
        );
        // long labels run on: wrap at 24 characters
        let text: String = label.chars().take(24).collect();
        overlay::text(img, x + 22, y, &text, 1, INK);
    }
}

/// Lines with square markers; points in `marked` get a ring (e.g. the Pareto front), joined by
/// a dashed line.
pub fn lines(
    title: &str,
    subtitle: &str,
    x_axis: Axis,
    y_axis: Axis,
    series: &[Series],
    marked: &[(f64, f64)],
) -> RgbaImage {
    let mut img = blank(title, subtitle);
    let all = || series.iter().flat_map(|s| s.points.iter());
    let x = Scale::new(
        all().map(|p| p.0),
        x_axis.log,
        LEFT as f64,
        (W as i64 - RIGHT) as f64,
    );
    let y = Scale::new(
        all().map(|p| p.1),
        y_axis.log,
        (H as i64 - BOTTOM) as f64,
        TOP as f64,
    );
    axes(&mut img, &x, &y, &x_axis, &y_axis);
    let ok = |p: &(f64, f64)| {
        p.0.is_finite() && p.1.is_finite() && (!x.log || p.0 > 0.0) && (!y.log || p.1 > 0.0)
    };
    let mut rows = Vec::new();
    for (k, s) in series.iter().enumerate() {
        let c = PALETTE[k % PALETTE.len()];
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .filter(|p| ok(p))
            .map(|p| (x.map(p.0), y.map(p.1)))
            .collect();
        for w in pts.windows(2) {
            line(&mut img, w[0], w[1], c, 2, false);
        }
        for p in &pts {
            square(&mut img, p.0, p.1, 3, c);
        }
        rows.push((s.label.clone(), c));
    }
    let front: Vec<(f64, f64)> = marked
        .iter()
        .filter(|p| ok(p))
        .map(|p| (x.map(p.0), y.map(p.1)))
        .collect();
    for w in front.windows(2) {
        line(&mut img, w[0], w[1], INK, 1, true);
    }
    for p in &front {
        ring(&mut img, p.0, p.1, 7.0, INK);
    }
    if !front.is_empty() {
        rows.push(("Pareto front (ringed)".into(), INK));
    }
    legend(&mut img, &rows);
    img
}

/// Stacked bars: one bar per (label, parts); parts keep their colour by name across bars.
pub fn stacked_bars(
    title: &str,
    subtitle: &str,
    y_label: &str,
    bars: &[(String, Vec<(String, f64)>)],
) -> RgbaImage {
    let mut img = blank(title, subtitle);
    let mut names: Vec<String> = Vec::new();
    for (_, parts) in bars {
        for (n, _) in parts {
            if !names.contains(n) {
                names.push(n.clone());
            }
        }
    }
    let total = |parts: &[(String, f64)]| parts.iter().map(|p| p.1.max(0.0)).sum::<f64>();
    let top = bars.iter().map(|(_, p)| total(p)).fold(0.0, f64::max);
    let mut y = Scale::new(
        [0.0, top].into_iter(),
        false,
        (H as i64 - BOTTOM) as f64,
        TOP as f64,
    );
    // bars stand on zero
    y.lo = 0.0;
    let x = Scale::new(
        [0.0, 1.0].into_iter(),
        false,
        LEFT as f64,
        (W as i64 - RIGHT) as f64,
    );
    axes(
        &mut img,
        &x,
        &y,
        &Axis {
            label: "",
            log: false,
        },
        &Axis {
            label: y_label,
            log: false,
        },
    );
    // cover the x tick labels: bars are labelled instead
    for yy in (H as i64 - BOTTOM + 2)..(H as i64 - BOTTOM + 20) {
        for xx in 0..W as i64 {
            put(&mut img, xx, yy, Rgba([255, 255, 255, 255]));
        }
    }
    let n = bars.len().max(1) as f64;
    let slot = (W as i64 - RIGHT - LEFT) as f64 / n;
    let colour =
        |name: &str| PALETTE[names.iter().position(|n| n == name).unwrap_or(0) % PALETTE.len()];
    for (k, (label, parts)) in bars.iter().enumerate() {
        let cx = LEFT as f64 + slot * (k as f64 + 0.5);
        let half = (slot * 0.3).max(2.0);
        let mut acc = 0.0;
        for (name, v) in parts {
            let (a, b) = (y.map(acc), y.map(acc + v.max(0.0)));
            for py in b as i64..=a as i64 {
                line(
                    &mut img,
                    (cx - half, py as f64),
                    (cx + half, py as f64),
                    colour(name),
                    1,
                    false,
                );
            }
            acc += v.max(0.0);
        }
        let w = overlay::text_width(label, 1) as i64;
        overlay::text(
            &mut img,
            cx as i64 - w / 2,
            H as i64 - BOTTOM + 6,
            label,
            1,
            INK,
        );
    }
    let rows: Vec<(String, Rgba<u8>)> = names.iter().map(|n| (n.clone(), colour(n))).collect();
    legend(&mut img, &rows);
    img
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
) -> RgbaImage {
    let mut img = blank(title, subtitle);
    let (x0, x1) = (LEFT as f64, (W as i64 - RIGHT) as f64);
    let (y0, y1) = ((H as i64 - BOTTOM) as f64, TOP as f64);
    let cw = (x1 - x0) / x_values.len().max(1) as f64;
    let ch = (y0 - y1) / y_values.len().max(1) as f64;
    let (green, red) = (Rgba([0, 158, 115, 255]), Rgba([213, 94, 0, 255]));
    for &(i, j, stable) in cells {
        let (ax, ay) = (x0 + cw * i as f64 + 2.0, y0 - ch * (j as f64 + 1.0) + 2.0);
        for py in ay as i64..(ay + ch - 4.0) as i64 {
            line(
                &mut img,
                (ax, py as f64),
                (ax + cw - 4.0, py as f64),
                if stable { green } else { red },
                1,
                false,
            );
        }
    }
    for (i, v) in x_values.iter().enumerate() {
        let w = overlay::text_width(v, 1) as f64;
        overlay::text(
            &mut img,
            (x0 + cw * (i as f64 + 0.5) - w / 2.0) as i64,
            y0 as i64 + 6,
            v,
            1,
            INK,
        );
    }
    for (j, v) in y_values.iter().enumerate() {
        let w = overlay::text_width(v, 1) as i64;
        overlay::text(
            &mut img,
            x0 as i64 - w - 6,
            (y0 - ch * (j as f64 + 0.5)) as i64 - 4,
            v,
            1,
            INK,
        );
    }
    let w = overlay::text_width(x_label, 1) as i64;
    overlay::text(
        &mut img,
        ((x0 + x1) / 2.0) as i64 - w / 2,
        y0 as i64 + 26,
        x_label,
        1,
        INK,
    );
    overlay::text(&mut img, 8, TOP - 14, y_label, 1, INK);
    legend(
        &mut img,
        &[("stable".into(), green), ("unstable".into(), red)],
    );
    img
}

#[cfg(test)]
mod tests {
    use super::*;

    fn count(img: &RgbaImage, c: Rgba<u8>) -> usize {
        img.pixels().filter(|p| **p == c).count()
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
        let img = lines(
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
        assert_eq!(img.dimensions(), (W, H));
        assert!(count(&img, PALETTE[0]) > 100 && count(&img, PALETTE[1]) > 100);
        // a log scale from 1.3 to 70 runs from 1 to 100, ticks at 1, 2, 5 per decade
        let x = Scale::new([1.3, 70.0].into_iter(), true, 0.0, 1.0);
        assert_eq!((x.lo, x.hi), (1.0, 100.0));
        assert!((x.map(10.0) - 0.5).abs() < 1e-12);
        assert_eq!(x.ticks().len(), 7);
        assert_eq!((round_125(0.34, false), round_125(0.34, true)), (0.2, 0.5));
        assert_eq!(
            (tick_label(0.2), tick_label(1000.0), tick_label(2e-5)),
            ("0.2".into(), "1000".into(), "2e-5".into())
        );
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
        let img = stacked_bars("t", "", "ms", &bars);
        // bar A has twice bar B's height in colour p plus as much again in q
        let (p, q) = (count(&img, PALETTE[0]), count(&img, PALETTE[1]));
        assert!(p > 0 && q > 0);
        assert!((q as f64 / p as f64 - 2.0 / 3.0).abs() < 0.15, "{p} {q}");
    }
}
