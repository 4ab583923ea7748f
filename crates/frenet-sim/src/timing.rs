//! Wall-clock timing of short calls, shared by `frenet bench` and the scaling example: the
//! median over batches of consecutive calls of the per-call mean, robust to interrupts and to
//! a loaded machine (a batch hit by a preemption is one outlier among many).

use std::time::Instant;

/// Calls `f(k)` for k = 0, 1, … : `warmup` calls first, then `batches` batches of `batch`
/// calls each timed with one [`Instant`] pair; returns the median of the per-call means [ns].
pub fn batched_median_ns(
    batches: usize,
    batch: usize,
    warmup: usize,
    mut f: impl FnMut(usize),
) -> f64 {
    for k in 0..warmup {
        f(k);
    }
    let batch = batch.max(1);
    let mut means: Vec<f64> = (0..batches.max(1))
        .map(|b| {
            let t0 = Instant::now();
            for j in 0..batch {
                f(b * batch + j);
            }
            t0.elapsed().as_nanos() as f64 / batch as f64
        })
        .collect();
    median(&mut means)
}

/// The median of `v` (sorted in place; the mean of the two middle values for an even length;
/// NaN when empty).
pub fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn calls_every_index_once_and_takes_the_middle() {
        let mut seen = Vec::new();
        let ns = batched_median_ns(3, 4, 2, |k| seen.push(k));
        assert_eq!(seen, [0, 1, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]);
        assert!(ns >= 0.0 && ns.is_finite());
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut [4.0, 1.0, 3.0, 2.0]), 2.5);
        assert!(median(&mut []).is_nan());
    }
}
