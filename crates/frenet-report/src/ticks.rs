//! Tick labels that tell adjacent ticks apart: three significant digits, and as many more as
//! the spacing of the ticks needs (q7 near −1.52 rad moving by 1e-4 rad would otherwise read
//! "-1.52" on every tick).

/// The most ticks an axis asks plotters for. Its key points are then at least
/// span / MAX_TICKS apart (plotters halves or fifths a power of ten while the count stays
/// within the maximum).
pub const MAX_TICKS: usize = 10;

/// The label of tick `v` on an axis spanning `lo..hi` with at most `max_ticks` ticks: three
/// significant digits (scientific outside 1e-3 … 1e4, as [`crate::sweep_plots::significant`]),
/// more when ticks `(hi − lo) / max_ticks` apart would otherwise print alike, and "0" rather
/// than "-0.0" or "1.2e-17" for a tick at zero.
pub fn tick_label(v: f64, lo: f64, hi: f64, max_ticks: usize) -> String {
    let step = (hi - lo).abs() / max_ticks.max(1) as f64;
    let tiny = (1e-9 * lo.abs().max(hi.abs())).max(1e-6 * step);
    if v.abs() <= tiny || !v.is_finite() {
        return if v.is_finite() {
            "0".into()
        } else {
            v.to_string()
        };
    }
    if !step.is_finite() || step <= 0.0 {
        return crate::sweep_plots::significant(v);
    }
    // Ticks are multiples of a step ≥ `step`, itself ≥ 10^floor(log10 step): printing down to
    // that decade tells any two apart.
    let finest = step.log10().floor() as i32;
    let a = v.abs();
    if !(1e-3..1e4).contains(&a) {
        let e = a.log10().floor() as i32;
        let digits = (e - finest).clamp(2, 15) as usize;
        format!("{v:.digits$e}")
    } else {
        let sig = crate::sweep_plots::significant(v);
        let sig_decimals = sig.split_once('.').map_or(0, |(_, d)| d.len());
        let decimals = sig_decimals.max((-finest).clamp(0, 15) as usize);
        format!("{v:.decimals$}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The ticks plotters draws on lo..hi (at most `max` of them).
    fn ticks(lo: f64, hi: f64, max: usize) -> Vec<f64> {
        use plotters::coord::ranged1d::{BoldPoints, Ranged};
        plotters::coord::types::RangedCoordf64::from(lo..hi).key_points(BoldPoints(max))
    }

    fn assert_distinct(lo: f64, hi: f64) {
        let t = ticks(lo, hi, MAX_TICKS);
        assert!(t.len() >= 2, "{lo}..{hi}: {t:?}");
        let labels: Vec<String> = t
            .iter()
            .map(|&v| tick_label(v, lo, hi, MAX_TICKS))
            .collect();
        for w in labels.windows(2) {
            assert_ne!(w[0], w[1], "{lo}..{hi}: {labels:?}");
        }
        // Each label reads back within a tenth of a step of its tick.
        for (v, l) in t.iter().zip(&labels) {
            let back: f64 = l.parse().unwrap();
            assert!((back - v).abs() <= 0.1 * (t[1] - t[0]), "{l} for {v}");
        }
    }

    #[test]
    fn a_large_offset_with_a_small_range_keeps_ticks_apart() {
        // q7 of the paper run: −1.52 rad moving by 1e-4 rad.
        assert_distinct(-1.52 - 5e-5, -1.52 + 5e-5);
        assert_distinct(1.52, 1.52 + 1e-4);
        let (lo, hi) = (1.52, 1.52 + 1e-4);
        let t = ticks(lo, hi, MAX_TICKS);
        assert!(tick_label(t[1], lo, hi, MAX_TICKS).starts_with("1.52"));
        // The same offsets in scientific notation and at large magnitudes.
        assert_distinct(1.52e-4, 1.52e-4 + 1e-8);
        assert_distinct(15200.0, 15200.0 + 1e-2);
    }

    #[test]
    fn ordinary_ranges_keep_three_significant_digits() {
        assert_eq!(tick_label(0.5, 0.0, 1.0, MAX_TICKS), "0.500");
        assert_eq!(tick_label(12.5, 0.0, 30.0, MAX_TICKS), "12.5");
        assert_eq!(tick_label(2.5e-5, 0.0, 1e-4, MAX_TICKS), "2.50e-5");
        assert_eq!(tick_label(-1e-17, -1.0, 1.0, MAX_TICKS), "0");
        assert_eq!(tick_label(-0.0, -1.0, 1.0, MAX_TICKS), "0");
        for (lo, hi) in [
            (0.0, 1.0),
            (-3.0, 7.0),
            (-0.2, 0.15),
            (0.0, 30.0),
            (1e-5, 3e-4),
        ] {
            assert_distinct(lo, hi);
        }
    }
}
