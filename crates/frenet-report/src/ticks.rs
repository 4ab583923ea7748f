//! Tick labels that tell adjacent ticks apart: every tick of an axis printed to the decade of
//! the step between ticks (q7 near −1.52 rad moving by 1e-4 rad read "-1.52" on every tick with
//! three significant digits; now −1.52105, −1.52110, …).

use plotters::coord::ranged1d::{BoldPoints, Ranged};
use plotters::coord::types::RangedCoordf64;

/// The most ticks an axis asks plotters for.
pub const MAX_TICKS: usize = 10;

/// The ticks plotters draws on `lo..hi` when asked for at most `max_ticks`.
pub fn ticks(lo: f64, hi: f64, max_ticks: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || lo == hi {
        return Vec::new();
    }
    RangedCoordf64::from(lo.min(hi)..lo.max(hi)).key_points(BoldPoints(max_ticks))
}

/// The label of tick `v` on an axis spanning `lo..hi` with at most `max_ticks` ticks. Ticks
/// are multiples of a step 1, 2 or 5 × 10^k (plotters' choice); each is printed with the
/// decimals of 10^k, so that adjacent ticks differ and all share one format: fixed-point, or
/// scientific when the axis' largest value is below 1e-3 or from 1e5 on; "0" at zero (not
/// "-0.0" or "1.2e-17").
pub fn tick_label(v: f64, lo: f64, hi: f64, max_ticks: usize) -> String {
    let t = ticks(lo, hi, max_ticks);
    let step = match t.as_slice() {
        [a, b, ..] => b - a,
        // One tick or none: the span stands in for the step.
        _ => (hi - lo).abs(),
    };
    if !v.is_finite() || !step.is_finite() || step <= 0.0 {
        return crate::sweep_plots::significant(v);
    }
    if v.abs() <= 1e-6 * step {
        return "0".into();
    }
    // The step's decade, robust to its rounding (0.1 computed as 0.09999999999999998).
    let k = (step.log10() + 1e-9).floor() as i32;
    let largest = lo.abs().max(hi.abs());
    if !(1e-3..1e5).contains(&largest) {
        let e = v.abs().log10().floor() as i32;
        let digits = (e - k).clamp(0, 15) as usize;
        format!("{v:.digits$e}")
    } else {
        let decimals = (-k).clamp(0, 15) as usize;
        format!("{v:.decimals$}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(lo: f64, hi: f64) -> Vec<String> {
        ticks(lo, hi, MAX_TICKS)
            .iter()
            .map(|&v| tick_label(v, lo, hi, MAX_TICKS))
            .collect()
    }

    fn assert_distinct(lo: f64, hi: f64) {
        let t = ticks(lo, hi, MAX_TICKS);
        assert!(t.len() >= 2, "{lo}..{hi}: {t:?}");
        let labels = labels(lo, hi);
        for w in labels.windows(2) {
            assert_ne!(w[0], w[1], "{lo}..{hi}: {labels:?}");
        }
        // Each label reads back within a hundredth of a step of its tick.
        for (v, l) in t.iter().zip(&labels) {
            let back: f64 = l.parse().unwrap();
            assert!((back - v).abs() <= 0.01 * (t[1] - t[0]), "{l} for {v}");
        }
    }

    #[test]
    fn a_large_offset_with_a_small_range_keeps_ticks_apart() {
        // q7 of paper-experiment-like: −1.52 rad moving by 1e-4 rad.
        assert_distinct(-1.52 - 5e-5, -1.52 + 5e-5);
        assert_distinct(1.52, 1.52 + 1e-4);
        assert_eq!(labels(1.52, 1.52 + 1e-4)[1], "1.52001");
        // The same in scientific notation and at large magnitudes.
        assert_distinct(1.52e-4, 1.52e-4 + 1e-8);
        assert_distinct(1.52e5, 1.52e5 + 1e-2);
        assert_distinct(15200.0, 15200.0 + 1e-2);
    }

    #[test]
    fn ordinary_ranges_print_to_the_decade_of_their_step() {
        assert_eq!(labels(0.0, 1.0), ["0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
        assert_eq!(labels(-0.13, 0.21)[..3], ["-0.10", "-0.05", "0"]);
        assert_eq!(labels(0.0, 30.0)[1], "5");
        assert_eq!(labels(0.0, 1e-4)[1], "2e-5");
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
