//! Writing one figure as `<stem>.svg` and/or `<stem>.png` ([`FigureFormats`]): the same drawing
//! on both backends.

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
    static SVG: std::cell::RefCell<Vec<u8>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Which files a figure is written as (`[output] figures`, docs/outputs.md). The SVG is the
/// default: the same figure as vector text for a tenth of the PNG's cost to draw and encode
/// (issue 17).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FigureFormats {
    pub svg: bool,
    pub png: bool,
}

impl FigureFormats {
    pub const SVG: FigureFormats = FigureFormats {
        svg: true,
        png: false,
    };
    pub const BOTH: FigureFormats = FigureFormats {
        svg: true,
        png: true,
    };

    /// From format names ("svg", "png"); None for an unknown name or an empty list.
    pub fn from_names<'a>(names: impl IntoIterator<Item = &'a str>) -> Option<FigureFormats> {
        let mut f = FigureFormats {
            svg: false,
            png: false,
        };
        for name in names {
            match name {
                "svg" => f.svg = true,
                "png" => f.png = true,
                _ => return None,
            }
        }
        (f.svg || f.png).then_some(f)
    }

    /// The file extensions written, SVG first.
    pub fn extensions(self) -> impl Iterator<Item = &'static str> {
        [(self.svg, "svg"), (self.png, "png")]
            .into_iter()
            .filter_map(|(on, ext)| on.then_some(ext))
    }
}

/// Draws with `draw` into `dir/<stem>.png` and with `draw_svg` into `dir/<stem>.svg`, those of
/// the two that `formats` asks for.
pub fn write_figure_files(
    dir: &Path,
    stem: &str,
    size: (u32, u32),
    formats: FigureFormats,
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
    if formats.png {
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
    }
    if !formats.svg {
        return Ok(());
    }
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
