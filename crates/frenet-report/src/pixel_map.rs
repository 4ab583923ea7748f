//! plotters' mapping of a data point to a pixel of a 2D chart (`RangedCoordf64` on a
//! `Cartesian2d`, then clamped to the plot), computed here for the many vertices of the
//! envelope polygons (issue 17): the same integers, without plotters' element machinery and
//! without libm's floor and ceil per vertex.

use std::ops::Range;

/// One axis: the data range and the pixel range it maps onto (reversed for y).
#[derive(Clone, Copy, Debug)]
struct Axis {
    lo: f64,
    hi: f64,
    from: i32,
    to: i32,
}

impl Axis {
    /// `RangedCoordf64::map` of plotters 0.3.7, case for case.
    fn map(&self, v: f64) -> i32 {
        if self.hi == self.lo {
            return (self.to - self.from) / 2;
        }
        let logic = (v - self.lo) / (self.hi - self.lo);
        let actual = self.to - self.from;
        if actual == 0 {
            return self.to;
        }
        if logic.is_infinite() {
            return if logic.is_sign_positive() {
                self.to
            } else {
                self.from
            };
        }
        if actual > 0 {
            self.from + floor_i32(f64::from(actual) * logic + 1e-3)
        } else {
            self.from + ceil_i32(f64::from(actual) * logic - 1e-3)
        }
    }
}

/// `v.floor() as i32`, without a call into libm.
fn floor_i32(v: f64) -> i32 {
    let t = v as i32;
    if f64::from(t) > v {
        t.saturating_sub(1)
    } else {
        t
    }
}

/// `v.ceil() as i32`, without a call into libm.
fn ceil_i32(v: f64) -> i32 {
    let t = v as i32;
    if f64::from(t) < v {
        t.saturating_add(1)
    } else {
        t
    }
}

/// Data coordinates to pixels relative to the plot's top-left corner, as plotters maps them
/// on a chart built over `x` × `y` whose plotting area covers `pixels` (its
/// `get_pixel_range()`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct PixelMap {
    x: Axis,
    y: Axis,
    /// The plot's pixel rectangle, (x0, y0, x1, y1), inclusive as plotters clamps to it.
    rect: (i32, i32, i32, i32),
}

impl PixelMap {
    pub(crate) fn new(x: (f64, f64), y: (f64, f64), pixels: &(Range<i32>, Range<i32>)) -> Self {
        let (px, py) = pixels;
        // ChartBuilder::build_cartesian_2d: x over start..end − 1, y from end − 1 up to start.
        PixelMap {
            x: Axis {
                lo: x.0,
                hi: x.1,
                from: px.start,
                to: px.end - 1,
            },
            y: Axis {
                lo: y.0,
                hi: y.1,
                from: py.end - 1,
                to: py.start,
            },
            rect: (px.start, py.start, px.end, py.end),
        }
    }

    /// The pixel of (x, y), relative to the plot's top-left corner (for a drawing area in
    /// pixel coordinates, `strip_coord_spec`), clamped to the plot as plotters clamps (the
    /// tests' reference: the figures map columns and rows separately).
    #[cfg(test)]
    pub(crate) fn point(&self, x: f64, y: f64) -> (i32, i32) {
        (self.column(x), self.row(y))
    }

    /// The pixel column of x, as in [`PixelMap::point`].
    pub(crate) fn column(&self, x: f64) -> i32 {
        let (x0, _, x1, _) = self.rect;
        self.x.map(x).min(x1).max(x0) - x0
    }

    /// The pixel row of y, as in [`PixelMap::point`].
    pub(crate) fn row(&self, y: f64) -> i32 {
        let (_, y0, _, y1) = self.rect;
        self.y.map(y).min(y1).max(y0) - y0
    }
}

/// Appends `p` to the closed polygon `out`, dropping what does not change its outline: a
/// vertex equal to the last one, and the last one when it lies on the straight segment from
/// the one before it to `p` (pixel columns of equal height give runs of both).
pub(crate) fn push_vertex(out: &mut Vec<(i32, i32)>, p: (i32, i32)) {
    if out.last() == Some(&p) {
        return;
    }
    if let [.., a, b] = out[..] {
        let (ux, uy) = (i64::from(b.0 - a.0), i64::from(b.1 - a.1));
        let (vx, vy) = (i64::from(p.0 - b.0), i64::from(p.1 - b.1));
        // Collinear, and b between a and p (not a spike back along the line).
        if ux * vy == uy * vx && ux * vx + uy * vy > 0 {
            out.pop();
        }
    }
    out.push(p);
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::prelude::*;

    #[test]
    fn the_pixels_are_those_plotters_maps_to() {
        // A chart laid out as the figures are, on an SVG in memory; plotters' own mapping
        // (translate, then clamp to the plot) against ours, over values in, at and beyond the
        // ranges, non-finite ones included.
        for (xr, yr) in [
            ((0.0, 30.0), (-1.5e-3, 2.5e-3)),
            ((2.0, 2.5), (-40.0, 12.0)),
        ] {
            let mut text = String::new();
            let root = SVGBackend::with_string(&mut text, (1200, 400)).into_drawing_area();
            let chart = ChartBuilder::on(&root)
                .margin(8)
                .margin_right(24)
                .x_label_area_size(36)
                .y_label_area_size(80)
                .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
                .unwrap();
            let area = chart.plotting_area();
            let pixels = area.get_pixel_range();
            let map = PixelMap::new(xr, yr, &pixels);
            let (x0, y0) = (pixels.0.start, pixels.1.start);
            let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
            let mut next = || {
                state = state
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                (state >> 11) as f64 / (1u64 << 53) as f64
            };
            // (Values whose pixel overflows an i32 overflow in plotters itself: not drawn.)
            let special = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0];
            for k in 0..20_000 {
                let (x, y) = if k < special.len() {
                    (special[k], special[special.len() - 1 - k])
                } else {
                    (
                        xr.0 + (1.4 * next() - 0.2) * (xr.1 - xr.0),
                        yr.0 + (1.4 * next() - 0.2) * (yr.1 - yr.0),
                    )
                };
                let (px, py) = area.map_coordinate(&(x, y));
                let clamped = (
                    px.min(pixels.0.end).max(x0) - x0,
                    py.min(pixels.1.end).max(y0) - y0,
                );
                assert_eq!(map.point(x, y), clamped, "({x}, {y}) over {xr:?} × {yr:?}");
            }
        }
    }

    #[test]
    fn dropped_vertices_leave_the_outline_as_it_was() {
        // A run of pixel columns as the envelope draws them: flat stretches, steps, a spike
        // back along a line, duplicates. Every point of the full outline lies on the reduced
        // one, every kept vertex is one of the full outline's, and each row of pixels is
        // crossed the same way (the filled area, by even-odd crossings at pixel centres).
        let full: Vec<(i32, i32)> = vec![
            (0, 5),
            (1, 5),
            (1, 5),
            (2, 5),
            (2, 5),
            (3, 5),
            (3, 2),
            (4, 2),
            (4, 2),
            (5, 2),
            (5, 9),
            (6, 9),
            (6, 9),
            (7, 9),
            (7, 4),
            (7, 8),
            (8, 8),
            (8, 12),
            (0, 12),
        ];
        let mut reduced = Vec::new();
        full.iter().for_each(|&p| push_vertex(&mut reduced, p));
        assert!(reduced.len() < full.len() - 5, "{reduced:?}");
        assert!(reduced.iter().all(|p| full.contains(p)));
        let on_segment = |p: (i32, i32), a: (i32, i32), b: (i32, i32)| {
            let cross = (b.0 - a.0) * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0);
            cross == 0
                && p.0 >= a.0.min(b.0)
                && p.0 <= a.0.max(b.0)
                && p.1 >= a.1.min(b.1)
                && p.1 <= a.1.max(b.1)
        };
        let edges = |poly: &[(i32, i32)]| -> Vec<((i32, i32), (i32, i32))> {
            (0..poly.len())
                .map(|i| (poly[i], poly[(i + 1) % poly.len()]))
                .collect()
        };
        for p in &full {
            assert!(
                edges(&reduced).iter().any(|&(a, b)| on_segment(*p, a, b)),
                "{p:?}"
            );
        }
        let inside = |poly: &[(i32, i32)], (x, y): (f64, f64)| {
            edges(poly)
                .iter()
                .filter(|&&(a, b)| {
                    let (ay, by) = (f64::from(a.1), f64::from(b.1));
                    (ay > y) != (by > y)
                        && x < f64::from(a.0) + (y - ay) / (by - ay) * f64::from(b.0 - a.0)
                })
                .count()
                % 2
                == 1
        };
        for i in 0..40 {
            for j in 0..60 {
                let c = (f64::from(i) * 0.25 - 0.1, f64::from(j) * 0.25 - 0.1);
                assert_eq!(inside(&full, c), inside(&reduced, c), "{c:?}");
            }
        }
    }

    #[test]
    fn floor_and_ceil_are_libms() {
        for v in [
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            2.999,
            -2.999,
            1e-3,
            -1e-3,
            1e10,
            -1e10,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            2147483647.5,
            -2147483648.5,
        ] {
            assert_eq!(floor_i32(v), v.floor() as i32, "floor {v}");
            assert_eq!(ceil_i32(v), v.ceil() as i32, "ceil {v}");
        }
    }
}
