//! The `sim` backend: the scenario's plant advancing in real time in its own thread, one
//! period per step at absolute deadlines, holding the newest command. Its state packets reach
//! the loop through an injected channel: a fixed latency, uniform jitter, dropped packets and
//! late ones (delayed by `late_by`), each drawn from a seeded generator.

use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use frenet_sim::Scenario;

use crate::plant::PlantSim;
use crate::robot::{Robot, RobotState};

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
}

#[derive(Debug)]
struct Shared {
    state: Mutex<(bool, RobotState)>,
    command: Mutex<Vec<f64>>,
    /// Set by the first command: until then the arm is in its own hold (nothing moves).
    commanded: AtomicBool,
    hold: AtomicBool,
    quit: AtomicBool,
}

/// The plant in its own thread.
#[derive(Debug)]
pub struct SimRobot {
    shared: Arc<Shared>,
    n: usize,
    thread: Option<JoinHandle<()>>,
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

impl SimRobot {
    /// Starts the plant of `sc` stepping every `period` seconds; with `realtime_cpu`, its
    /// thread asks for SCHED_FIFO (below the loop's priority) pinned to that CPU, as the arm's
    /// own controller would have its own processor.
    pub fn start(
        sc: &Scenario,
        period: f64,
        faults: SimFaults,
        realtime_cpu: Option<usize>,
    ) -> std::io::Result<SimRobot> {
        let mut plant = PlantSim::from_scenario(sc);
        let n = plant.n();
        let mut first = RobotState::new(n);
        plant.packet(&mut first);
        let shared = Arc::new(Shared {
            state: Mutex::new((true, first)),
            command: Mutex::new(vec![0.0; n]),
            commanded: AtomicBool::new(false),
            hold: AtomicBool::new(false),
            quit: AtomicBool::new(false),
        });
        let sh = shared.clone();
        let thread = std::thread::Builder::new()
            .name("frenet-sim-arm".into())
            .spawn(move || {
                if let Some(cpu) = realtime_cpu {
                    // What it gets is not required: the loop's report is the one that counts.
                    let _ = crate::realtime::enter_realtime(70, cpu);
                }
                plant_thread(plant, sh, period, faults)
            })?;
        Ok(SimRobot {
            shared,
            n,
            thread: Some(thread),
        })
    }
}

fn plant_thread(mut plant: PlantSim, sh: Arc<Shared>, period: f64, f: SimFaults) {
    let n = plant.n();
    let mut rng = f.seed ^ 0x5EED;
    let mut u = vec![0.0; n];
    // Packets in flight: (release time, packet), bounded by a second of packets.
    let cap = ((1.0 + f.latency + f.jitter + f.late_by) / period).ceil() as usize + 4;
    let mut flight: VecDeque<(f64, RobotState)> = VecDeque::with_capacity(cap);
    let mut spare: Vec<RobotState> = (0..cap).map(|_| RobotState::new(n)).collect();
    let start = Instant::now();
    let mut k: u64 = 0;
    while !sh.quit.load(Ordering::Relaxed) {
        let deadline = start + Duration::from_secs_f64((k + 1) as f64 * period);
        if let Some(wait) = deadline.checked_duration_since(Instant::now()) {
            std::thread::sleep(wait);
        }
        // Woken m periods late (this thread shares the machine): the plant advances the m
        // periods and sends one packet, as an arm whose clock runs on would; no burst of
        // stale packets.
        let now_k = ((start.elapsed().as_secs_f64() / period).floor() as u64).max(k + 1);
        if sh.hold.load(Ordering::Relaxed) && !plant.is_held() {
            plant.hold();
        }
        let commanded = sh.commanded.load(Ordering::Acquire);
        if commanded {
            u.copy_from_slice(&sh.command.lock().unwrap_or_else(|p| p.into_inner()));
        }
        for _ in k..now_k {
            if commanded {
                plant.step(&u, period);
            } else {
                plant.idle(period);
            }
        }
        k = now_k;
        let now = start.elapsed().as_secs_f64();
        let mut pkt = spare.pop().unwrap_or_else(|| RobotState::new(n));
        plant.packet(&mut pkt);
        let dropped = uniform(&mut rng) < f.drop;
        let mut delay = f.latency + f.jitter * uniform(&mut rng);
        if uniform(&mut rng) < f.late {
            delay += f.late_by;
        }
        if dropped || flight.len() >= cap {
            spare.push(pkt);
        } else {
            // Kept sorted by release time: a late packet is overtaken by newer ones.
            let at = now + delay;
            let i = flight.partition_point(|(r, _)| *r <= at);
            flight.insert(i, (at, pkt));
        }
        while flight.front().is_some_and(|(r, _)| *r <= now) {
            let (_, p) = flight.pop_front().expect("checked");
            {
                let mut s = sh.state.lock().unwrap_or_else(|p| p.into_inner());
                // The loop sees the newest packet by arrival; an older seq arriving late still
                // replaces it, as a real socket would deliver it (the loop ignores it by seq).
                s.1.copy_from(&p);
                s.0 = true;
            }
            spare.push(p);
        }
    }
}

impl Robot for SimRobot {
    fn n(&self) -> usize {
        self.n
    }

    fn read(&mut self, state: &mut RobotState) -> bool {
        let s = self.shared.state.lock().unwrap_or_else(|p| p.into_inner());
        if s.0 && s.1.seq > state.seq {
            state.copy_from(&s.1);
        }
        s.0
    }

    fn send(&mut self, _seq: u64, u: &[f64]) {
        self.shared
            .command
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .copy_from_slice(u);
        self.shared.commanded.store(true, Ordering::Release);
    }

    fn hold(&mut self) {
        self.shared.hold.store(true, Ordering::Relaxed);
    }
}

impl Drop for SimRobot {
    fn drop(&mut self) {
        self.shared.quit.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}
