//! The numbers a reader of the paper checks, accumulated sample by sample (allocation-free
//! after construction) and serialized into summary.json.

use serde::Serialize;

/// Transient windows: statistics "after t ≥ w" for each w [s].
pub const WINDOWS: [f64; 4] = [0.5, 1.0, 2.0, 5.0];

/// Max and RMS over a window.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct WindowStat {
    /// Start of the window [s] (0 for the whole run).
    pub from: f64,
    pub max: f64,
    pub rms: f64,
    pub samples: u64,
    #[serde(skip)]
    sum_sq: f64,
}

impl WindowStat {
    #[inline]
    fn add(&mut self, x: f64) {
        self.max = max_of(self.max, x);
        self.sum_sq += x * x;
        self.samples += 1;
    }

    /// Adds the samples of `other` (a later, disjoint span).
    fn merge(&mut self, other: &WindowStat) {
        self.max = self.max.max(other.max);
        self.sum_sq += other.sum_sq;
        self.samples += other.samples;
    }

    fn finish(&mut self) {
        self.rms = if self.samples > 0 {
            (self.sum_sq / self.samples as f64).sqrt()
        } else {
            0.0
        };
    }
}

/// The larger of `m` and `x`, `m` if `x` is NaN (as `f64::max` when `m` is not NaN, which the
/// accumulators here never are): one `maxsd` instead of `f64::max`'s NaN handling.
#[inline(always)]
fn max_of(m: f64, x: f64) -> f64 {
    if x > m { x } else { m }
}

/// The smaller of `m` and `x`, `m` if `x` is NaN (see [`max_of`]).
#[inline(always)]
fn min_of(m: f64, x: f64) -> f64 {
    if x < m { x } else { m }
}

/// ‖e_d‖ [m].
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct PathErrorMetrics {
    pub whole: WindowStat,
    pub after: Vec<WindowStat>,
    /// The largest ‖e_d‖ and when [m, s].
    pub peak: f64,
    pub peak_time: f64,
}

/// Per-joint |ė_q,i| against the paper's bound 2λ/K_d,i [rad/s].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VelocityErrorMetrics {
    pub joint: usize,
    pub bound: f64,
    pub max_abs: f64,
    /// max |ė_q,i| after each window.
    pub after: Vec<WindowStat>,
    /// The last sample time at which |ė_q,i| > bound, if any [s].
    pub last_exceeded: Option<f64>,
}

/// Range of a per-joint signal against its limits.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RangeMetrics {
    pub joint: usize,
    pub min: f64,
    pub max: f64,
    pub lower_limit: Option<f64>,
    pub upper_limit: Option<f64>,
    /// Whether the range stayed within [lower, upper] (true when unlimited).
    pub within: bool,
}

/// Every metric of a run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Metrics {
    pub e_d_norm: PathErrorMetrics,
    pub e_q_dot: Vec<VelocityErrorMetrics>,
    /// K at the end of the run.
    pub k_end: f64,
    pub e_norm_max: f64,
    /// Torque ranges against the continuous limits (`lower_limit` = −limit) [N·m].
    pub torque: Vec<RangeMetrics>,
    /// The hard limits, where the model has them [N·m].
    pub torque_hard_limit: Vec<Option<f64>>,
    /// Joint ranges against the position limits [rad or m].
    pub joints: Vec<RangeMetrics>,
    pub sigma_min: f64,
    pub sigma_min_time: f64,
    /// Time each joint's torque was saturated by `[plant] torque_limit` [s] (zeros without it).
    pub saturated_time: Vec<f64>,
    /// The saturation limits in force [N·m], if any.
    pub saturation_limit: Option<Vec<f64>>,
    #[serde(skip)]
    finished: bool,
}

impl Metrics {
    /// Empty metrics for an n-joint arm with the given bounds and limits.
    pub fn new(
        bounds: &[f64],
        torque_limits: &[Option<f64>],
        torque_hard: &[Option<f64>],
        joint_limits: &[(Option<f64>, Option<f64>)],
    ) -> Self {
        let n = bounds.len();
        let windows = || {
            WINDOWS
                .iter()
                .map(|&w| WindowStat {
                    from: w,
                    ..Default::default()
                })
                .collect::<Vec<_>>()
        };
        let range = |joint, lo, hi| RangeMetrics {
            joint,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
            lower_limit: lo,
            upper_limit: hi,
            within: true,
        };
        Metrics {
            e_d_norm: PathErrorMetrics {
                after: windows(),
                ..Default::default()
            },
            e_q_dot: (0..n)
                .map(|i| VelocityErrorMetrics {
                    joint: i + 1,
                    bound: bounds[i],
                    max_abs: 0.0,
                    after: windows(),
                    last_exceeded: None,
                })
                .collect(),
            k_end: 0.0,
            e_norm_max: 0.0,
            torque: (0..n)
                .map(|i| range(i + 1, torque_limits[i].map(|l| -l), torque_limits[i]))
                .collect(),
            torque_hard_limit: torque_hard.to_vec(),
            joints: (0..n)
                .map(|i| range(i + 1, joint_limits[i].0, joint_limits[i].1))
                .collect(),
            sigma_min: f64::INFINITY,
            sigma_min_time: 0.0,
            saturated_time: vec![0.0; n],
            saturation_limit: None,
            finished: false,
        }
    }

    /// Turns the per-span sums into the "after t ≥ w" statistics and fills the RMS values.
    /// Called once, at the end of a run (a second call changes nothing).
    pub fn finish(&mut self) {
        if self.finished {
            return;
        }
        self.finished = true;
        for r in self.torque.iter_mut().chain(self.joints.iter_mut()) {
            r.within = r.lower_limit.is_none_or(|lo| r.min >= lo)
                && r.upper_limit.is_none_or(|hi| r.max <= hi);
        }
        self.e_d_norm.whole.finish();
        // While running, after[k] holds only the samples in [WINDOWS[k], WINDOWS[k + 1]): one
        // update per sample instead of one per window. The windows nest, so suffix sums give
        // the statistics over t ≥ WINDOWS[k].
        for after in std::iter::once(&mut self.e_d_norm.after)
            .chain(self.e_q_dot.iter_mut().map(|v| &mut v.after))
        {
            for k in (0..after.len().saturating_sub(1)).rev() {
                let later = after[k + 1];
                after[k].merge(&later);
            }
            for w in after.iter_mut() {
                w.finish();
            }
        }
    }

    /// Adds one sample. Allocation-free.
    pub fn add(
        &mut self,
        t: f64,
        e_d_norm: f64,
        e_q_dot: &[f64],
        e_norm: f64,
        k: f64,
        u: &[f64],
        q: &[f64],
        sigma_min: f64,
    ) {
        // The span [WINDOWS[k], WINDOWS[k + 1]) this sample falls in, if any (see `finish`).
        let span = WINDOWS.iter().rposition(|&w| t >= w);
        let m = &mut self.e_d_norm;
        m.whole.add(e_d_norm);
        if let Some(k) = span {
            m.after[k].add(e_d_norm);
        }
        if e_d_norm > m.peak {
            m.peak = e_d_norm;
            m.peak_time = t;
        }
        for (v, &e) in self.e_q_dot.iter_mut().zip(e_q_dot) {
            let e = e.abs();
            v.max_abs = max_of(v.max_abs, e);
            if let Some(k) = span {
                v.after[k].add(e);
            }
            if e > v.bound {
                v.last_exceeded = Some(t);
            }
        }
        self.k_end = k;
        self.e_norm_max = max_of(self.e_norm_max, e_norm);
        for (r, &x) in self.torque.iter_mut().zip(u) {
            r.min = min_of(r.min, x);
            r.max = max_of(r.max, x);
        }
        for (r, &x) in self.joints.iter_mut().zip(q) {
            r.min = min_of(r.min, x);
            r.max = max_of(r.max, x);
        }
        if sigma_min < self.sigma_min {
            self.sigma_min = sigma_min;
            self.sigma_min_time = t;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn window_statistics_equal_a_direct_computation() {
        let mut m = Metrics::new(&[0.04], &[Some(39.0)], &[Some(105.0)], &[(None, None)]);
        let samples: Vec<(f64, f64, f64)> = (0..=7000)
            .map(|i| {
                let t = i as f64 * 1e-3;
                (
                    t,
                    (3.0 * t).sin().abs() * 1e-3 + 1e-4 / (1.0 + t),
                    0.05 * (7.0 * t).cos(),
                )
            })
            .collect();
        for &(t, e, v) in &samples {
            m.add(t, e, &[v], 0.0, 1.0, &[0.0], &[0.0], 1.0);
        }
        m.finish();
        m.finish();
        for (k, &from) in WINDOWS.iter().enumerate() {
            let sel: Vec<&(f64, f64, f64)> = samples.iter().filter(|s| s.0 >= from).collect();
            let max = sel.iter().map(|s| s.1).fold(0.0, f64::max);
            let rms = (sel.iter().map(|s| s.1 * s.1).sum::<f64>() / sel.len() as f64).sqrt();
            let w = m.e_d_norm.after[k];
            assert_eq!(w.from, from);
            assert_eq!(w.samples as usize, sel.len());
            assert_eq!(w.max, max);
            assert!((w.rms - rms).abs() < 1e-15, "{} vs {rms}", w.rms);
            let vmax = sel.iter().map(|s| s.2.abs()).fold(0.0, f64::max);
            assert_eq!(m.e_q_dot[0].after[k].max, vmax);
        }
        let whole = (samples.iter().map(|s| s.1 * s.1).sum::<f64>() / samples.len() as f64).sqrt();
        assert!((m.e_d_norm.whole.rms - whole).abs() < 1e-15);
        assert_eq!(
            m.e_q_dot[0].last_exceeded,
            Some(samples.iter().rev().find(|s| s.2.abs() > 0.04).unwrap().0)
        );
    }
}
