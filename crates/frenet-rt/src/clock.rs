//! Time for the loop: the monotonic clock of the machine, or a fake one for tests (its time
//! moves only when the loop sleeps to a deadline or a test adds compute time).

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

pub trait Clock: Send {
    /// Seconds since the clock's start.
    fn now(&self) -> f64;
    /// Sleeps until `t` (seconds since the start); returns at once if `t` has passed.
    fn sleep_until(&mut self, t: f64);
}

/// `std::time::Instant` (CLOCK_MONOTONIC on Linux); sleeps to absolute deadlines, so the
/// sleeping error does not accumulate over ticks.
#[derive(Debug)]
pub struct MonotonicClock {
    start: Instant,
}

impl MonotonicClock {
    pub fn new() -> MonotonicClock {
        MonotonicClock {
            start: Instant::now(),
        }
    }
}

impl Default for MonotonicClock {
    fn default() -> Self {
        MonotonicClock::new()
    }
}

impl Clock for MonotonicClock {
    fn now(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }

    fn sleep_until(&mut self, t: f64) {
        let wait = t - self.now();
        if wait > 0.0 {
            std::thread::sleep(Duration::from_secs_f64(wait));
        }
    }
}

/// A clock shared between the loop and a test's backend: `sleep_until` jumps to the deadline,
/// [`FakeClock::spend`] adds time (a slow tick, to miss deadlines on purpose).
#[derive(Clone, Debug, Default)]
pub struct FakeClock {
    bits: Arc<AtomicU64>,
}

impl FakeClock {
    pub fn new() -> FakeClock {
        FakeClock::default()
    }

    /// Moves the time on by `dt` [s].
    pub fn spend(&self, dt: f64) {
        let t = self.now() + dt;
        self.bits.store(t.to_bits(), Ordering::Relaxed);
    }
}

impl Clock for FakeClock {
    fn now(&self) -> f64 {
        f64::from_bits(self.bits.load(Ordering::Relaxed))
    }

    fn sleep_until(&mut self, t: f64) {
        if t > self.now() {
            self.bits.store(t.to_bits(), Ordering::Relaxed);
        }
    }
}
