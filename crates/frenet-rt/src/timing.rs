//! Per-tick timing of a live run, recorded into buffers reserved before the loop, and its
//! summary: the period jitter |Δwake − T|, the wake-up lateness, the tick latency (wake-up to
//! command sent), missed deadlines.

/// Samples of one tick.
#[derive(Clone, Debug, Default)]
pub struct TimingRecord {
    /// Wake-up times [s since the loop's start].
    pub wake: Vec<f64>,
    /// wake − deadline [s].
    pub late: Vec<f64>,
    /// Command sent − wake [s].
    pub latency: Vec<f64>,
    /// Ticks whose command went out after the next deadline (or deadlines skipped).
    pub missed: u64,
}

impl TimingRecord {
    pub fn with_capacity(ticks: usize) -> TimingRecord {
        TimingRecord {
            wake: Vec::with_capacity(ticks),
            late: Vec::with_capacity(ticks),
            latency: Vec::with_capacity(ticks),
            missed: 0,
        }
    }

    /// Records a tick while the reserved room lasts (never reallocates inside the loop).
    pub fn push(&mut self, wake: f64, late: f64, latency: f64) {
        if self.wake.len() < self.wake.capacity() {
            self.wake.push(wake);
            self.late.push(late);
            self.latency.push(latency);
        }
    }

    pub fn summary(&self, period: f64) -> TimingSummary {
        let jitter: Vec<f64> = self
            .wake
            .windows(2)
            .map(|w| (w[1] - w[0] - period).abs())
            .collect();
        TimingSummary {
            ticks: self.wake.len() as u64,
            missed: self.missed,
            period_jitter: Percentiles::of(&jitter),
            late: Percentiles::of(&self.late),
            latency: Percentiles::of(&self.latency),
        }
    }
}

/// p50 / p99 / max [s].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Percentiles {
    pub p50: f64,
    pub p99: f64,
    pub max: f64,
}

impl Percentiles {
    /// Nearest-rank percentiles; zeros for no samples.
    pub fn of(v: &[f64]) -> Percentiles {
        if v.is_empty() {
            return Percentiles::default();
        }
        let mut s = v.to_vec();
        s.sort_by(f64::total_cmp);
        let rank = |p: f64| s[((p * s.len() as f64).ceil() as usize).clamp(1, s.len()) - 1];
        Percentiles {
            p50: rank(0.5),
            p99: rank(0.99),
            max: s[s.len() - 1],
        }
    }
}

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TimingSummary {
    pub ticks: u64,
    pub missed: u64,
    pub period_jitter: Percentiles,
    pub late: Percentiles,
    pub latency: Percentiles,
}
