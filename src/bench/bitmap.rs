//! The charts' PNG backend: plotters' bitmap backend, but with text laid out and rasterised by
//! render/font.rs, as the pictures' overlay is. plotters 0.3.7 draws its ab_glyph text glyph by
//! glyph at whole pixels truncated towards zero, so a full stop or a comma sits a pixel above
//! the digits and letters drift apart at chart sizes (13 px); here glyphs keep their subpixel
//! places on a common baseline. Lines, shapes and everything else go to BitMapBackend as they
//! are, but for lines wider than a pixel: plotters outlines them as polygons whose width
//! follows the slope (a 2 px line comes out 2 to 4 px), so here they are drawn with a square
//! brush as wide as the line.

use crate::render::font;
use plotters::prelude::{BitMapBackend, DrawingBackend};
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind,
};

pub struct Bitmap<'a>(pub BitMapBackend<'a>);

/// A one pixel line of a colour.
struct Thin(BackendColor);

impl BackendStyle for Thin {
    fn color(&self) -> BackendColor {
        self.0
    }
}

type Drawn<E> = Result<(), DrawingErrorKind<E>>;

impl DrawingBackend for Bitmap<'_> {
    type ErrorType = <BitMapBackend<'static> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.0.get_size()
    }

    fn ensure_prepared(&mut self) -> Drawn<Self::ErrorType> {
        self.0.ensure_prepared()
    }

    fn present(&mut self) -> Drawn<Self::ErrorType> {
        self.0.present()
    }

    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Drawn<Self::ErrorType> {
        self.0.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Drawn<Self::ErrorType> {
        self.0.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Drawn<Self::ErrorType> {
        self.0.draw_rect(upper_left, bottom_right, style, fill)
    }

    /// A line `style.stroke_width()` pixels wide: one pixel lines over a square of offsets.
    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Drawn<Self::ErrorType> {
        let points: Vec<BackendCoord> = path.into_iter().collect();
        let w = style.stroke_width().max(1) as i32;
        let thin = Thin(style.color());
        for pair in points.windows(2) {
            for oy in 0..w {
                for ox in 0..w {
                    let o = |p: BackendCoord| (p.0 + ox - w / 2, p.1 + oy - w / 2);
                    self.0.draw_line(o(pair[0]), o(pair[1]), &thin)?;
                }
            }
        }
        Ok(())
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Drawn<Self::ErrorType> {
        self.0.blit_bitmap(pos, size, src)
    }

    /// A line of text whose box (advance width x ascent to descent) is anchored at `pos` as
    /// the style says, turned about `pos` by the style's rotation.
    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Drawn<Self::ErrorType> {
        let colour = style.color();
        if colour.alpha == 0.0 {
            return Ok(());
        }
        let px = style.size() as f32;
        let (w, h) = (font::text_width(text, px) as i32, px.round() as i32);
        let dx = match style.anchor().h_pos {
            HPos::Left => 0,
            HPos::Center => -w / 2,
            HPos::Right => -w,
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => 0,
            VPos::Center => -h / 2,
            VPos::Bottom => -h,
        };
        let turn = style.transform();
        let (width, height) = self.get_size();
        let mut result = Ok(());
        font::coverage(text, px, |x, y, c| {
            let (x, y) = turn.transform(x as i32 + dx, y as i32 + dy);
            let (x, y) = (pos.0 + x, pos.1 + y);
            if result.is_ok() && x >= 0 && y >= 0 && x < width as i32 && y < height as i32 {
                let ink = BackendColor {
                    alpha: colour.alpha * c as f64,
                    rgb: colour.rgb,
                };
                result = self.0.draw_pixel((x, y), ink);
            }
        });
        result
    }

    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        let px = style.size() as f32;
        Ok((font::text_width(text, px), px.round() as u32))
    }
}
