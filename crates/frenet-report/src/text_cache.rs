//! The bitmap backend with its text rasterized once: the pixels plotters' font code produces
//! for a text (its glyph outlines filled by ab_glyph, per label, per figure) are recorded the
//! first time a text is drawn in a style and replayed at the next position, on each rayon
//! worker. Tick labels, axis names and legends repeat across panels and figures; the pixels
//! drawn are those of the uncached path, in the same order (issue 17).

use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;

use plotters::prelude::BitMapBackend;
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
    FontStyle, FontTransform,
};

/// What the pixels of a text depend on: the text, its font, size, colour, rotation, anchor.
#[derive(Clone, PartialEq, Eq, Hash)]
struct TextKey {
    text: String,
    family: String,
    style: u8,
    size: u64,
    rgb: (u8, u8, u8),
    alpha: u64,
    transform: u8,
    anchor: (u8, u8),
}

/// A text's pixels relative to its anchor position, with their coverage colours.
type Pixels = Rc<[(i32, i32, BackendColor)]>;

thread_local! {
    static TEXTS: RefCell<HashMap<TextKey, Pixels>> = RefCell::new(HashMap::new());
}

/// A [`BitMapBackend`] drawing text from the per-thread cache; everything else forwarded.
pub struct CachedText<'a>(pub BitMapBackend<'a>);

impl<'a> DrawingBackend for CachedText<'a> {
    type ErrorType = <BitMapBackend<'a> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.0.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.fill_polygon(vert, style)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.blit_bitmap(pos, size, src)
    }

    /// plotters-backend's own `draw_text`, with the font's pixels recorded once per key.
    fn draw_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &TStyle,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let transform = style.transform();
        let anchor = style.anchor();
        let key = TextKey {
            text: text.to_string(),
            family: style.family().as_str().to_string(),
            style: match style.style() {
                FontStyle::Normal => 0,
                FontStyle::Oblique => 1,
                FontStyle::Italic => 2,
                FontStyle::Bold => 3,
            },
            size: style.size().to_bits(),
            rgb: color.rgb,
            alpha: color.alpha.to_bits(),
            transform: match transform {
                FontTransform::None => 0,
                FontTransform::Rotate90 => 1,
                FontTransform::Rotate180 => 2,
                FontTransform::Rotate270 => 3,
            },
            anchor: (
                match anchor.h_pos {
                    HPos::Left => 0,
                    HPos::Right => 1,
                    HPos::Center => 2,
                },
                match anchor.v_pos {
                    VPos::Top => 0,
                    VPos::Center => 1,
                    VPos::Bottom => 2,
                },
            ),
        };
        let cached = TEXTS.with_borrow(|t| t.get(&key).cloned());
        let pixels = match cached {
            Some(p) => p,
            None => {
                let ((min_x, min_y), (max_x, max_y)) = style
                    .layout_box(text)
                    .map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?;
                let (width, height) = (max_x - min_x, max_y - min_y);
                let dx = match anchor.h_pos {
                    HPos::Left => 0,
                    HPos::Right => -width,
                    HPos::Center => -width / 2,
                };
                let dy = match anchor.v_pos {
                    VPos::Top => 0,
                    VPos::Center => -height / 2,
                    VPos::Bottom => -height,
                };
                let mut pixels = Vec::new();
                style
                    .draw(text, (0, 0), |x, y, c| {
                        // A pixel of no coverage leaves the RGB pixel as it is (plotters-bitmap
                        // returns at alpha <= 0): not kept.
                        if c.alpha > 0.0 {
                            let (x, y) = transform.transform(x + dx - min_x, y + dy - min_y);
                            pixels.push((x, y, c));
                        }
                        Ok::<(), ()>(())
                    })
                    .map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?
                    .ok();
                let pixels: Pixels = pixels.into();
                TEXTS.with_borrow_mut(|t| t.insert(key, pixels.clone()));
                pixels
            }
        };
        let (w, h) = self.get_size();
        for &(x, y, c) in pixels.iter() {
            let (x, y) = (pos.0 + x, pos.1 + y);
            if x >= 0 && x < w as i32 && y >= 0 && y < h as i32 {
                self.0.draw_pixel((x, y), c)?;
            }
        }
        Ok(())
    }
}
