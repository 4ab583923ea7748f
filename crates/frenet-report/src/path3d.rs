//! The path in 3D: desired against performed (the paper's Fig. 6).

use std::path::Path;

use plotters::coord::CoordTranslate;
use plotters::prelude::*;

use crate::PlotError;
use crate::figure::{LineStyle, PALETTE, finite_range, legend_segments};
use crate::font::FAMILY;

/// One 3D polyline.
#[derive(Clone, Debug)]
pub struct Path3dSeries {
    pub label: String,
    pub points: Vec<[f64; 3]>,
    pub style: LineStyle,
    pub color: usize,
}

/// A 3D figure of polylines with equal-scale axes.
#[derive(Clone, Debug)]
pub struct Path3d {
    pub title: String,
    pub series: Vec<Path3dSeries>,
}

impl Path3d {
    /// Writes `<stem>.png` and `<stem>.svg` into `dir`.
    pub fn write(&self, dir: &Path, stem: &str) -> Result<(), PlotError> {
        crate::write_both::write_both(dir, stem, (900, 800), &|a| self.draw(a), &|a| self.draw(a))
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), String> {
        root.fill(&WHITE).map_err(|e| e.to_string())?;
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
            .caption(&self.title, (FAMILY, 22))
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
        let tick = |v: &f64| {
            if v.abs() < 1e-9 {
                "0".to_string()
            } else {
                format!("{v:.2}")
            }
        };
        chart
            .configure_axes()
            .x_formatter(&tick)
            .y_formatter(&tick)
            .z_formatter(&tick)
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
        // Axis names at the far end of each axis (plotters' 3D axes have no descriptions).
        let (x0, x1, y0, y1, z0, z1) = (
            ranges[0].0,
            ranges[0].1,
            ranges[1].0,
            ranges[1].1,
            ranges[2].0,
            ranges[2].1,
        );
        let name = |t: &'static str, at: (f64, f64, f64)| Text::new(t, at, (FAMILY, 15));
        chart
            .draw_series([
                name("x [m]", (x1, z0, y0)),
                name("y [m]", (x0, z0, y1)),
                name("z [m]", (x0, z1, y0)),
            ])
            .map_err(|e| e.to_string())?;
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
