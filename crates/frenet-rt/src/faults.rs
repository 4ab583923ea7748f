//! The faults injected into the arm's state packets, shared by the `sim` backend (in this
//! process) and `frenet arm-sim --udp` (in another): a fixed latency, uniform jitter, dropped
//! packets, late ones (overtaken by newer packets) and one stall (no packet at all for a
//! while), each random draw from a seeded generator.

use std::collections::VecDeque;

use crate::robot::RobotState;

/// Faults injected into the state packets.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SimFaults {
    /// Every packet's delay [s].
    pub latency: f64,
    /// Plus a uniform delay in [0, jitter] [s].
    pub jitter: f64,
    /// Probability that a packet is lost.
    pub drop: f64,
    /// Probability that a packet is late by `late_by` more [s] (it then arrives after newer
    /// ones, and the loop ignores it as out of order).
    pub late: f64,
    pub late_by: f64,
    pub seed: u64,
    /// Every packet made in [stall_at, stall_at + stall) is lost [s, on the arm's clock of
    /// [`FaultyLink::send`]]; `stall = 0`: none.
    pub stall_at: f64,
    pub stall: f64,
}

/// splitmix64: a small seeded generator for the fault draws (not for anything else).
fn uniform(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
}

/// The packets in flight between the arm and the loop, through the faults. Its buffers are
/// allocated up front (the packets in flight are bounded by a second of packets plus the
/// delays): sending and delivering allocate nothing.
#[derive(Debug)]
pub struct FaultyLink {
    f: SimFaults,
    n: usize,
    rng: u64,
    cap: usize,
    flight: VecDeque<(f64, RobotState)>,
    spare: Vec<RobotState>,
}

impl FaultyLink {
    /// A link for states of `n` joints made every `period` seconds.
    pub fn new(n: usize, period: f64, f: SimFaults) -> FaultyLink {
        let cap = ((1.0 + f.latency + f.jitter + f.late_by) / period).ceil() as usize + 4;
        FaultyLink {
            f,
            n,
            rng: f.seed ^ 0x5EED,
            cap,
            flight: VecDeque::with_capacity(cap),
            spare: (0..cap).map(|_| RobotState::new(n)).collect(),
        }
    }

    /// Sends the packet `fill` writes, made at `now` [s], through the faults.
    pub fn send(&mut self, now: f64, fill: impl FnOnce(&mut RobotState)) {
        let n = self.n;
        let mut pkt = self.spare.pop().unwrap_or_else(|| RobotState::new(n));
        fill(&mut pkt);
        let f = &self.f;
        // The draws are made for every packet, so that a stall does not shift the others'.
        let dropped = uniform(&mut self.rng) < f.drop;
        let mut delay = f.latency + f.jitter * uniform(&mut self.rng);
        if uniform(&mut self.rng) < f.late {
            delay += f.late_by;
        }
        let stalled = f.stall > 0.0 && now >= f.stall_at && now < f.stall_at + f.stall;
        if dropped || stalled || self.flight.len() >= self.cap {
            self.spare.push(pkt);
        } else {
            // Kept sorted by release time: a late packet is overtaken by newer ones.
            let at = now + delay;
            let i = self.flight.partition_point(|(r, _)| *r <= at);
            self.flight.insert(i, (at, pkt));
        }
    }

    /// Delivers, oldest release first, every packet due at `now` [s].
    pub fn deliver(&mut self, now: f64, mut to: impl FnMut(&RobotState)) {
        while self.flight.front().is_some_and(|(r, _)| *r <= now) {
            let (_, p) = self.flight.pop_front().expect("checked");
            to(&p);
            self.spare.push(p);
        }
    }
}

/// Refuses a fault out of range, naming the `frenet live` / `frenet arm-sim` flag.
pub fn validate(f: &SimFaults) -> Result<(), String> {
    for (name, v, max) in [
        ("latency", f.latency, 1.0),
        ("jitter", f.jitter, 1.0),
        ("drop", f.drop, 1.0),
        ("late", f.late, 1.0),
        ("late-by", f.late_by, 1.0),
        ("stall-at", f.stall_at, 1e6),
        ("stall-for", f.stall, 60.0),
    ] {
        if !(v.is_finite() && (0.0..=max).contains(&v)) {
            return Err(format!(
                "--{name}: expected a number in [0, {max}], found {v}"
            ));
        }
    }
    Ok(())
}
