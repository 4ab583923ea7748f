//! The numbers a reader of the paper checks, accumulated at every step of the integration (not
//! only at the recorded samples; radau5 runs: at every output sample), allocation-free after
//! construction, and serialized into summary.json. Signals come from the controller: every
//! signal with a bound gets a band metric, every signal column a summary.

use serde::Serialize;

/// Transient windows: statistics "after t ≥ w" for each w [s].
pub const WINDOWS: [f64; 4] = [0.5, 1.0, 2.0, 5.0];

/// Max and RMS over a window; both null when the window holds no sample (a run that ended
/// before it began).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct WindowStat {
    /// Start of the window [s] (0 for the whole run).
    pub from: f64,
    pub max: Option<f64>,
    pub rms: Option<f64>,
    pub samples: u64,
    #[serde(skip)]
    max_acc: f64,
    #[serde(skip)]
    sum_sq: f64,
}

impl WindowStat {
    fn starting(from: f64) -> Self {
        WindowStat {
            from,
            ..Default::default()
        }
    }

    #[inline]
    fn add(&mut self, x: f64) {
        self.max_acc = max_of(self.max_acc, x);
        self.sum_sq += x * x;
        self.samples += 1;
    }

    /// Adds the samples of `other` (a later, disjoint span).
    fn merge(&mut self, other: &WindowStat) {
        self.max_acc = self.max_acc.max(other.max_acc);
        self.sum_sq += other.sum_sq;
        self.samples += other.samples;
    }

    fn finish(&mut self) {
        (self.max, self.rms) = if self.samples > 0 {
            (
                Some(self.max_acc),
                Some((self.sum_sq / self.samples as f64).sqrt()),
            )
        } else {
            (None, None)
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

/// lo = min(lo, x), hi = max(hi, x), element-wise (as [`min_of`] / [`max_of`]).
#[inline(always)]
fn min_max_into(lo: &mut [f64], hi: &mut [f64], x: &[f64]) {
    // Indexing over one common length (not a nested zip): the loop becomes minpd/maxpd.
    let n = x.len().min(lo.len()).min(hi.len());
    let (lo, hi, x) = (&mut lo[..n], &mut hi[..n], &x[..n]);
    for i in 0..n {
        lo[i] = min_of(lo[i], x[i]);
        hi[i] = max_of(hi[i], x[i]);
    }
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

impl PathErrorMetrics {
    /// max and RMS of ‖e_d‖ over t ≥ `from`, for `from` one of [`WINDOWS`] (None otherwise).
    pub fn after(&self, from: f64) -> Option<&WindowStat> {
        self.after.iter().find(|w| w.from == from)
    }
}

/// |value| of one signal column against the bound its law claims (the paper's |ė_q,i| ≤
/// 2λ/K_d,i, ‖E‖ ≤ λ).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BandMetrics {
    /// The column, e.g. `e_q_dot3`.
    pub column: String,
    pub bound: f64,
    pub max_abs: f64,
    /// max and RMS of |value| after each window.
    pub after: Vec<WindowStat>,
    /// The last time |value| > bound, if any [s]: from then on it stayed in its band.
    pub last_exceeded: Option<f64>,
}

/// Range and final value of one signal column.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SignalSummary {
    pub column: String,
    pub min: f64,
    pub max: f64,
    /// The value at the last evaluation.
    pub end: f64,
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

/// The tool's orientation relative to the path frame, R̃ = SᵀR (docs/orientation.md), at every
/// step [rad]. Accumulated as cosines (a trace per step), turned into angles by `finish`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OrientationMetrics {
    /// max_t ∠(R̃(0)ᵀR̃(t)): how far the tool turned relative to the path frame.
    pub drift_max: f64,
    /// max_t ∠(R̃ R_0ᵀ), R_0 the orientation goal's (R̃(0) without one).
    pub error_max: f64,
    /// The same over t ≥ 1 s (null when the run ended before).
    pub error_max_after_1s: Option<f64>,
    /// With an axis goal: max ∠(R̃t, b) over t ≥ 1 s, t the tool axis, b its SF target.
    pub axis_angle_max_after_1s: Option<f64>,
    #[serde(skip)]
    cos_min: [f64; 4],
    #[serde(skip)]
    after_1s: bool,
}

impl OrientationMetrics {
    fn new() -> Self {
        OrientationMetrics {
            drift_max: 0.0,
            error_max: 0.0,
            error_max_after_1s: None,
            axis_angle_max_after_1s: None,
            cos_min: [1.0; 4],
            after_1s: false,
        }
    }

    /// One step at t: the cosines of the drift angle, the error angle and (NaN without an
    /// axis goal) the axis angle. Allocation-free.
    #[inline]
    pub fn add(&mut self, t: f64, cos_drift: f64, cos_error: f64, cos_axis: f64) {
        let c = &mut self.cos_min;
        c[0] = min_of(c[0], cos_drift);
        c[1] = min_of(c[1], cos_error);
        if t >= 1.0 {
            self.after_1s = true;
            c[2] = min_of(c[2], cos_error);
            c[3] = min_of(c[3], cos_axis);
        }
    }

    fn finish(&mut self, axis: bool) {
        let angle = |c: f64| c.clamp(-1.0, 1.0).acos();
        self.drift_max = angle(self.cos_min[0]);
        self.error_max = angle(self.cos_min[1]);
        self.error_max_after_1s = self.after_1s.then(|| angle(self.cos_min[2]));
        self.axis_angle_max_after_1s = (self.after_1s && axis).then(|| angle(self.cos_min[3]));
    }
}

/// What [`Metrics::add`] updates at every step, one flat array per quantity (struct of arrays:
/// each pass is a short loop over contiguous f64 that vectorizes, with no per-band indirection).
#[derive(Clone, Debug, Default, PartialEq)]
struct Accumulators {
    /// Index into the signal values of each band, its bound, running max |value|, last time
    /// above the bound (−∞: never).
    band_index: Vec<usize>,
    band_bound: Vec<f64>,
    band_max_abs: Vec<f64>,
    band_last_exceeded: Vec<f64>,
    /// Per span [WINDOWS[k], WINDOWS[k + 1]) and band (row-major, k × bands): max |value| and
    /// Σ value²; the span's sample count is `e_d_norm.after[k].samples` (the same samples).
    band_span_max: Vec<f64>,
    band_span_sum_sq: Vec<f64>,
    /// Running min and max of every signal column.
    sig_min: Vec<f64>,
    sig_max: Vec<f64>,
    /// Running min and max of u and of q, per joint.
    u_min: Vec<f64>,
    u_max: Vec<f64>,
    q_min: Vec<f64>,
    q_max: Vec<f64>,
}

/// Every metric of a run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Metrics {
    pub e_d_norm: PathErrorMetrics,
    /// One per bounded signal column of the controller.
    pub bands: Vec<BandMetrics>,
    /// One per signal column of the controller.
    pub signals: Vec<SignalSummary>,
    /// ∫‖u‖² dt over the run [N²·m²·s] (left rectangle rule on the steps).
    pub u_squared_integral: f64,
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
    /// The tool's orientation relative to the path frame.
    pub orientation: OrientationMetrics,
    /// The controller has an axis goal (set by the run).
    #[serde(skip)]
    pub axis_goal: bool,
    /// The per-step accumulators, flat arrays (`bands`, `signals`, `torque` and `joints` are
    /// filled from them by `finish`).
    #[serde(skip)]
    acc: Accumulators,

    #[serde(skip)]
    finished: bool,
}

impl Metrics {
    /// Empty metrics for an n-joint arm whose controller has `signals`, with the given limits.
    pub fn new(
        n: usize,
        signals: &[frenet_control::Signal],
        torque_limits: &[Option<f64>],
        torque_hard: &[Option<f64>],
        joint_limits: &[(Option<f64>, Option<f64>)],
    ) -> Self {
        let windows = || {
            WINDOWS
                .iter()
                .map(|&w| WindowStat::starting(w))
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
        let mut bands = Vec::new();
        let mut band_index = Vec::new();
        let mut summaries = Vec::new();
        let mut offset = 0;
        for s in signals {
            for (k, column) in s.columns(n).into_iter().enumerate() {
                if let Some(b) = &s.bound {
                    bands.push(BandMetrics {
                        column: column.clone(),
                        bound: b[k],
                        max_abs: 0.0,
                        after: windows(),
                        last_exceeded: None,
                    });
                    band_index.push(offset + k);
                }
                summaries.push(SignalSummary {
                    column,
                    min: f64::INFINITY,
                    max: f64::NEG_INFINITY,
                    end: f64::NAN,
                });
            }
            offset += s.width(n);
        }
        Metrics {
            e_d_norm: PathErrorMetrics {
                whole: WindowStat::starting(0.0),
                after: windows(),
                ..Default::default()
            },
            u_squared_integral: 0.0,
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
            orientation: OrientationMetrics::new(),
            axis_goal: false,
            acc: Accumulators {
                band_bound: bands.iter().map(|b| b.bound).collect(),
                band_max_abs: vec![0.0; bands.len()],
                band_last_exceeded: vec![f64::NEG_INFINITY; bands.len()],
                band_span_max: vec![0.0; WINDOWS.len() * bands.len()],
                band_span_sum_sq: vec![0.0; WINDOWS.len() * bands.len()],
                band_index,
                sig_min: vec![f64::INFINITY; summaries.len()],
                sig_max: vec![f64::NEG_INFINITY; summaries.len()],
                u_min: vec![f64::INFINITY; n],
                u_max: vec![f64::NEG_INFINITY; n],
                q_min: vec![f64::INFINITY; n],
                q_max: vec![f64::NEG_INFINITY; n],
            },
            bands,
            signals: summaries,
            finished: false,
        }
    }

    /// The summary of a signal column, if the controller has it.
    pub fn signal(&self, column: &str) -> Option<&SignalSummary> {
        self.signals.iter().find(|s| s.column == column)
    }

    /// The bands whose column starts with `prefix` (e.g. `e_q_dot`).
    pub fn bands_of<'a>(&'a self, prefix: &'a str) -> impl Iterator<Item = &'a BandMetrics> + 'a {
        self.bands.iter().filter(move |b| {
            b.column
                .strip_prefix(prefix)
                .is_some_and(|rest| rest.is_empty() || rest.bytes().all(|c| c.is_ascii_digit()))
        })
    }

    /// Turns the per-span sums into the "after t ≥ w" statistics and fills the RMS values;
    /// `last_signals` are the signal values of the last evaluation (each summary's `end`).
    /// Called once, at the end of a run (a second call changes nothing).
    pub fn finish(&mut self, last_signals: &[f64]) {
        if self.finished {
            return;
        }
        self.finished = true;
        let a = &self.acc;
        for (k, s) in self.signals.iter_mut().enumerate() {
            (s.min, s.max) = (a.sig_min[k], a.sig_max[k]);
            s.end = last_signals.get(k).copied().unwrap_or(f64::NAN);
        }
        for (i, r) in self.torque.iter_mut().enumerate() {
            (r.min, r.max) = (a.u_min[i], a.u_max[i]);
        }
        for (i, r) in self.joints.iter_mut().enumerate() {
            (r.min, r.max) = (a.q_min[i], a.q_max[i]);
        }
        let nb = self.bands.len();
        for (j, b) in self.bands.iter_mut().enumerate() {
            b.max_abs = a.band_max_abs[j];
            b.last_exceeded = Some(a.band_last_exceeded[j]).filter(|t| t.is_finite());
            for (k, w) in b.after.iter_mut().enumerate() {
                w.max_acc = a.band_span_max[k * nb + j];
                w.sum_sq = a.band_span_sum_sq[k * nb + j];
                w.samples = self.e_d_norm.after[k].samples;
            }
        }
        for r in self.torque.iter_mut().chain(self.joints.iter_mut()) {
            r.within = r.lower_limit.is_none_or(|lo| r.min >= lo)
                && r.upper_limit.is_none_or(|hi| r.max <= hi);
        }
        self.e_d_norm.whole.finish();
        self.orientation.finish(self.axis_goal);
        // While running, after[k] holds only the samples in [WINDOWS[k], WINDOWS[k + 1]): one
        // update per sample instead of one per window. The windows nest, so suffix sums give
        // the statistics over t ≥ WINDOWS[k].
        for after in std::iter::once(&mut self.e_d_norm.after)
            .chain(self.bands.iter_mut().map(|v| &mut v.after))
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

    /// Adds one evaluation at time t that holds for `dt` (0 for the last one). Allocation-free.
    ///
    /// # Panics
    /// If `signals`, `u` or `q` are shorter than the signal columns and joints given to
    /// [`Metrics::new`].
    pub fn add(
        &mut self,
        t: f64,
        dt: f64,
        e_d_norm: f64,
        signals: &[f64],
        u: &[f64],
        q: &[f64],
        sigma_min: f64,
    ) {
        // The paper's arm and law (7 joints, 3·7 + 2 signals, 8 bands) with lengths known at
        // compile time: the short loops unroll, with no remainder loops and bounds checks.
        // The same code, so the same results, as the general branch.
        if u.len() == 7 && q.len() == 7 && signals.len() == 23 && self.acc.band_index.len() == 8 {
            self.add_with_lengths(
                t,
                dt,
                e_d_norm,
                &signals[..23],
                &u[..7],
                &q[..7],
                sigma_min,
                8,
            );
        } else {
            let nb = self.acc.band_index.len();
            self.add_with_lengths(t, dt, e_d_norm, signals, u, q, sigma_min, nb);
        }
    }

    /// [`Metrics::add`] for `nb` bands (inlined into both of its branches).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn add_with_lengths(
        &mut self,
        t: f64,
        dt: f64,
        e_d_norm: f64,
        signals: &[f64],
        u: &[f64],
        q: &[f64],
        sigma_min: f64,
        nb: usize,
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
        let a = &mut self.acc;
        // One pass over the bands; within a span also its max and Σ value² (see `finish`).
        let k = span.unwrap_or(0);
        let (span_max, span_sq) = (
            &mut a.band_span_max[k * nb..(k + 1) * nb],
            &mut a.band_span_sum_sq[k * nb..(k + 1) * nb],
        );
        let (bound, max_abs, last) = (
            &a.band_bound[..nb],
            &mut a.band_max_abs[..nb],
            &mut a.band_last_exceeded[..nb],
        );
        let in_span = span.is_some();
        for (j, &i) in a.band_index[..nb].iter().enumerate() {
            let e = signals[i].abs();
            max_abs[j] = max_of(max_abs[j], e);
            last[j] = if e > bound[j] { t } else { last[j] };
            if in_span {
                span_max[j] = max_of(span_max[j], e);
                span_sq[j] += e * e;
            }
        }
        let (ns, n) = (signals.len(), u.len());
        min_max_into(&mut a.sig_min[..ns], &mut a.sig_max[..ns], signals);
        min_max_into(&mut a.u_min[..n], &mut a.u_max[..n], u);
        min_max_into(&mut a.q_min[..n], &mut a.q_max[..n], &q[..n]);
        self.u_squared_integral += u.iter().map(|x| x * x).sum::<f64>() * dt;
        if sigma_min < self.sigma_min {
            self.sigma_min = sigma_min;
            self.sigma_min_time = t;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use frenet_control::Signal;

    #[test]
    fn window_statistics_equal_a_direct_computation() {
        let signals = [Signal::new("e_q_dot", true, "rad/s", "").with_bound(vec![0.04])];
        let mut m = Metrics::new(1, &signals, &[Some(39.0)], &[Some(105.0)], &[(None, None)]);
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
            m.add(t, 1e-3, e, &[v], &[2.0], &[0.0], 1.0);
        }
        let last = [samples.last().unwrap().2];
        m.finish(&last);
        m.finish(&last);
        for (k, &from) in WINDOWS.iter().enumerate() {
            let sel: Vec<&(f64, f64, f64)> = samples.iter().filter(|s| s.0 >= from).collect();
            let max = sel.iter().map(|s| s.1).fold(0.0, f64::max);
            let rms = (sel.iter().map(|s| s.1 * s.1).sum::<f64>() / sel.len() as f64).sqrt();
            let w = m.e_d_norm.after[k];
            assert_eq!(w.from, from);
            assert_eq!(w.samples as usize, sel.len());
            assert_eq!(w.max, Some(max));
            assert!((w.rms.unwrap() - rms).abs() < 1e-15, "{:?} vs {rms}", w.rms);
            let vmax = sel.iter().map(|s| s.2.abs()).fold(0.0, f64::max);
            assert_eq!(m.bands[0].after[k].max, Some(vmax));
        }
        let whole = (samples.iter().map(|s| s.1 * s.1).sum::<f64>() / samples.len() as f64).sqrt();
        assert!((m.e_d_norm.whole.rms.unwrap() - whole).abs() < 1e-15);
        assert_eq!(
            m.bands[0].last_exceeded,
            Some(samples.iter().rev().find(|s| s.2.abs() > 0.04).unwrap().0)
        );
        assert_eq!(m.bands[0].column, "e_q_dot1");
        let s = m.signal("e_q_dot1").unwrap();
        assert_eq!(s.end, samples.last().unwrap().2);
        assert_eq!(s.max, 0.05);
        // ∫ 2² dt over 7001 steps of 1 ms.
        assert!((m.u_squared_integral - 4.0 * 7.001).abs() < 1e-9);
    }

    #[test]
    fn bands_of_adjacent_and_separated_columns_each_read_their_own() {
        // Two joints: a bounded per-joint signal, an unbounded one, then two bounded scalars
        // and a bounded per-joint one: each band reads its own column.
        let signals = [
            Signal::new("a", true, "1", "").with_bound(vec![0.5, 0.6]),
            Signal::new("b", true, "1", ""),
            Signal::new("c", false, "1", "").with_bound(vec![0.7]),
            Signal::new("d", false, "1", "").with_bound(vec![0.8]),
            Signal::new("e", true, "1", "").with_bound(vec![0.9, 1.0]),
        ];
        let none = [None, None];
        let mut m = Metrics::new(2, &signals, &none, &none, &[(None, None); 2]);
        let value = |t: f64, c: usize| (1.3 + 0.2 * c as f64) * ((c + 2) as f64 * t).sin();
        let times: Vec<f64> = (0..=3000).map(|i| i as f64 * 1e-3).collect();
        for &t in &times {
            let v: Vec<f64> = (0..8).map(|c| value(t, c)).collect();
            m.add(t, 1e-3, 0.0, &v, &[0.0; 2], &[0.0; 2], 1.0);
        }
        m.finish(&[0.0; 8]);
        let banded = [0, 1, 4, 5, 6, 7];
        let bounds = [0.5, 0.6, 0.7, 0.8, 0.9, 1.0];
        let names = ["a1", "a2", "c", "d", "e1", "e2"];
        assert_eq!(m.bands.len(), 6);
        for (j, b) in m.bands.iter().enumerate() {
            let c = banded[j];
            assert_eq!((b.column.as_str(), b.bound), (names[j], bounds[j]));
            let max = times.iter().map(|&t| value(t, c).abs()).fold(0.0, f64::max);
            let last = times.iter().rev().find(|&&t| value(t, c).abs() > bounds[j]);
            assert_eq!(b.max_abs, max, "{}", b.column);
            assert_eq!(b.last_exceeded, last.copied(), "{}", b.column);
            let after_1s = times.iter().filter(|&&t| t >= 1.0);
            let max_1s = after_1s.map(|&t| value(t, c).abs()).fold(0.0, f64::max);
            assert_eq!(b.after[1].max, Some(max_1s), "{}", b.column);
        }
    }

    #[test]
    fn the_paper_shaped_branch_equals_a_direct_computation() {
        // 7 joints, signals of widths 7 + 7 + 7 + 1 + 1 with 8 bounded columns: the branch of
        // `add` with lengths known at compile time.
        let n = 7;
        let band: Vec<f64> = (0..n).map(|i| 0.3 + 0.1 * i as f64).collect();
        let signals = [
            Signal::new("a", true, "1", ""),
            Signal::new("b", true, "1", "").with_bound(band),
            Signal::new("c", true, "1", ""),
            Signal::new("d", false, "1", "").with_bound(vec![0.6]),
            Signal::new("e", false, "1", ""),
        ];
        let none = vec![None; n];
        let mut m = Metrics::new(n, &signals, &none, &none, &vec![(None, None); n]);
        assert_eq!((m.signals.len(), m.bands.len()), (23, 8));
        // Column c of step t: signals 0..23, u 23..30, q 30..37.
        let value = |t: f64, c: usize| (0.5 + 0.05 * c as f64) * ((c + 1) as f64 * 1.3 * t).sin();
        let steps: Vec<f64> = (0..=2500).map(|i| i as f64 * 1e-3).collect();
        let row = |t: f64, at: usize, len: usize| -> Vec<f64> {
            (at..at + len).map(|c| value(t, c)).collect()
        };
        for &t in &steps {
            let (v, u, q) = (row(t, 0, 23), row(t, 23, n), row(t, 30, n));
            m.add(t, 1e-3, 0.01, &v, &u, &q, 1.0);
        }
        m.finish(&row(2.5, 0, 23));
        let min = |c: usize| {
            steps
                .iter()
                .map(|&t| value(t, c))
                .fold(f64::INFINITY, f64::min)
        };
        let max = |c: usize| {
            steps
                .iter()
                .map(|&t| value(t, c))
                .fold(f64::NEG_INFINITY, f64::max)
        };
        for (c, s) in m.signals.iter().enumerate() {
            assert_eq!((s.min, s.max), (min(c), max(c)), "{}", s.column);
        }
        for i in 0..n {
            assert_eq!(
                (m.torque[i].min, m.torque[i].max),
                (min(23 + i), max(23 + i))
            );
            assert_eq!(
                (m.joints[i].min, m.joints[i].max),
                (min(30 + i), max(30 + i))
            );
        }
        let banded: Vec<usize> = (7..14).chain([21]).collect();
        for (b, &c) in m.bands.iter().zip(&banded) {
            let abs = |t: f64| value(t, c).abs();
            assert_eq!(b.max_abs, steps.iter().map(|&t| abs(t)).fold(0.0, f64::max));
            let last = steps.iter().rev().find(|&&t| abs(t) > b.bound).copied();
            assert_eq!(b.last_exceeded, last, "{}", b.column);
        }
        let u2: f64 = steps
            .iter()
            .map(|&t| row(t, 23, n).iter().map(|x| x * x).sum::<f64>() * 1e-3)
            .sum();
        assert!((m.u_squared_integral - u2).abs() < 1e-12 * u2);
    }

    #[test]
    fn a_window_without_samples_is_null_not_zero() {
        let mut m = Metrics::new(1, &[], &[None], &[None], &[(None, None)]);
        m.add(0.0, 0.0, 0.01, &[], &[0.0], &[0.0], 1.0);
        m.finish(&[]);
        assert_eq!(m.e_d_norm.whole.max, Some(0.01));
        for w in &m.e_d_norm.after {
            assert_eq!((w.max, w.rms, w.samples), (None, None, 0));
        }
        let json = serde_json::to_value(m.e_d_norm.after[1]).unwrap();
        assert!(json["max"].is_null() && json["rms"].is_null(), "{json}");
    }
}
