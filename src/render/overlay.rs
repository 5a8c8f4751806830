//! What is drawn on a picture after the GPU: the simulated time, a colour bar with the field's
//! name, unit and range, and montage labels. Text uses the embedded 8x8 public-domain bitmap
//! font of the `font8x8` crate, scaled by whole pixels; no system fonts.

use super::colormap;
use font8x8::UnicodeFonts;
use image::{Rgba, RgbaImage};

/// Text and line colour that reads on `background` (sRGB 0..1).
pub fn ink(background: [f64; 3]) -> Rgba<u8> {
    let l = 0.2126 * background[0] + 0.7152 * background[1] + 0.0722 * background[2];
    if l > 0.5 {
        Rgba([20, 20, 20, 255])
    } else {
        Rgba([235, 235, 235, 255])
    }
}

/// Font scale for a picture of this height: 8 px glyphs at 360 px, 24 px at 1080 px.
pub fn scale_for(height: u32) -> u32 {
    (height / 360).max(1)
}

/// Width in pixels of `text` at `scale`.
pub fn text_width(text: &str, scale: u32) -> u32 {
    text.chars().count() as u32 * 8 * scale
}

/// Draws `text` with its top-left corner at (x, y); characters without a glyph are skipped.
pub fn text(img: &mut RgbaImage, x: i64, y: i64, text: &str, scale: u32, colour: Rgba<u8>) {
    for (k, ch) in text.chars().enumerate() {
        let Some(glyph) = font8x8::BASIC_FONTS.get(ch) else {
            continue;
        };
        let gx = x + (k as u32 * 8 * scale) as i64;
        for (row, bits) in glyph.iter().enumerate() {
            for col in 0..8 {
                if bits & (1 << col) == 0 {
                    continue;
                }
                for sy in 0..scale as i64 {
                    for sx in 0..scale as i64 {
                        put(
                            img,
                            gx + col * scale as i64 + sx,
                            y + row as i64 * scale as i64 + sy,
                            colour,
                        );
                    }
                }
            }
        }
    }
}

/// Sets one pixel; points outside the picture are skipped.
pub fn put(img: &mut RgbaImage, x: i64, y: i64, c: Rgba<u8>) {
    if x >= 0 && y >= 0 && (x as u32) < img.width() && (y as u32) < img.height() {
        img.put_pixel(x as u32, y as u32, c);
    }
}

/// A number for a label: 4 significant digits, exponent form outside 1e-3 .. 1e5.
pub fn number(v: f32) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{v:.3e}")
    } else {
        let digits = if a == 0.0 {
            0
        } else {
            (3 - a.log10().floor() as i32).clamp(0, 6) as usize
        };
        format!("{v:.digits$}")
    }
}

/// Where the colour bar sits: (x, y, width, height) of its colour ramp.
pub fn bar_rect(width: u32, height: u32) -> (u32, u32, u32, u32) {
    let s = scale_for(height);
    let w = (width / 60).max(8);
    let h = height * 11 / 20;
    let x = width - w - 10 * 8 * s - 8 * s;
    let y = (height - h) / 2;
    (x, y, w, h)
}

/// The colour bar: the ramp bottom (min) to top (max), the range's two numbers beside it, and
/// the field's name and unit above.
pub fn colour_bar(
    img: &mut RgbaImage,
    table: &[[f32; 4]],
    range: [f32; 2],
    name: &str,
    unit: &str,
    colour: Rgba<u8>,
) {
    let (x, y, w, h) = bar_rect(img.width(), img.height());
    let s = scale_for(img.height());
    for row in 0..h {
        // the top row is the maximum, the bottom row the minimum
        let t = 1.0 - row as f32 / (h - 1) as f32;
        let c = colormap::lookup(table, t);
        let px = Rgba([
            colormap::to_u8(c[0]),
            colormap::to_u8(c[1]),
            colormap::to_u8(c[2]),
            255,
        ]);
        for col in 0..w {
            img.put_pixel(x + col, y + row, px);
        }
    }
    // frame
    for col in 0..w + 2 {
        put(img, (x + col) as i64 - 1, y as i64 - 1, colour);
        put(img, (x + col) as i64 - 1, (y + h) as i64, colour);
    }
    for row in 0..h + 2 {
        put(img, x as i64 - 1, (y + row) as i64 - 1, colour);
        put(img, (x + w) as i64, (y + row) as i64 - 1, colour);
    }
    let tx = (x + w + 4 * s) as i64;
    text(img, tx, y as i64, &number(range[1]), s, colour);
    text(
        img,
        tx,
        (y + h - 8 * s) as i64,
        &number(range[0]),
        s,
        colour,
    );
    let title = format!("{name} ({unit})");
    let title_x = (x + w).saturating_sub(text_width(&title, s)) as i64;
    text(
        img,
        title_x.max(0),
        y as i64 - 14 * s as i64,
        &title,
        s,
        colour,
    );
}

/// The simulated time in the top-left corner.
pub fn time_label(img: &mut RgbaImage, time: f64, colour: Rgba<u8>) {
    let s = scale_for(img.height());
    text(
        img,
        8 * s as i64,
        8 * s as i64,
        &format!("t = {time:.4} s"),
        s,
        colour,
    );
}
