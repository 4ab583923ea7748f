//! The decimated series keeps every extreme of the full one: for a dense series with one-sample
//! spikes, a gap of NaNs and samples outside the zoom, each pixel column's range is exactly the
//! range of its samples and the join (computed here by brute force), so the global extremes and
//! the extremes of every window of columns are those of the samples; and a one-sample spike is
//! drawn in the PNG at its height.

use frenet_report::envelope::{Column, columns_of};
use frenet_report::figure::PALETTE;
use frenet_report::{Figure, LineStyle, Panel, Series};

/// 30 001 samples at 1 kHz: noise of ±1e-3 and one-sample spikes of +1 and −0.5.
fn series() -> (Vec<f64>, Vec<f64>) {
    let n = 30_001;
    let x: Vec<f64> = (0..n).map(|i| i as f64 * 1e-3).collect();
    let y = (0..n)
        .map(|i| {
            let r =
                ((i as u64).wrapping_mul(6364136223846793005) >> 40) as f64 / (1u64 << 24) as f64;
            match i {
                12_345 => 1.0,
                20_001 => -0.5,
                25_000..=25_100 => f64::NAN,
                _ => 2e-3 * (r - 0.5),
            }
        })
        .collect();
    (x, y)
}

/// The column of x over `width` columns of [x0, x1], as the envelope computes it.
fn column_of(x: f64, x0: f64, x1: f64, width: usize) -> usize {
    (((x - x0) * (width as f64 / (x1 - x0))) as usize).min(width - 1)
}

#[test]
fn every_column_is_exactly_the_range_of_its_samples_and_the_join() {
    let (x, y) = series();
    for (x0, x1, width) in [(0.0, 30.0, 904), (1.0, 30.0, 904), (12.0, 12.5, 700)] {
        let cols: Vec<Column> = columns_of(x.iter().copied().zip(y.iter().copied()), x0, x1, width);
        // Brute force: the visible samples by column, and the join (the last visible sample
        // before the column).
        let visible: Vec<(usize, f64)> = x
            .iter()
            .zip(&y)
            .filter(|(x, y)| (x0..=x1).contains(*x) && y.is_finite())
            .map(|(&x, &y)| (column_of(x, x0, x1, width), y))
            .collect();
        let mut expected: Vec<Column> = Vec::new();
        let mut join: Option<f64> = None;
        for &(k, v) in &visible {
            match expected.last_mut() {
                Some(c) if c.index == k => {
                    c.lo = c.lo.min(v);
                    c.hi = c.hi.max(v);
                }
                _ => {
                    let (lo, hi) = join.map_or((v, v), |j| (j.min(v), j.max(v)));
                    expected.push(Column { index: k, lo, hi });
                }
            }
            join = Some(v);
        }
        assert_eq!(cols, expected, "[{x0}, {x1}] over {width} columns");
        // Global extremes kept exactly.
        let fold = |f: fn(f64, f64) -> f64, init| visible.iter().map(|p| p.1).fold(init, f);
        let lo = cols.iter().map(|c| c.lo).fold(f64::INFINITY, f64::min);
        let hi = cols.iter().map(|c| c.hi).fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(
            (lo, hi),
            (
                fold(f64::min, f64::INFINITY),
                fold(f64::max, f64::NEG_INFINITY)
            )
        );
        // Every window of columns [a, b): its extremes are its samples' or the join into a.
        for a in (0..cols.len()).step_by(37) {
            for b in (a + 1..=cols.len()).step_by(53) {
                let (ka, kb) = (cols[a].index, cols[b - 1].index);
                let in_window: Vec<f64> = visible
                    .iter()
                    .filter(|p| (ka..=kb).contains(&p.0))
                    .map(|p| p.1)
                    .collect();
                let before = visible.iter().rev().find(|p| p.0 < ka).map(|p| p.1);
                let smax = in_window.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let smin = in_window.iter().copied().fold(f64::INFINITY, f64::min);
                let cmax = cols[a..b]
                    .iter()
                    .map(|c| c.hi)
                    .fold(f64::NEG_INFINITY, f64::max);
                let cmin = cols[a..b]
                    .iter()
                    .map(|c| c.lo)
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    cmax == smax || Some(cmax) == before,
                    "max of columns {a}..{b}"
                );
                assert!(
                    cmin == smin || Some(cmin) == before,
                    "min of columns {a}..{b}"
                );
                assert!(cmax >= smax && cmin <= smin);
            }
        }
        // A column per pixel at most.
        assert!(cols.len() <= width);
    }
}

#[test]
fn a_one_sample_spike_is_drawn_at_its_height() {
    let (x, y) = series();
    let fig = Figure {
        title: "spike".into(),
        x_label: "t [s]".into(),
        panels: vec![Panel {
            title: "y".into(),
            y_label: "[1]".into(),
            series: vec![Series {
                label: "y".into(),
                x: x.into(),
                y: y.into(),
                style: LineStyle::Solid,
                color: 0,
            }],
            band: None,
            y_range: None,
        }],
        x_range: None,
        markers: Vec::new(),
    };
    let (rgb, areas) = fig.render_rgb().unwrap();
    let (w, _) = fig.size();
    let (xr, yr) = &areas[0];
    let c = PALETTE[0];
    let trace = |px: i32, py: i32| {
        let k = 3 * (py as usize * w as usize + px as usize);
        (rgb[k], rgb[k + 1], rgb[k + 2]) == (c.0, c.1, c.2)
    };
    // The y range is [−0.5, 1] padded by 5 %: the +1 spike reaches within 5 % + 1 px of the
    // top, the −0.5 one as near the bottom; the noise band (y ≈ 0) sits 65 % down.
    let height = (yr.end - yr.start) as f64;
    let rows_with_trace = |from: f64, to: f64| {
        let (a, b) = (
            yr.start + (from * height) as i32,
            yr.start + (to * height) as i32,
        );
        (a..b).any(|py| xr.clone().any(|px| trace(px, py)))
    };
    assert!(rows_with_trace(0.0, 0.06), "the +1 spike is drawn");
    assert!(rows_with_trace(0.94, 1.0), "the −0.5 spike is drawn");
    assert!(rows_with_trace(0.62, 0.68), "the noise band is drawn");
    // Nothing invented: between the noise band and the top, only the +1 spike's bar (left of
    // the legend box in the upper right).
    assert!(trace_only_near_the_spike(&trace, xr, yr));
}

/// Rows 10–55 % from the top hold trace pixels only in the +1 spike's column (its bar), in
/// the left 70 % of the plot (the legend's sample line is to the right).
fn trace_only_near_the_spike(
    trace: &dyn Fn(i32, i32) -> bool,
    xr: &std::ops::Range<i32>,
    yr: &std::ops::Range<i32>,
) -> bool {
    let height = (yr.end - yr.start) as f64;
    let (a, b) = (
        yr.start + (0.10 * height) as i32,
        yr.start + (0.55 * height) as i32,
    );
    let width = (xr.end - xr.start) as f64;
    let spike = xr.start + (12.345 / 30.0 * width) as i32;
    let left = xr.start..xr.start + (0.7 * width) as i32;
    let drawn = (a..b)
        .filter(|&py| left.clone().any(|px| trace(px, py)))
        .count();
    drawn > 0
        && (a..b).all(|py| {
            left.clone()
                .all(|px| !trace(px, py) || (px - spike).abs() <= 2)
        })
}
