//! What a pixel column can show of a dense series: per column of the plot, the range of the
//! samples that fall in it, joined to the previous column's last sample. Drawn as one vertical
//! bar per column, it keeps every extreme of the series (no peak or noise band is lost) and
//! invents none: a thick polyline through thousands of zig-zagging samples, as plotters'
//! bitmap backend draws it, sprouts miter spikes far beyond the data and outside the plot.

/// The vertical extent of the series in one pixel column.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Column {
    /// The column's index, 0 at the plot's left edge.
    pub index: usize,
    /// The smallest and largest y drawn in the column: the samples in it and the last sample
    /// of the previous non-empty column (the join).
    pub lo: f64,
    pub hi: f64,
}

/// The columns of `points` (sorted by x) over `columns` pixel columns covering [x0, x1];
/// samples outside [x0, x1] and non-finite ones are left out. Empty columns are skipped (the
/// join of the next one spans the gap).
pub fn columns(points: &[(f64, f64)], x0: f64, x1: f64, columns: usize) -> Vec<Column> {
    columns_of(points.iter().copied(), x0, x1, columns)
}

/// [`columns`] of the points of an iterator (x sorted), e.g. `x.iter().zip(y)` of a series
/// without collecting its pairs first.
pub fn columns_of(
    points: impl IntoIterator<Item = (f64, f64)>,
    x0: f64,
    x1: f64,
    columns: usize,
) -> Vec<Column> {
    let mut out: Vec<Column> = Vec::with_capacity(columns);
    // Also refuses a NaN bound.
    if columns == 0 || x1.partial_cmp(&x0) != Some(std::cmp::Ordering::Greater) {
        return out;
    }
    let scale = columns as f64 / (x1 - x0);
    let last_column = columns - 1;
    // The column being filled (index usize::MAX: none yet), its range, and the last sample's
    // y (NaN: none; the samples kept are finite), as plain locals so that they stay in
    // registers; the comparisons are plain ones (all values here are finite), not f64::min's
    // NaN handling: ~20 instructions a sample instead of ~70.
    let (mut index, mut lo, mut hi) = (usize::MAX, 0.0_f64, 0.0_f64);
    let mut last_y = f64::NAN;
    for (x, y) in points {
        // (x0..=x1).contains(&x), without RangeInclusive's exhaustion flag.
        if !(x >= x0 && x <= x1 && y.is_finite()) {
            continue;
        }
        let k = (((x - x0) * scale) as usize).min(last_column);
        if k == index {
            lo = if y < lo { y } else { lo };
            hi = if y > hi { y } else { hi };
        } else {
            if index != usize::MAX {
                out.push(Column { index, lo, hi });
            }
            index = k;
            // Joined to the previous column's last sample, if there is one.
            (lo, hi) = if last_y.is_nan() {
                (y, y)
            } else if y < last_y {
                (y, last_y)
            } else {
                (last_y, y)
            };
        }
        last_y = y;
    }
    if index != usize::MAX {
        out.push(Column { index, lo, hi });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_sample_lies_in_its_column_and_the_extremes_are_kept() {
        // 20 000 samples of a noisy sine over 500 columns.
        let n = 20_000;
        let pts: Vec<(f64, f64)> = (0..n)
            .map(|i| {
                let x = i as f64 / (n - 1) as f64;
                let noise = ((i * 7919) % 101) as f64 / 100.0 - 0.5;
                (x, (6.0 * x).sin() + 0.3 * noise)
            })
            .collect();
        let cols = columns(&pts, 0.0, 1.0, 500);
        assert_eq!(cols.len(), 500);
        for &(x, y) in &pts {
            let k = ((x * 500.0) as usize).min(499);
            let c = cols[k];
            assert_eq!(c.index, k);
            assert!(
                c.lo <= y && y <= c.hi,
                "sample ({x}, {y}) outside column {k}"
            );
        }
        // Nothing invented: every column's range is spanned by samples of it or the join.
        let (gmin, gmax) = pts
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(p.1), b.max(p.1))
            });
        let (cmin, cmax) = cols
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), c| {
                (a.min(c.lo), b.max(c.hi))
            });
        assert_eq!((cmin, cmax), (gmin, gmax));
        // Per-window extremes: the max over any run of columns equals the samples' max there.
        for w in [(0.1, 0.2), (0.5, 0.9)] {
            let smax = pts
                .iter()
                .filter(|p| p.0 >= w.0 && p.0 < w.1)
                .map(|p| p.1)
                .fold(f64::NEG_INFINITY, f64::max);
            let (k0, k1) = ((w.0 * 500.0) as usize, (w.1 * 500.0) as usize);
            let cmax = cols[k0..k1]
                .iter()
                .map(|c| c.hi)
                .fold(f64::NEG_INFINITY, f64::max);
            // The join can add the previous column's last sample: ≥, and equal to within it.
            assert!(cmax >= smax);
            let join = pts.iter().rev().find(|p| p.0 < w.0).unwrap().1;
            assert!(cmax == smax || cmax == join, "{cmax} vs {smax}");
        }
    }

    #[test]
    fn samples_outside_the_range_or_not_finite_are_left_out_and_gaps_joined() {
        let pts = [
            (-1.0, 9.0),
            (0.05, 1.0),
            (0.06, f64::NAN),
            (0.55, 3.0),
            (2.0, 9.0),
        ];
        let cols = columns(&pts, 0.0, 1.0, 10);
        assert_eq!(
            cols,
            vec![
                Column {
                    index: 0,
                    lo: 1.0,
                    hi: 1.0
                },
                Column {
                    index: 5,
                    lo: 1.0,
                    hi: 3.0
                },
            ]
        );
    }
}
