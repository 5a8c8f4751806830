//! The one font of every text the program draws: DejaVu Sans, a TrueType font embedded in the
//! binary (src/render/fonts/, licence in LICENSE-DejaVu.txt beside it), so no system fonts are read.
//! The pictures' overlay rasterises it here with `ab_glyph`; the benchmark charts hand the same
//! bytes to plotters (bench/chart.rs).

use ab_glyph::{point, Font, FontRef, Glyph, ScaleFont};
use image::{Rgba, RgbaImage};
use std::sync::OnceLock;

/// The font file, DejaVu Sans 2.37.
pub const DEJAVU_SANS: &[u8] = include_bytes!("fonts/DejaVuSans.ttf");

fn font() -> &'static FontRef<'static> {
    static FONT: OnceLock<FontRef<'static>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(DEJAVU_SANS).expect("the embedded font parses"))
}

/// The glyphs of `text` at `px` pixels from ascent to descent, laid out on one line whose box
/// has its top-left corner at (0, 0), and the line's advance width.
fn layout(text: &str, px: f32) -> (Vec<Glyph>, f32) {
    let font = font().as_scaled(px);
    let mut caret = 0.0f32;
    let mut prev = None;
    let mut glyphs = Vec::with_capacity(text.len());
    for ch in text.chars() {
        let id = font.glyph_id(ch);
        if let Some(p) = prev {
            caret += font.kern(p, id);
        }
        glyphs.push(id.with_scale_and_position(px, point(caret, font.ascent())));
        caret += font.h_advance(id);
        prev = Some(id);
    }
    (glyphs, caret)
}

/// Width in pixels of `text` at `px` pixels from ascent to descent.
pub fn text_width(text: &str, px: f32) -> u32 {
    layout(text, px).1.ceil() as u32
}

/// The coverage (0..1) of each pixel that `text` at `px` pixels from ascent to descent touches,
/// glyphs placed to the subpixel, as (x, y) from the top-left corner of the line's box.
pub fn coverage(text: &str, px: f32, mut pixel: impl FnMut(i64, i64, f32)) {
    for glyph in layout(text, px).0 {
        let Some(outline) = font().outline_glyph(glyph) else {
            continue; // a space
        };
        let b = outline.px_bounds();
        outline.draw(|gx, gy, c| {
            pixel(
                b.min.x as i64 + gx as i64,
                b.min.y as i64 + gy as i64,
                c.clamp(0.0, 1.0),
            )
        });
    }
}

/// Draws `text` at `px` pixels from ascent to descent, the top-left corner of its line box at
/// (x, y), blending each pixel's glyph coverage over the picture; pixels outside are skipped.
pub fn draw(img: &mut RgbaImage, x: i64, y: i64, text: &str, px: f32, colour: Rgba<u8>) {
    let alpha = colour.0[3] as f32 / 255.0;
    coverage(text, px, |dx, dy, c| {
        let (px_x, px_y) = (x + dx, y + dy);
        if px_x < 0 || px_y < 0 || px_x >= img.width() as i64 || px_y >= img.height() as i64 {
            return;
        }
        let a = c * alpha;
        let dst = img.get_pixel_mut(px_x as u32, px_y as u32);
        for k in 0..3 {
            let mixed = dst.0[k] as f32 * (1.0 - a) + colour.0[k] as f32 * a;
            dst.0[k] = mixed.round() as u8;
        }
        dst.0[3] = dst.0[3].max((a * 255.0).round() as u8);
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_rasterises_to_ink_inside_its_box() {
        let white = Rgba([255, 255, 255, 255]);
        let mut img = RgbaImage::from_pixel(200, 40, white);
        let px = 20.0;
        let w = text_width("t = 0.25 s", px);
        // about half an em per character: wider than 3 px, narrower than the picture
        assert!((60..150).contains(&w), "{w}");
        draw(&mut img, 10, 5, "t = 0.25 s", px, Rgba([0, 0, 0, 255]));
        let inked: Vec<(u32, u32)> = img
            .enumerate_pixels()
            .filter(|(_, _, p)| p.0[0] < 128)
            .map(|(x, y, _)| (x, y))
            .collect();
        assert!(inked.len() > 100, "{} dark pixels", inked.len());
        // all within the line box (10, 5) .. (10 + w, 5 + px), give or take a pixel of overhang
        for &(x, y) in &inked {
            assert!(
                (9..=11 + w).contains(&x) && (4..=6 + px as u32).contains(&y),
                "({x}, {y})"
            );
        }
        // spaces take room and draw nothing
        let mut blank = RgbaImage::from_pixel(50, 30, white);
        draw(&mut blank, 0, 0, "   ", px, Rgba([0, 0, 0, 255]));
        assert!(blank.pixels().all(|p| *p == white));
        assert!(text_width("   ", px) > 0);
    }
}
