//! The path in 3D: desired against performed (the paper's Fig. 6).

use std::path::Path;

use plotters::coord::CoordTranslate;
use plotters::coord::cartesian::Cartesian3d;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use crate::PlotError;
use crate::figure::{LineStyle, PALETTE, finite_range, legend_segments};
use crate::figure_files::{FigureFormats, write_figure_files};
use crate::font::FAMILY;
use crate::ticks::tick_label;

/// One 3D polyline.
#[derive(Clone, Debug)]
pub struct Path3dSeries {
    pub label: String,
    pub points: Vec<[f64; 3]>,
    pub style: LineStyle,
    pub color: usize,
}

/// A 3D figure of polylines with equal-scale axes, optionally with a second view beside it
/// (e.g. the start zoomed, where desired and performed paths separate).
#[derive(Clone, Debug)]
pub struct Path3d {
    pub title: String,
    pub series: Vec<Path3dSeries>,
    /// A second view drawn to the right, with its own equal-scale box.
    pub inset: Option<Box<Path3d>>,
}

/// The main view's width in pixels; a second view adds [`INSET_WIDTH`].
const MAIN_WIDTH: u32 = 900;
const INSET_WIDTH: u32 = 560;

impl Path3d {
    /// The figure's size in pixels.
    pub fn size(&self) -> (u32, u32) {
        let inset = if self.inset.is_some() { INSET_WIDTH } else { 0 };
        (MAIN_WIDTH + inset, 800)
    }

    /// Writes `<stem>.svg` and/or `<stem>.png` into `dir`.
    pub fn write(&self, dir: &Path, stem: &str, formats: FigureFormats) -> Result<(), PlotError> {
        let size = self.size();
        write_figure_files(dir, stem, size, formats, &|a| self.draw(a), &|a| {
            self.draw(a)
        })
    }

    /// Draws the figure on any plotters backend (both files are this drawing).
    pub fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), String> {
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        match &self.inset {
            None => self.draw_view(root, 22),
            Some(inset) => {
                let (main, side) = root.split_horizontally(MAIN_WIDTH);
                self.draw_view(&main, 22)?;
                // A thin rule between the views.
                side.draw(&PathElement::new(
                    [(0, 40), (0, 760)],
                    RGBColor(180, 180, 180),
                ))
                .map_err(|e| e.to_string())?;
                inset.draw_view(&side, 17)
            }
        }
    }

    /// One view: its own equal-scale box around its points.
    fn draw_view<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, plotters::coord::Shift>,
        title_size: u32,
    ) -> Result<(), String> {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in self.series.iter().flat_map(|s| &s.points) {
            for k in 0..3 {
                if p[k].is_finite() {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
        }
        // Equal scale on the three axes: each spans the largest extent, centred on its data, so
        // 5 cm of z is drawn as 5 cm of x.
        let spans: Vec<(f64, f64)> = (0..3).map(|k| finite_range(lo[k], hi[k])).collect();
        let half = 0.525 * spans.iter().map(|(a, b)| b - a).fold(0.0, f64::max);
        let ranges: Vec<(f64, f64)> = spans
            .iter()
            .map(|(a, b)| (0.5 * (a + b) - half, 0.5 * (a + b) + half))
            .collect();
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, (FAMILY, title_size))
            .margin(20)
            // plotters draws its second axis vertically: pass (x, z, y) so that z is up.
            .build_cartesian_3d(
                ranges[0].0..ranges[0].1,
                ranges[2].0..ranges[2].1,
                ranges[1].0..ranges[1].1,
            )
            .map_err(|e| e.to_string())?;
        chart.with_projection(|mut p| {
            p.yaw = 0.6;
            p.pitch = 0.35;
            p.scale = 0.85;
            p.into_matrix()
        });
        // As many digits as the box needs (a zoomed view spans centimetres).
        const LABELS: usize = 5;
        let tick = |k: usize| {
            let (a, b) = ranges[k];
            move |v: &f64| tick_label(*v, a, b, LABELS)
        };
        let (tx, ty, tz) = (tick(0), tick(1), tick(2));
        chart
            .configure_axes()
            .x_labels(LABELS)
            .y_labels(LABELS)
            .z_labels(LABELS)
            // plotters' axes are (x, z, y).
            .x_formatter(&tx)
            .y_formatter(&tz)
            .z_formatter(&ty)
            .label_style((FAMILY, 12))
            .light_grid_style(RGBColor(225, 225, 225))
            .max_light_lines(4)
            .draw()
            .map_err(|e| e.to_string())?;
        for s in &self.series {
            let color = PALETTE[s.color % PALETTE.len()];
            let pts = visible_points(&s.points, |p| chart.as_coord_spec().translate(p));
            let style = ShapeStyle::from(&color).stroke_width(2);
            let anno = match s.style.dash() {
                None => chart.draw_series(LineSeries::new(pts, style)),
                Some((dash, gap)) => {
                    chart.draw_series(DashedLineSeries::new(pts, dash, gap, style))
                }
            }
            .map_err(|e| e.to_string())?;
            let dashes = legend_segments(s.style);
            anno.label(&s.label).legend(move |(x, y)| {
                let line =
                    |[a, b]: [(i32, i32); 2]| PathElement::new(vec![a, b], color.stroke_width(2));
                EmptyElement::at((x, y)) + line(dashes[0]) + line(dashes[1]) + line(dashes[2])
            });
        }
        // Axis names beside the middle of the edge plotters writes each axis' ticks on, out
        // from the box (plotters' 3D axes have no descriptions). In plotters' order (x, z, y).
        let coord = chart.as_coord_spec();
        let r = [ranges[0], ranges[2], ranges[1]];
        let (cx, cy) = coord.translate(&(
            0.5 * (r[0].0 + r[0].1),
            0.5 * (r[1].0 + r[1].1),
            0.5 * (r[2].0 + r[2].1),
        ));
        let base = root.get_base_pixel();
        for (idx, name) in [(0, "x [m]"), (1, "z [m]"), (2, "y [m]")] {
            let (a, b) = tick_edge(coord, r, idx);
            let (pa, pb) = (coord.translate(&a), coord.translate(&b));
            let (mx, my) = ((pa.0 + pb.0) as f64 / 2.0, (pa.1 + pb.1) as f64 / 2.0);
            let (dx, dy) = (mx - cx as f64, my - cy as f64);
            let len = dx.hypot(dy).max(1.0);
            // Past the tick labels (about 45 px), centred there.
            let at = (
                (mx + 55.0 * dx / len) as i32 - base.0,
                (my + 40.0 * dy / len) as i32 - base.1,
            );
            let style = TextStyle::from((FAMILY, 15)).pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Center,
            ));
            root.draw(&Text::new(name, at, style))
                .map_err(|e| e.to_string())?;
        }
        // Start (filled circle) and end (ring) of every path.
        for s in &self.series {
            let color = PALETTE[s.color % PALETTE.len()];
            let finite = |p: &&[f64; 3]| p.iter().all(|v| v.is_finite());
            if let (Some(a), Some(b)) = (
                s.points.iter().find(finite),
                s.points.iter().rev().find(finite),
            ) {
                chart
                    .draw_series([
                        Circle::new((a[0], a[2], a[1]), 5, color.filled()),
                        Circle::new((b[0], b[2], b[1]), 6, color.stroke_width(2)),
                    ])
                    .map_err(|e| e.to_string())?;
            }
        }
        chart
            .configure_series_labels()
            .label_font((FAMILY, 14))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(|e| e.to_string())?;
        Ok(())
    }
}

/// The edge of the box along which plotters 0.3.7 writes the ticks of its axis `idx`
/// (chart/context/cartesian3d/draw_impl.rs): every axis i has its panel, the face normal to it
/// on the far side; axis idx runs along an edge of another axis' panel, the one nearest in
/// depth, then highest on screen. `r` are the ranges in plotters' (x, y, z) order.
fn tick_edge(
    coord: &Cartesian3d<RangedCoordf64, RangedCoordf64, RangedCoordf64>,
    r: [(f64, f64); 3],
    idx: usize,
) -> ((f64, f64, f64), (f64, f64, f64)) {
    let depth = |p: [f64; 3]| coord.projected_depth(&p[0], &p[1], &p[2]);
    let lows = [r[0].0, r[1].0, r[2].0];
    // The panel normal to axis i: at its low end if that is at least as deep.
    let panel = |i: usize| {
        let mut c = lows;
        c[i] = r[i].1;
        if depth(lows) >= depth(c) {
            r[i].0
        } else {
            r[i].1
        }
    };
    // (depth sum, screen y sum) of the best edge so far, and its ends.
    type Edge = ((i32, i32), [f64; 3], [f64; 3]);
    let mut best: Option<Edge> = None;
    for i in (0..3).filter(|&i| i != idx) {
        let j = 3 - i - idx;
        for v in [r[j].0, r[j].1] {
            let (mut a, mut b) = ([0.0; 3], [0.0; 3]);
            a[i] = panel(i);
            b[i] = panel(i);
            a[j] = v;
            b[j] = v;
            a[idx] = r[idx].0;
            b[idx] = r[idx].1;
            let y = coord.translate(&(a[0], a[1], a[2])).1 + coord.translate(&(b[0], b[1], b[2])).1;
            let key = (depth(a) + depth(b), y);
            if best.is_none_or(|(k, _, _)| key < k) {
                best = Some((key, a, b));
            }
        }
    }
    let (_, a, b) = best.expect("two other axes");
    ((a[0], a[1], a[2]), (b[0], b[1], b[2]))
}

/// The finite points of a path in plotters' (x, z, y) order, thinned to what the image can
/// show: a point is kept when its pixel is more than one pixel (in x or y) from the last kept
/// one, and the last point always; so every dropped point lies within one pixel of a kept one,
/// inside the 2 px stroke, and no excursion of the path is lost.
pub fn visible_points(
    points: &[[f64; 3]],
    pixel: impl Fn(&(f64, f64, f64)) -> (i32, i32),
) -> Vec<(f64, f64, f64)> {
    let mut out: Vec<(f64, f64, f64)> = Vec::new();
    let mut last_px: Option<(i32, i32)> = None;
    let mut pending = None;
    for p in points.iter().filter(|p| p.iter().all(|v| v.is_finite())) {
        let q = (p[0], p[2], p[1]);
        let px = pixel(&q);
        if last_px.is_some_and(|l| (l.0 - px.0).abs() <= 1 && (l.1 - px.1).abs() <= 1) {
            pending = Some(q);
            continue;
        }
        out.push(q);
        last_px = Some(px);
        pending = None;
    }
    out.extend(pending);
    out
}
