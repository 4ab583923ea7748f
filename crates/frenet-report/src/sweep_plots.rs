//! Figures of many runs: a scatter of y against x (optionally joined per group, with marked
//! points such as the non-dominated runs), a heatmap of a value over a 2-D grid, and a
//! histogram. Each is written as PNG and SVG.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::PlotError;
use crate::figure::{PALETTE, finite_range};
use crate::figure_files::{FigureFormats, write_figure_files};
use crate::font::FAMILY;

/// Points of one group (e.g. one value of a second parameter).
#[derive(Clone, Debug)]
pub struct ScatterGroup {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    /// Joined by a line in x order (a parameter sweep) or not (a cloud).
    pub joined: bool,
}

/// y against x for groups of points; `marked` points are ringed and listed in the legend as
/// `marked_label` (e.g. the non-dominated runs).
#[derive(Clone, Debug)]
pub struct Scatter {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
    pub groups: Vec<ScatterGroup>,
    pub marked: Vec<(f64, f64)>,
    pub marked_label: String,
}

/// A value z over a grid of x and y categories (their labels as written), drawn as coloured
/// cells with the value written in each; `None` is an empty cell.
#[derive(Clone, Debug)]
pub struct Heatmap {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub z_label: String,
    pub x_ticks: Vec<String>,
    pub y_ticks: Vec<String>,
    /// z[iy][ix].
    pub z: Vec<Vec<Option<f64>>>,
    /// Colour by log10 z (all z > 0).
    pub log_z: bool,
}

/// The distribution of values in `bins` equal bins.
#[derive(Clone, Debug)]
pub struct Histogram {
    pub title: String,
    pub x_label: String,
    pub values: Vec<f64>,
    pub bins: usize,
}

/// A padded range of the finite values (of their log10 when `log`).
fn range_of(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values {
        let v = if log { v.log10() } else { v };
        if v.is_finite() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    let (lo, hi) = finite_range(lo, hi);
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// Tick labels of a (possibly log10) axis: three significant digits.
fn tick(v: f64, log: bool) -> String {
    let x = if log { 10f64.powf(v) } else { v };
    significant(x)
}

/// `x` with three significant digits (scientific outside 1e-3 … 1e4).
pub fn significant(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 {
        "0".into()
    } else if !(1e-3..1e4).contains(&a) {
        format!("{x:.2e}")
    } else {
        // The decade after rounding to three digits (0.09999 is 0.100, not 0.1000).
        let e = a.log10().floor() as i32;
        let e = if (a / 10f64.powi(e - 2)).round() >= 1000.0 {
            e + 1
        } else {
            e
        };
        let decimals = (2 - e).max(0) as usize;
        format!("{x:.decimals$}")
    }
}

impl Scatter {
    pub fn write(&self, dir: &Path, stem: &str, formats: FigureFormats) -> Result<(), PlotError> {
        write_figure_files(dir, stem, (1000, 700), formats, &|a| self.draw(a), &|a| {
            self.draw(a)
        })
    }

    /// Draws the figure on any plotters backend (both files are this drawing).
    pub fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        root.fill(&WHITE).map_err(e)?;
        let tx = |x: f64| if self.log_x { x.log10() } else { x };
        let ty = |y: f64| if self.log_y { y.log10() } else { y };
        let all = || self.groups.iter().flat_map(|g| g.points.iter());
        let (x0, x1) = range_of(all().map(|p| p.0), self.log_x);
        let (y0, y1) = range_of(all().map(|p| p.1), self.log_y);
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, (FAMILY, 20))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(90)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(e)?;
        let (lx, ly) = (self.log_x, self.log_y);
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .x_label_formatter(&|v| tick(*v, lx))
            .y_label_formatter(&|v| tick(*v, ly))
            .label_style((FAMILY, 13))
            .axis_desc_style((FAMILY, 15))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(e)?;
        for (k, g) in self.groups.iter().enumerate() {
            let color = PALETTE[k % PALETTE.len()];
            let mut pts: Vec<(f64, f64)> = g
                .points
                .iter()
                .map(|&(x, y)| (tx(x), ty(y)))
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .collect();
            if g.joined {
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                chart
                    .draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))
                    .map_err(e)?;
            }
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 4, color.filled())))
                .map_err(e)?
                .label(&g.label)
                .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
        }
        if !self.marked.is_empty() {
            let mut m: Vec<(f64, f64)> = self
                .marked
                .iter()
                .map(|&(x, y)| (tx(x), ty(y)))
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .collect();
            m.sort_by(|a, b| a.0.total_cmp(&b.0));
            let black = RGBColor(0, 0, 0);
            chart
                .draw_series(LineSeries::new(m.clone(), black.stroke_width(1)))
                .map_err(e)?;
            chart
                .draw_series(m.iter().map(|&p| Circle::new(p, 8, black.stroke_width(2))))
                .map_err(e)?
                .label(&self.marked_label)
                .legend(move |(x, y)| Circle::new((x + 10, y), 7, black.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .label_font((FAMILY, 13))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(e)?;
        Ok(())
    }
}

/// A perceptually ordered colour ramp (dark blue → green → yellow) at t ∈ [0, 1].
fn ramp(t: f64) -> RGBColor {
    const STOPS: [(f64, (u8, u8, u8)); 5] = [
        (0.0, (68, 1, 84)),
        (0.25, (59, 82, 139)),
        (0.5, (33, 145, 140)),
        (0.75, (94, 201, 98)),
        (1.0, (253, 231, 37)),
    ];
    let t = t.clamp(0.0, 1.0);
    let k = STOPS.iter().rposition(|s| s.0 <= t).unwrap_or(0).min(3);
    let (t0, c0) = STOPS[k];
    let (t1, c1) = STOPS[k + 1];
    let f = (t - t0) / (t1 - t0);
    let mix = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    RGBColor(mix(c0.0, c1.0), mix(c0.1, c1.1), mix(c0.2, c1.2))
}

impl Heatmap {
    pub fn write(&self, dir: &Path, stem: &str, formats: FigureFormats) -> Result<(), PlotError> {
        write_figure_files(dir, stem, (1000, 720), formats, &|a| self.draw(a), &|a| {
            self.draw(a)
        })
    }

    /// Draws the figure on any plotters backend (both files are this drawing).
    pub fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        root.fill(&WHITE).map_err(e)?;
        let (nx, ny) = (self.x_ticks.len(), self.y_ticks.len());
        let zf = |z: f64| if self.log_z { z.log10() } else { z };
        let (z0, z1) = {
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for z in self.z.iter().flatten().flatten() {
                let v = zf(*z);
                if v.is_finite() {
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
            finite_range(lo, hi)
        };
        let (main, bar) = root.split_horizontally(880);
        let mut chart = ChartBuilder::on(&main)
            .caption(&self.title, (FAMILY, 20))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(90)
            .build_cartesian_2d(0f64..nx as f64, 0f64..ny as f64)
            .map_err(e)?;
        let (xt, yt) = (self.x_ticks.clone(), self.y_ticks.clone());
        let label = |ticks: &[String], v: f64| {
            let i = v.floor() as usize;
            if (v - i as f64 - 0.5).abs() < 1e-6 && i < ticks.len() {
                ticks[i].clone()
            } else {
                String::new()
            }
        };
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(2 * nx + 1)
            .y_labels(2 * ny + 1)
            .x_label_formatter(&|v| label(&xt, *v))
            .y_label_formatter(&|v| label(&yt, *v))
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style((FAMILY, 13))
            .axis_desc_style((FAMILY, 15))
            .draw()
            .map_err(e)?;
        for (iy, row) in self.z.iter().enumerate() {
            for (ix, z) in row.iter().enumerate() {
                let (x, y) = (ix as f64, iy as f64);
                let Some(z) = z else {
                    continue;
                };
                let t = (zf(*z) - z0) / (z1 - z0);
                let c = ramp(if t.is_finite() { t } else { 0.0 });
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x, y), (x + 1.0, y + 1.0)],
                        c.filled(),
                    )))
                    .map_err(e)?;
                let text_color = if t > 0.6 { BLACK } else { WHITE };
                chart
                    .draw_series(std::iter::once(Text::new(
                        tick(*z, false),
                        (x + 0.5, y + 0.5),
                        TextStyle::from((FAMILY, 13)).color(&text_color).pos(
                            plotters::style::text_anchor::Pos::new(
                                plotters::style::text_anchor::HPos::Center,
                                plotters::style::text_anchor::VPos::Center,
                            ),
                        ),
                    )))
                    .map_err(e)?;
            }
        }
        // The colour scale.
        let mut scale = ChartBuilder::on(&bar)
            .margin_top(60)
            .margin_bottom(56)
            .margin_right(10)
            .y_label_area_size(70)
            .build_cartesian_2d(0f64..1.0, z0..z1)
            .map_err(e)?;
        let log_z = self.log_z;
        scale
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_label_formatter(&|v| tick(*v, log_z))
            .label_style((FAMILY, 12))
            .draw()
            .map_err(e)?;
        let steps = 100;
        scale
            .draw_series((0..steps).map(|k| {
                let a = z0 + (z1 - z0) * k as f64 / steps as f64;
                let b = z0 + (z1 - z0) * (k + 1) as f64 / steps as f64;
                Rectangle::new([(0.0, a), (1.0, b)], ramp(k as f64 / steps as f64).filled())
            }))
            .map_err(e)?;
        Ok(())
    }
}

impl Histogram {
    pub fn write(&self, dir: &Path, stem: &str, formats: FigureFormats) -> Result<(), PlotError> {
        write_figure_files(dir, stem, (1000, 600), formats, &|a| self.draw(a), &|a| {
            self.draw(a)
        })
    }

    /// Draws the figure on any plotters backend (both files are this drawing).
    pub fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        root.fill(&WHITE).map_err(e)?;
        let finite: Vec<f64> = self
            .values
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .collect();
        let (lo, hi) = {
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for &v in &finite {
                lo = lo.min(v);
                hi = hi.max(v);
            }
            finite_range(lo, hi)
        };
        let bins = self.bins.max(1);
        let width = (hi - lo) / bins as f64;
        let mut counts = vec![0u32; bins];
        for &v in &finite {
            let k = (((v - lo) / width) as usize).min(bins - 1);
            counts[k] += 1;
        }
        let top = counts.iter().copied().max().unwrap_or(1).max(1) as f64 * 1.1;
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, (FAMILY, 20))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(60)
            .build_cartesian_2d(lo..hi, 0f64..top)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc("runs")
            .x_label_formatter(&|v| tick(*v, false))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .label_style((FAMILY, 13))
            .axis_desc_style((FAMILY, 15))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(e)?;
        let color = PALETTE[0];
        chart
            .draw_series(counts.iter().enumerate().map(|(k, &c)| {
                let a = lo + k as f64 * width;
                Rectangle::new([(a, 0.0), (a + width, c as f64)], color.mix(0.8).filled())
            }))
            .map_err(e)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::significant;

    #[test]
    fn three_significant_digits() {
        assert_eq!(significant(0.099999999), "0.100");
        assert_eq!(significant(0.1), "0.100");
        assert_eq!(significant(9.5635), "9.56");
        assert_eq!(significant(-0.00015), "-1.50e-4");
        assert_eq!(significant(999.7), "1000");
        assert_eq!(significant(20.0), "20.0");
    }
}
