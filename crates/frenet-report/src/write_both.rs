//! Writing one figure as `<stem>.png` and `<stem>.svg`: the same drawing on both backends.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::PlotError;
use crate::font::ensure_registered;
use crate::svg_writer::SvgWriter;
use crate::text_cache::CachedText;

/// Draws a figure on a bitmap area.
pub type DrawPng<'a> = &'a dyn Fn(&DrawingArea<CachedText, Shift>) -> Result<(), String>;
/// Draws a figure on an SVG area.
pub type DrawSvg<'a> = &'a dyn Fn(&DrawingArea<SvgWriter, Shift>) -> Result<(), String>;

thread_local! {
    /// The pixels of the figure being drawn, kept for the next one on the same thread: a
    /// fresh 3 MB buffer per figure cost ~800 page faults each (issue 17).
    static PIXELS: std::cell::RefCell<Vec<u8>> = const { std::cell::RefCell::new(Vec::new()) };
    /// The SVG document being written, kept likewise.
    static SVG: std::cell::RefCell<String> = const { std::cell::RefCell::new(String::new()) };
}

/// Draws with `draw` into `dir/<stem>.png` and with `draw_svg` into `dir/<stem>.svg`.
pub fn write_both(
    dir: &Path,
    stem: &str,
    size: (u32, u32),
    draw: DrawPng<'_>,
    draw_svg: DrawSvg<'_>,
) -> Result<(), PlotError> {
    ensure_registered();
    let png = dir.join(format!("{stem}.png"));
    let svg = dir.join(format!("{stem}.svg"));
    let err = |file: &Path, e: String| PlotError {
        file: file.display().to_string(),
        message: e,
    };
    PIXELS.with_borrow_mut(|rgb| -> Result<(), PlotError> {
        // Not cleared: every drawing starts by filling the whole area (white).
        rgb.resize(size.0 as usize * size.1 as usize * 3, 255);
        {
            let root = CachedText(BitMapBackend::with_buffer(rgb, size)).into_drawing_area();
            draw(&root).map_err(|e| err(&png, e))?;
            root.present().map_err(|e| err(&png, e.to_string()))?;
        }
        encode_png(&png, size, rgb).map_err(|e| err(&png, e))
    })?;
    SVG.with_borrow_mut(|text| {
        let root = SvgWriter::new(text, size, Some(&svg)).into_drawing_area();
        draw_svg(&root).map_err(|e| err(&svg, e))?;
        root.present().map_err(|e| err(&svg, e.to_string()))
    })
}

/// Writes RGB pixels as a PNG: the `Sub` filter on every row and fast deflate. On a figure
/// (e_q_dot_large) png's adaptive choice per row took 2.5 ms for 301 kB, `Sub` 1.2 ms for
/// 382 kB, `Up` and no filter 2-3 ms for 2 MB (best of 15, issue 17).
fn encode_png(path: &Path, (w, h): (u32, u32), rgb: &[u8]) -> Result<(), String> {
    let file = std::fs::File::create(path).map_err(|e| e.to_string())?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), w, h);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Fast);
    encoder.set_filter(png::FilterType::Sub);
    encoder.set_adaptive_filter(png::AdaptiveFilterType::NonAdaptive);
    let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
    writer.write_image_data(rgb).map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())
}
