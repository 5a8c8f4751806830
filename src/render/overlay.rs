//! What is drawn on a picture after the GPU: the simulated time and a colour bar with the
//! field's name, unit and range, in the embedded TrueType font (font.rs) at a size that follows
//! the picture's height.

use super::{colormap, font};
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

/// Text size, in pixels from ascent to descent, for a picture of this height: 11.25 px at
/// 360 px, 22.5 px at 720 px, 33.75 px at 1080 px; 11 px at least.
pub fn text_px(height: u32) -> f32 {
    (height as f32 / 32.0).max(11.0)
}

/// Sets one pixel; points outside the picture are skipped.
fn put(img: &mut RgbaImage, x: i64, y: i64, c: Rgba<u8>) {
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

/// Where the colour bar sits: (x, y, width, height) of its colour ramp, with room on its right
/// for the range's numbers.
pub fn bar_rect(width: u32, height: u32) -> (u32, u32, u32, u32) {
    let px = text_px(height);
    let w = (width / 60).max(8);
    let h = height * 11 / 20;
    let room = font::text_width(&number(-8.888e-30), px) + (px * 0.8) as u32;
    let x = width.saturating_sub(w + room);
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
    let px = text_px(img.height());
    for row in 0..h {
        // the top row is the maximum, the bottom row the minimum
        let t = 1.0 - row as f32 / (h - 1) as f32;
        let c = colormap::lookup(table, t);
        let rgba = Rgba([
            colormap::to_u8(c[0]),
            colormap::to_u8(c[1]),
            colormap::to_u8(c[2]),
            255,
        ]);
        for col in 0..w {
            img.put_pixel(x + col, y + row, rgba);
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
    // the numbers level with the ramp's ends: the maximum's line box from its top, the
    // minimum's down to its bottom
    let tx = (x + w) as i64 + (px * 0.4) as i64;
    font::draw(img, tx, y as i64, &number(range[1]), px, colour);
    let bottom = (y + h) as i64 - px.round() as i64;
    font::draw(img, tx, bottom, &number(range[0]), px, colour);
    let title = format!("{name} ({unit})");
    let title_x = (x + w).saturating_sub(font::text_width(&title, px)) as i64;
    let title_y = y as i64 - (px * 1.4).round() as i64;
    font::draw(img, title_x, title_y, &title, px, colour);
}

/// The simulated time in the top-left corner.
pub fn time_label(img: &mut RgbaImage, time: f64, colour: Rgba<u8>) {
    let px = text_px(img.height());
    let margin = (px * 0.7).round() as i64;
    let label = format!("t = {time:.4} s");
    font::draw(img, margin, margin, &label, px, colour);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::ColormapName;

    /// The bright pixels of `img` inside the rectangle x0..x1, y0..y1.
    fn inked(img: &RgbaImage, x: std::ops::Range<u32>, y: std::ops::Range<u32>) -> usize {
        img.enumerate_pixels()
            .filter(|(px, py, p)| x.contains(px) && y.contains(py) && p.0[0] > 128)
            .count()
    }

    #[test]
    fn the_time_and_the_colour_bar_are_labelled_inside_the_picture() {
        let (w, h) = (640, 360);
        let mut img = RgbaImage::from_pixel(w, h, Rgba([0, 0, 0, 255]));
        let colour = ink([0.0; 3]);
        time_label(&mut img, 0.25, colour);
        // "t = 0.2500 s" in the top-left corner, within its line box
        let px = text_px(h);
        let tw = font::text_width("t = 0.2500 s", px);
        assert!(inked(&img, 0..w / 2, 0..3 * px as u32) > 50);
        assert_eq!(inked(&img, tw + 20..w, 0..h), 0);
        let table = colormap::table(ColormapName::Viridis);
        colour_bar(
            &mut img,
            &table,
            [-1.5e-4, 2500.0],
            "pressure",
            "Pa",
            colour,
        );
        let (x, y, bw, bh) = bar_rect(w, h);
        // the two numbers right of the ramp, level with its ends, and not cut at the edge
        let right = x + bw + 2..w;
        assert!(inked(&img, right.clone(), y..y + px as u32) > 30);
        assert!(inked(&img, right, y + bh - px as u32..y + bh) > 30);
        assert_eq!(inked(&img, w - 2..w, 0..h), 0);
        // the name and unit above the ramp
        assert!(
            inked(
                &img,
                x.saturating_sub(200)..x + bw,
                y - 2 * px as u32..y - 2
            ) > 30
        );
    }
}
