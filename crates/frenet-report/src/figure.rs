//! Stacked panels of time series sharing the time axis.

use std::path::Path;
use std::sync::Arc;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use crate::PlotError;
use crate::envelope::{Column, columns_of};
use crate::figure_files::FigureFormats;
use crate::font::{FAMILY, ensure_registered};
use crate::pixel_map::{PixelMap, push_vertex};
use crate::ticks::{MAX_TICKS, tick_label};

/// How a series is drawn. The paper: experiment solid, simulation dashed, desired dotted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LineStyle {
    Solid,
    Dashed,
    LongDashed,
    Dotted,
}

impl LineStyle {
    /// (dash, gap) lengths in pixels; None for a solid line.
    pub fn dash(self) -> Option<(u32, u32)> {
        match self {
            LineStyle::Solid => None,
            LineStyle::Dashed => Some((8, 5)),
            LineStyle::LongDashed => Some((18, 6)),
            LineStyle::Dotted => Some((2, 4)),
        }
    }
}

/// The palette colours given to overlaid inputs: every colour but black (index 6, left to the
/// desired path) and yellow (index 7, too faint on white).
const OVERLAY_COLORS: [usize; 6] = [0, 1, 2, 3, 4, 5];

/// Line style and palette index of the k-th of several overlaid inputs (k from 0): the first
/// solid, the others in their own colours and dashed, long-dashed or dotted in turn, the dash
/// shifted at each pass through the colours so that the first 18 pairs are all different. For
/// two inputs this is the paper's pair: solid and dashed.
pub fn overlay_style(k: usize) -> (LineStyle, usize) {
    const DASHES: [LineStyle; 3] = [LineStyle::Dashed, LineStyle::LongDashed, LineStyle::Dotted];
    let color = OVERLAY_COLORS[k % OVERLAY_COLORS.len()];
    if k == 0 {
        (LineStyle::Solid, color)
    } else {
        let dash = DASHES[(k - 1 + k / OVERLAY_COLORS.len()) % DASHES.len()];
        (dash, color)
    }
}

/// The legend sample of a style: three segments of a 30 px line, dashed like the series
/// (relative pixel coordinates; an unused segment collapses to the line's end).
pub(crate) fn legend_segments(style: LineStyle) -> [[(i32, i32); 2]; 3] {
    const LENGTH: i32 = 30;
    let (dash, gap) = style
        .dash()
        .map_or((LENGTH, 0), |(d, g)| (d as i32, g as i32));
    std::array::from_fn(|i| {
        let start = (i as i32 * (dash + gap)).min(LENGTH);
        [(start, 0), ((start + dash).min(LENGTH), 0)]
    })
}

/// One named curve y(x).
#[derive(Clone, Debug)]
pub struct Series {
    pub label: String,
    /// Shared, not copied, by the series that draw the same column (the time of every panel).
    pub x: Arc<[f64]>,
    pub y: Arc<[f64]>,
    pub style: LineStyle,
    /// Index into the palette.
    pub color: usize,
}

/// A horizontal band ±value drawn as two thin lines (e.g. the bound 2λ/K_d).
#[derive(Clone, Debug)]
pub struct Band {
    pub label: String,
    pub lower: f64,
    pub upper: f64,
}

/// A vertical line across every panel at `x`, labelled (e.g. the time a run ended early).
#[derive(Clone, Debug)]
pub struct Marker {
    pub x: f64,
    pub label: String,
    /// Index into the palette.
    pub color: usize,
}

/// One panel of a figure.
#[derive(Clone, Debug)]
pub struct Panel {
    pub title: String,
    pub y_label: String,
    pub series: Vec<Series>,
    pub band: Option<Band>,
    /// Fixed y range; automatic when None.
    pub y_range: Option<(f64, f64)>,
}

/// A figure of stacked panels with a shared x axis.
#[derive(Clone, Debug)]
pub struct Figure {
    pub title: String,
    pub x_label: String,
    pub panels: Vec<Panel>,
    /// Restrict x to this range (for zooms); full range when None.
    pub x_range: Option<(f64, f64)>,
    /// Vertical markers drawn in every panel (those inside the x range).
    pub markers: Vec<Marker>,
}

/// The palette (colour-blind friendly, Okabe–Ito).
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
    RGBColor(240, 228, 66),
];

/// A plot area in pixels: columns `x`, rows `y` (half-open).
pub type PixelArea = (std::ops::Range<i32>, std::ops::Range<i32>);

impl Figure {
    /// The figure's size in pixels.
    pub fn size(&self) -> (u32, u32) {
        (1000, 60 + 260 * self.panels.len() as u32)
    }

    /// Writes `<stem>.svg` and/or `<stem>.png` into `dir`. Each dense series is reduced to its
    /// pixel columns once ([`Envelopes`]), for both drawings.
    pub fn write(&self, dir: &Path, stem: &str, formats: FigureFormats) -> Result<(), PlotError> {
        let envelopes = Envelopes::new(self);
        crate::figure_files::write_figure_files(
            dir,
            stem,
            self.size(),
            formats,
            &|a| self.draw(a, &envelopes, false).map(|_| ()),
            &|a| self.draw(a, &envelopes, true).map(|_| ()),
        )
    }

    /// Renders the figure as the PNG would be drawn, into RGB bytes (row-major, 3 per pixel),
    /// with the plot area of each panel: for tests of what lands where.
    pub fn render_rgb(&self) -> Result<(Vec<u8>, Vec<PixelArea>), String> {
        ensure_registered();
        let (w, h) = self.size();
        let mut buf = vec![0u8; (w * h * 3) as usize];
        let areas = {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            let areas = self.draw(&root, &Envelopes::new(self), false)?;
            root.present().map_err(|e| e.to_string())?;
            areas
        };
        Ok((buf, areas))
    }

    /// Draws the figure on any plotters backend as it is drawn into the SVG: for tests that
    /// compare backends.
    pub fn draw_svg_on<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), String> {
        self.draw(root, &Envelopes::new(self), true).map(|_| ())
    }

    /// Draws the figure; `vector` for the SVG (dense series as polygons, not per-column bars).
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        envelopes: &Envelopes,
        vector: bool,
    ) -> Result<Vec<PixelArea>, String> {
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let root = root
            .titled(&self.title, (FAMILY, 22))
            .map_err(|e| e.to_string())?;
        let areas = root.split_evenly((self.panels.len().max(1), 1));
        let mut plots = Vec::with_capacity(self.panels.len());
        // The shared x range, scanned once for all panels.
        let x_range = self.x_bounds();
        for (k, (panel, area)) in self.panels.iter().zip(areas.iter()).enumerate() {
            plots.push(
                self.draw_panel(panel, area, x_range, &envelopes.0[k], vector)
                    .map_err(|e| e.to_string())?,
            );
        }
        Ok(plots)
    }

    fn x_bounds(&self) -> (f64, f64) {
        let (lo, mut hi) = self.x_range.unwrap_or_else(|| {
            let mut lo = f64::INFINITY;
            let mut hi = f64::NEG_INFINITY;
            // The series of a run share one time column: each distinct column read once.
            let mut last: Option<&Arc<[f64]>> = None;
            for s in self.panels.iter().flat_map(|p| &p.series) {
                if last.is_some_and(|x| Arc::ptr_eq(x, &s.x)) {
                    continue;
                }
                last = Some(&s.x);
                for &x in s.x.iter() {
                    lo = lo.min(x);
                    hi = hi.max(x);
                }
            }
            finite_range(lo, hi)
        });
        // A marker at the last sample (where a run ended) is drawn a little inside the frame,
        // not on it.
        let room = 0.02 * (hi - lo);
        for m in &self.markers {
            if m.x >= lo && m.x <= hi && hi - m.x < room {
                hi = m.x + room;
            }
        }
        (lo, hi)
    }

    fn draw_panel<DB: DrawingBackend>(
        &self,
        panel: &Panel,
        area: &DrawingArea<DB, Shift>,
        (x0, x1): (f64, f64),
        envelopes: &[Envelope],
        vector: bool,
    ) -> Result<PixelArea, DrawingAreaErrorKind<DB::ErrorType>> {
        let (y0, y1) = panel.y_range.unwrap_or_else(|| {
            let mut lo = f64::INFINITY;
            let mut hi = f64::NEG_INFINITY;
            for s in &panel.series {
                for (&x, &y) in s.x.iter().zip(s.y.iter()) {
                    // Plain comparisons: y is finite here (f64::min's NaN case costs more).
                    if x >= x0 && x <= x1 && y.is_finite() {
                        lo = if y < lo { y } else { lo };
                        hi = if y > hi { y } else { hi };
                    }
                }
            }
            if let Some(b) = &panel.band {
                lo = lo.min(b.lower);
                hi = hi.max(b.upper);
            }
            let (lo, hi) = finite_range(lo, hi);
            let pad = 0.05 * (hi - lo);
            (lo - pad, hi + pad)
        });
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, (FAMILY, 16))
            .margin(8)
            // Room for half the last x tick label, centred on the right edge.
            .margin_right(24)
            .x_label_area_size(36)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&panel.y_label)
            // Three significant digits or more, so that adjacent ticks differ; 0, not "-0.0".
            .y_labels(MAX_TICKS)
            .y_label_formatter(&|v| tick_label(*v, y0, y1, MAX_TICKS))
            .label_style((FAMILY, 13))
            .axis_desc_style((FAMILY, 14))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        let plot = chart.plotting_area().get_pixel_range();
        let (width, height) = (
            (plot.0.end - plot.0.start).max(1) as usize,
            (plot.1.end - plot.1.start).max(1) as f64,
        );
        for (s, envelope) in panel.series.iter().zip(envelopes) {
            let color = PALETTE[s.color % PALETTE.len()];
            let visible = |(x, y): &(f64, f64)| *x >= x0 && *x <= x1 && y.is_finite();
            let pairs = || s.x.iter().copied().zip(s.y.iter().copied());
            let anno = if pairs().filter(visible).nth(width).is_some() {
                // Denser than the pixels: one bar per pixel column (crate::envelope), at least
                // 2 px tall, dashed styles by skipping columns; clipped to the plot.
                let dx = (x1 - x0) / width as f64;
                let min_h = 2.0 * (y1 - y0) / height;
                let (dash, gap) = s
                    .style
                    .dash()
                    .map_or((1, 0), |(d, g)| (d as usize, g as usize));
                let columns = envelope.get_or_init(|| (width, columns_of(pairs(), x0, x1, width)));
                // Both drawings have the same layout; a different one is computed afresh.
                let fresh;
                let columns = if columns.0 == width {
                    &columns.1
                } else {
                    fresh = columns_of(pairs(), x0, x1, width);
                    &fresh
                };
                // A column's bar: its index, left edge and vertical extent, or None where the
                // dash leaves a gap or the extent lies outside the plot.
                let bar = |c: &Column| {
                    if c.index % (dash + gap) >= dash {
                        return None;
                    }
                    let pad = (min_h - (c.hi - c.lo)).max(0.0) / 2.0;
                    let (lo, hi) = ((c.lo - pad).max(y0), (c.hi + pad).min(y1));
                    let xa = x0 + c.index as f64 * dx;
                    (lo <= hi).then_some((c.index, xa, lo, hi))
                };
                if vector {
                    // SVG: each run of adjacent bars as one polygon, their union (adjacent
                    // columns overlap through the join), instead of an element per column.
                    // Its vertices mapped to pixels here, as plotters would map them
                    // (pixel_map.rs), and drawn in pixel coordinates.
                    let plot_area = chart.plotting_area();
                    let map = PixelMap::new((x0, x1), (y0, y1), &plot_area.get_pixel_range());
                    let pixels = plot_area.strip_coord_spec();
                    // In one pass over the columns: a bar's pixel columns and rows, the top
                    // edge of its run pushed as it comes, without the vertices that do not
                    // change the outline (duplicates, points on a straight edge: a flat
                    // stretch of columns is two vertices, not two per column), the bottom
                    // edge kept and pushed backwards when the run ends.
                    let mut vertices: Vec<(i32, i32)> = Vec::new();
                    let mut bottom: Vec<(i32, i32, i32)> = Vec::new();
                    let mut last: Option<usize> = None;
                    let close = |vertices: &mut Vec<(i32, i32)>,
                                     bottom: &mut Vec<(i32, i32, i32)>|
                     -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
                        for &(l, r, b) in bottom.iter().rev() {
                            push_vertex(vertices, (r, b));
                            push_vertex(vertices, (l, b));
                        }
                        bottom.clear();
                        pixels.draw(&Polygon::new(std::mem::take(vertices), color.filled()))
                    };
                    for (index, xa, lo, hi) in columns.iter().filter_map(bar) {
                        if last.is_some_and(|k| index != k + 1) {
                            close(&mut vertices, &mut bottom)?;
                        }
                        last = Some(index);
                        let (l, r) = (map.column(xa), map.column(xa + dx));
                        let top = map.row(hi);
                        push_vertex(&mut vertices, (l, top));
                        push_vertex(&mut vertices, (r, top));
                        bottom.push((l, r, map.row(lo)));
                    }
                    if last.is_some() {
                        close(&mut vertices, &mut bottom)?;
                    }
                    // The series' entry for the legend.
                    chart.draw_series(std::iter::empty::<Polygon<(f64, f64)>>())?
                } else {
                    chart.draw_series(columns.iter().filter_map(bar).map(|(_, xa, lo, hi)| {
                        Rectangle::new([(xa, lo), (xa + dx, hi)], color.filled())
                    }))?
                }
            } else {
                let points: Vec<(f64, f64)> = pairs().filter(visible).collect();
                let style = ShapeStyle::from(&color).stroke_width(2);
                match s.style.dash() {
                    None => chart.draw_series(LineSeries::new(points, style))?,
                    Some((dash, gap)) => {
                        chart.draw_series(DashedLineSeries::new(points, dash, gap, style))?
                    }
                }
            };
            let dashes = legend_segments(s.style);
            anno.label(&s.label).legend(move |(x, y)| {
                let line =
                    |[a, b]: [(i32, i32); 2]| PathElement::new(vec![a, b], color.stroke_width(2));
                EmptyElement::at((x, y)) + line(dashes[0]) + line(dashes[1]) + line(dashes[2])
            });
        }
        if let Some(b) = &panel.band {
            let grey = RGBColor(120, 120, 120);
            for (i, v) in [b.lower, b.upper].into_iter().enumerate() {
                let anno = chart.draw_series(DashedLineSeries::new(
                    vec![(x0, v), (x1, v)],
                    6,
                    4,
                    grey.stroke_width(1),
                ))?;
                if i == 0 {
                    // Dashed in the legend as in the plot.
                    anno.label(&b.label).legend(move |(x, y)| {
                        let dash = |a: i32, b: i32| {
                            PathElement::new(vec![(x + a, y), (x + b, y)], grey.stroke_width(1))
                        };
                        EmptyElement::at((0, 0)) + dash(0, 6) + dash(10, 16) + dash(20, 26)
                    });
                }
            }
        }
        let shown: Vec<&Marker> = self
            .markers
            .iter()
            .filter(|m| m.x >= x0 && m.x <= x1)
            .collect();
        let (corner, labels_on_top) = placement(panel, &shown, (x0, x1), (y0, y1), (width, height));
        for (k, m) in shown.iter().enumerate() {
            draw_marker(&chart, m, (x0, x1), &plot, labels_on_top, k)?;
        }
        chart
            .configure_series_labels()
            .label_font((FAMILY, 13))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(corner)
            .draw()?;
        Ok(plot)
    }
}

/// Where the legend and the markers' labels go: the legend in a corner, the labels at the top
/// or the bottom of their lines (left of them), the combination that hides the fewest samples
/// without the two overlapping (ties: legend upper right, then upper left, lower right, lower
/// left; labels at the bottom). Sizes estimated from the labels (13 px font).
fn placement(
    panel: &Panel,
    markers: &[&Marker],
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    (width, height): (usize, f64),
) -> (SeriesLabelPosition, bool) {
    let (pw, ph) = (width as f64, height);
    // Boxes in the plot's unit square, y up: (left, bottom, right, top).
    type Box = (f64, f64, f64, f64);
    let labels = panel
        .series
        .iter()
        .map(|s| s.label.chars().count())
        .chain(panel.band.iter().map(|b| b.label.chars().count()));
    let entries = labels.clone().count() as f64;
    let (w, h) = (
        (50.0 + 7.5 * labels.max().unwrap_or(0) as f64) / pw,
        (12.0 + 18.0 * entries) / ph,
    );
    let (mx, my) = (10.0 / pw, 10.0 / ph);
    let corners: [(SeriesLabelPosition, Box); 4] = [
        (
            SeriesLabelPosition::UpperRight,
            (1.0 - mx - w, 1.0 - my - h, 1.0 - mx, 1.0 - my),
        ),
        (
            SeriesLabelPosition::UpperLeft,
            (mx, 1.0 - my - h, mx + w, 1.0 - my),
        ),
        (
            SeriesLabelPosition::LowerRight,
            (1.0 - mx - w, my, 1.0 - mx, my + h),
        ),
        (SeriesLabelPosition::LowerLeft, (mx, my, mx + w, my + h)),
    ];
    // Each marker's label box at the bottom and at the top, as draw_marker places it.
    let label_boxes = |top: bool| -> Vec<Box> {
        markers
            .iter()
            .enumerate()
            .map(|(k, m)| {
                let px = (m.x - x0) / (x1 - x0);
                let (tw, th) = (
                    (7.5 * m.label.chars().count() as f64 + 12.0) / pw,
                    24.0 / ph,
                );
                let off = k as f64 * th;
                if top {
                    (px - tw, 1.0 - off - th, px, 1.0 - off)
                } else {
                    (px - tw, off, px, off + th)
                }
            })
            .collect()
    };
    let unit = |x: f64, y: f64| ((x - x0) / (x1 - x0), (y - y0) / (y1 - y0));
    // The samples under every candidate box (the 4 legend corners, then the label boxes at
    // the bottom and at the top), counted in one pass over the samples.
    let (bottom, top_boxes) = (label_boxes(false), label_boxes(true));
    let labels: Vec<Box> = bottom.iter().chain(&top_boxes).copied().collect();
    let legends: [Box; 4] = std::array::from_fn(|c| corners[c].1);
    let inside =
        |b: &Box, (u, v): (f64, f64)| usize::from(u >= b.0 && u <= b.2 && v >= b.1 && v <= b.3);
    let mut under_legend = [0_usize; 4];
    let mut under_label = vec![0_usize; labels.len()];
    for s in &panel.series {
        for (&x, &y) in s.x.iter().zip(s.y.iter()) {
            let p = unit(x, y);
            // Four fixed boxes: unrolled, without a branch per test.
            for c in 0..4 {
                under_legend[c] += inside(&legends[c], p);
            }
            for (n, b) in under_label.iter_mut().zip(&labels) {
                *n += inside(b, p);
            }
        }
    }
    let m = markers.len();
    let under: Vec<usize> = under_legend.iter().chain(&under_label).copied().collect();
    let overlap = |a: &Box, b: &Box| a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3;
    let mut best: Option<(usize, SeriesLabelPosition, bool)> = None;
    for (c, (corner, legend)) in corners.iter().enumerate() {
        let in_legend = under[c];
        for top in [false, true] {
            let (boxes, first) = if top {
                (&top_boxes, 4 + m)
            } else {
                (&bottom, 4)
            };
            if markers.is_empty() && top {
                continue;
            }
            if boxes.iter().any(|b| overlap(b, legend)) {
                continue;
            }
            let cost = in_legend + under[first..first + m].iter().sum::<usize>();
            if best.as_ref().is_none_or(|b| cost < b.0) {
                best = Some((cost, corner.clone(), top));
            }
        }
    }
    // Every combination overlaps (a very tall legend): the legend upper right, labels below.
    best.map_or((SeriesLabelPosition::UpperRight, false), |(_, c, top)| {
        (c, top)
    })
}

/// A marker: a dashed vertical line over the plot's height, its label on a white box to the
/// line's left, at the top or the bottom ([`placement`]), the k-th one line further in.
fn draw_marker<DB: DrawingBackend>(
    chart: &ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    m: &Marker,
    (x0, x1): (f64, f64),
    plot: &PixelArea,
    on_top: bool,
    k: usize,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let color = PALETTE[m.color % PALETTE.len()];
    let area = chart.plotting_area().strip_coord_spec();
    let (w, h) = (plot.0.end - plot.0.start, plot.1.end - plot.1.start);
    let px = ((m.x - x0) / (x1 - x0) * f64::from(w - 1)).round() as i32;
    for y in (0..h).step_by(11) {
        area.draw(&PathElement::new(
            [(px, y), (px, (y + 7).min(h - 1))],
            color.stroke_width(2),
        ))?;
    }
    let style = TextStyle::from((FAMILY, 13)).color(&color);
    let (tw, th) = area.estimate_text_size(&m.label, &style)?;
    let (tw, th) = (tw as i32, th as i32);
    // Left of the line if it fits, else right of it.
    let left = if px - 6 - tw >= 2 {
        px - 6 - tw
    } else {
        px + 6
    };
    // The k-th label of a panel one line further from the edge.
    let off = k as i32 * 24;
    let top = if on_top { 6 + off } else { h - 6 - th - off };
    area.draw(&Rectangle::new(
        [(left - 3, top - 2), (left + tw + 3, top + th + 2)],
        WHITE.mix(0.85).filled(),
    ))?;
    area.draw(&Text::new(m.label.clone(), (left, top), style))?;
    Ok(())
}

/// A series' pixel columns (with the plot width they were computed for), once per figure.
type Envelope = std::cell::OnceCell<(usize, Vec<Column>)>;

/// Per panel, per series: its envelope, computed on first use.
struct Envelopes(Vec<Vec<Envelope>>);

impl Envelopes {
    fn new(f: &Figure) -> Self {
        Envelopes(
            f.panels
                .iter()
                .map(|p| p.series.iter().map(|_| Envelope::new()).collect())
                .collect(),
        )
    }
}

/// Below this magnitude (in SI units) every value of a panel is taken as rounding noise around
/// zero (1e-17 rad/s² of an identically zero q̈_ref): the axis spans ±ZERO_NOISE, on which the
/// noise stays visible. plotters finds one tick on a span of 4e-17, and misplaces them near 1e-15.
const ZERO_NOISE: f64 = 1e-12;

/// A non-empty finite range that plotters can put ticks on.
pub(crate) fn finite_range(lo: f64, hi: f64) -> (f64, f64) {
    if !lo.is_finite() || !hi.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo <= f64::EPSILON * lo.abs().max(1e-300) {
        let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return (lo - d, hi + d);
    }
    if lo.abs().max(hi.abs()) < ZERO_NOISE {
        return (-ZERO_NOISE, ZERO_NOISE);
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panel_of_rounding_noise_gets_an_axis_with_ticks() {
        // plotters puts one tick on a span of 4e-17 (the noise of an identically zero signal).
        assert_eq!(crate::ticks::ticks(-2.3e-17, 2.1e-17, 10).len(), 1);
        let (lo, hi) = finite_range(-2.3e-17, 2.1e-17);
        assert_eq!((lo, hi), (-ZERO_NOISE, ZERO_NOISE));
        assert!(crate::ticks::ticks(lo, hi, 10).len() >= 3);
        // Ordinary ranges, and tiny ones away from zero, are left alone.
        assert_eq!(finite_range(1e-10, 3e-10), (1e-10, 3e-10));
        assert_eq!(finite_range(-0.004, 0.001), (-0.004, 0.001));
        assert_eq!(finite_range(0.0, 0.0), (-1.0, 1.0));
    }

    #[test]
    fn overlay_styles_start_with_the_papers_pair_and_stay_distinct() {
        assert_eq!(overlay_style(0), (LineStyle::Solid, 0));
        assert_eq!(overlay_style(1), (LineStyle::Dashed, 1));
        let first: Vec<_> = (0..18).map(overlay_style).collect();
        for (i, a) in first.iter().enumerate() {
            // Black is the desired path's; only the first is solid.
            assert_ne!(a.1, 6);
            assert_eq!(a.0 == LineStyle::Solid, i == 0);
            for b in &first[i + 1..] {
                assert_ne!(a, b, "inputs {i} and another share a style");
            }
        }
    }

    #[test]
    fn legend_samples_are_dashed_like_their_series() {
        assert_eq!(legend_segments(LineStyle::Solid)[0], [(0, 0), (30, 0)]);
        assert_eq!(
            legend_segments(LineStyle::Dashed),
            [[(0, 0), (8, 0)], [(13, 0), (21, 0)], [(26, 0), (30, 0)]]
        );
        assert_eq!(
            legend_segments(LineStyle::LongDashed)[2],
            [(30, 0), (30, 0)]
        );
    }
}
