//! The `sim` backend: the scenario's plant advancing in real time in its own thread, one
//! period per step at absolute deadlines, holding the newest command. Its state packets reach
//! the loop through [`FaultyLink`] (crate::faults): a fixed latency, uniform jitter, dropped
//! packets, late ones (delayed by `late_by`) and a stall, drawn from a seeded generator.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use frenet_sim::Scenario;

use crate::plant::PlantSim;
use crate::robot::{Robot, RobotState};

use crate::faults::FaultyLink;
pub use crate::faults::SimFaults;

#[derive(Debug)]
struct Shared {
    /// Whether a packet arrived, the newest by arrival, and the packets delivered newer than
    /// every one before.
    state: Mutex<(bool, RobotState, u64)>,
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
    received: u64,
    got: bool,
    thread: Option<JoinHandle<()>>,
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
            state: Mutex::new((true, first, 1)),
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
            received: 0,
            got: false,
            thread: Some(thread),
        })
    }
}

fn plant_thread(mut plant: PlantSim, sh: Arc<Shared>, period: f64, f: SimFaults) {
    let n = plant.n();
    let mut u = vec![0.0; n];
    let mut link = FaultyLink::new(n, period, f);
    let start = Instant::now();
    let mut k: u64 = 0;
    let mut newest = 1;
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
        link.send(now, |pkt| plant.packet(pkt));
        link.deliver(now, |p| {
            let mut s = sh.state.lock().unwrap_or_else(|p| p.into_inner());
            // The loop sees the newest packet by arrival; an older seq arriving late still
            // replaces it, as a real socket would deliver it (the loop ignores it by seq).
            s.1.copy_from(p);
            s.0 = true;
            if p.seq > newest {
                newest = p.seq;
                s.2 += 1;
            }
        });
    }
}

impl Robot for SimRobot {
    fn n(&self) -> usize {
        self.n
    }

    fn read(&mut self, state: &mut RobotState) -> bool {
        // Never wait for the arm's thread (were its CPU stalled while it holds the lock, the
        // loop would stall with it): busy, this tick sees no new packet.
        let s = match self.shared.state.try_lock() {
            Ok(s) => s,
            Err(std::sync::TryLockError::Poisoned(p)) => p.into_inner(),
            Err(std::sync::TryLockError::WouldBlock) => return self.got,
        };
        if s.0 && s.1.seq > state.seq {
            state.copy_from(&s.1);
        }
        self.received = s.2;
        self.got = s.0;
        s.0
    }

    fn received(&self) -> u64 {
        self.received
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
