//! A live run on the lockstep plant and a fake clock, with faults injected into the state, the
//! law's output and the timing.
#![allow(dead_code)]

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use frenet_control::{ControlInput, ControlOutput, Controller, Signal};
use frenet_rt::lockstep::LockstepSim;
use frenet_rt::log::log_channel;
use frenet_rt::{
    FakeClock, GuardConfig, LiveOutcome, LiveSettings, Robot, RobotState, log_columns, run_live,
};
use frenet_sim::{DrivenController, Scenario};

pub const T: f64 = 1e-3;

pub fn scenario() -> Scenario {
    let f = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/paper-experiment-like.toml");
    Scenario::from_file(&f).expect("the shipped scenario loads")
}

/// What to do to the law's output at a tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sabotage {
    None,
    NanU,
    ScaleU(f64),
    AddU(f64),
    /// K̇ set to this (K jumps at the next advance).
    KDot(f64),
}

/// The scenario's law, sabotaged from tick `at` on.
#[derive(Debug)]
pub struct Saboteur {
    pub inner: Box<dyn Controller>,
    pub at: u64,
    pub k: u64,
    pub what: Sabotage,
}

impl Controller for Saboteur {
    fn name(&self) -> &str {
        self.inner.name()
    }
    fn joints(&self) -> usize {
        self.inner.joints()
    }
    fn needs(&self) -> frenet_control::Needs {
        self.inner.needs()
    }
    fn state_names(&self) -> Vec<String> {
        self.inner.state_names()
    }
    fn initial_states(&self, s: &mut [f64]) {
        self.inner.initial_states(s)
    }
    fn signals(&self) -> Vec<Signal> {
        self.inner.signals()
    }
    fn tick(&mut self, input: &ControlInput<'_>, out: &mut ControlOutput) {
        self.inner.tick(input, out);
        if self.k >= self.at {
            match self.what {
                Sabotage::None => {}
                Sabotage::NanU => out.u[3] = f64::NAN,
                Sabotage::ScaleU(f) => out.u *= f,
                Sabotage::AddU(d) => out.u[1] += d,
                Sabotage::KDot(v) => {
                    let i = out.state_dot.len() - 1;
                    out.state_dot[i] = v;
                }
            }
        }
        self.k += 1;
    }
    fn advance(
        &mut self,
        out: &ControlOutput,
        states: &mut [f64],
        dt: f64,
        q_dot_end: Option<&[f64]>,
    ) {
        self.inner.advance(out, states, dt, q_dot_end)
    }
}

/// A state fault from tick `at` on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StateFault {
    None,
    NanQ,
    /// q_i set to this.
    SetQ(usize, f64),
    AddQ(usize, f64),
    SetQDot(usize, f64),
    /// The state stops updating.
    Freeze,
    /// seq jumps by this (the packets in between lost).
    SeqJump(u64),
    /// seq jumps by this, the packets in between received but superseded before the loop read
    /// them (as when the loop sleeps through them).
    Superseded(u64),
    /// Each tick from `at` costs this much time (in periods) …
    Slow(f64),
    /// … or every `every`-th tick does.
    SlowEvery(u64, f64),
    /// SIGINT at `at`.
    Interrupt,
    /// The wake-up of tick `at` comes this many periods late (the machine stalled in the
    /// loop's sleep: the command before it went out on time).
    SleepStall(f64),
}

/// The fake clock, stalled once by `stall` [s] in the sleep to the deadline `at` [s].
pub struct StallingClock {
    pub inner: FakeClock,
    pub at: f64,
    pub stall: f64,
}

impl frenet_rt::Clock for StallingClock {
    fn now(&self) -> f64 {
        self.inner.now()
    }
    fn sleep_until(&mut self, t: f64) {
        self.inner.sleep_until(t);
        if self.stall > 0.0 && t >= self.at - 1e-12 {
            self.inner.spend(self.stall);
            self.stall = 0.0;
        }
    }
}

pub struct Faulty {
    pub inner: LockstepSim,
    pub clock: FakeClock,
    pub fault: StateFault,
    pub at: u64,
    pub reads: u64,
    pub frozen: Option<RobotState>,
    /// Every command sent, in order, and whether it came after hold().
    pub sent: Vec<Vec<f64>>,
    pub held: bool,
    pub sent_after_hold: u64,
    pub stop: Arc<AtomicBool>,
}

impl Robot for Faulty {
    fn n(&self) -> usize {
        self.inner.n()
    }
    fn read(&mut self, st: &mut RobotState) -> bool {
        let k = self.reads;
        self.reads += 1;
        let on = k >= self.at;
        if let (true, StateFault::Freeze) = (on, self.fault) {
            if self.frozen.is_none() {
                let mut f = RobotState::new(self.n());
                self.inner.read(&mut f);
                self.frozen = Some(f);
            }
            st.copy_from(self.frozen.as_ref().unwrap());
            return true;
        }
        self.inner.read(st);
        if on {
            match self.fault {
                StateFault::NanQ => st.q[2] = f64::NAN,
                StateFault::SetQ(i, v) => st.q[i] = v,
                StateFault::AddQ(i, v) => st.q[i] += v,
                StateFault::SetQDot(i, v) => st.q_dot[i] = v,
                StateFault::SeqJump(d) | StateFault::Superseded(d) => st.seq += d,
                StateFault::Interrupt => {
                    self.stop.store(true, std::sync::atomic::Ordering::Relaxed)
                }
                _ => {}
            }
        }
        true
    }
    fn received(&self) -> u64 {
        // A jump of seq made here is packets lost, not received, unless superseded.
        match self.fault {
            StateFault::Superseded(d) if self.reads > self.at => self.inner.received() + d,
            _ => self.inner.received(),
        }
    }
    fn send(&mut self, seq: u64, u: &[f64]) {
        if self.held {
            self.sent_after_hold += 1;
        }
        self.sent.push(u.to_vec());
        let k = self.reads - 1;
        match self.fault {
            StateFault::Slow(p) if k >= self.at && !self.stop_started() => self.clock.spend(p * T),
            StateFault::SlowEvery(e, p) if k.is_multiple_of(e) && !self.stop_started() => {
                self.clock.spend(p * T)
            }
            _ => {}
        }
        self.inner.send(seq, u);
    }
    fn hold(&mut self) {
        self.held = true;
        self.inner.hold();
    }
}

impl Faulty {
    fn stop_started(&self) -> bool {
        false
    }
}

pub struct Run {
    pub outcome: LiveOutcome,
    pub log: String,
    pub robot: Faulty,
    pub guards: GuardConfig,
}

pub fn guards_for(sc: &Scenario) -> GuardConfig {
    GuardConfig::for_model(sc.model(), None)
}

/// A `duration`-second run with `sab` on the law and `fault` on the state from tick `at`.
pub fn run(
    duration: f64,
    at: u64,
    sab: Sabotage,
    fault: StateFault,
    edit: impl FnOnce(&mut GuardConfig),
) -> Run {
    run_with_sink(duration, at, sab, fault, edit, 4096, |_| {})
}

pub fn run_with_sink(
    duration: f64,
    at: u64,
    sab: Sabotage,
    fault: StateFault,
    edit: impl FnOnce(&mut GuardConfig),
    capacity: usize,
    slow_writer: fn(usize),
) -> Run {
    let sc = scenario();
    let law = Box::new(Saboteur {
        inner: sc.controller(),
        at,
        k: 0,
        what: sab,
    });
    let mut ctrl = DrivenController::new(
        sc.model().clone(),
        sc.built_path().clone(),
        law,
        sc.q0(),
        sc.q_dot0(),
        sc.duration(),
    );
    let clock = FakeClock::new();
    let stop = Arc::new(AtomicBool::new(false));
    let mut robot = Faulty {
        inner: LockstepSim::new(&sc, T),
        clock: clock.clone(),
        fault,
        at,
        reads: 0,
        frozen: None,
        sent: Vec::new(),
        held: false,
        sent_after_hold: 0,
        stop: stop.clone(),
    };
    let mut guards = guards_for(&sc);
    edit(&mut guards);
    let set = LiveSettings {
        period: T,
        duration,
        guards: guards.clone(),
    };
    let cols = log_columns(&ctrl);
    let (mut q, w) = log_channel(SlowSink(Vec::new(), slow_writer, 0), &cols, capacity).unwrap();
    let mut clk = StallingClock {
        inner: clock.clone(),
        at: at as f64 * T,
        stall: match fault {
            StateFault::SleepStall(p) => p * T,
            _ => 0.0,
        },
    };
    let outcome = run_live(&mut robot, &mut clk, &mut ctrl, &set, &mut q, &stop);
    drop(q);
    let out = w.finish("# end\n").unwrap();
    Run {
        outcome,
        log: String::from_utf8(out.0).unwrap(),
        robot,
        guards,
    }
}

pub struct SlowSink(pub Vec<u8>, pub fn(usize), pub usize);

impl std::io::Write for SlowSink {
    fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
        if b == b"\n" {
            self.2 += 1;
            (self.1)(self.2);
        }
        self.0.extend_from_slice(b);
        Ok(b.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// The log's rows (the rows written as comment lines included, NaN parsed).
pub fn rows(log: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = log.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut rows = Vec::new();
    for l in lines {
        let l = match frenet_rt::log::commented_row(l) {
            Some(r) => r,
            None if l.starts_with('#') => continue,
            None => l,
        };
        rows.push(l.split(',').map(|v| v.parse::<f64>().unwrap()).collect());
    }
    (header, rows)
}

/// The checks every guard test makes: the named stop; every tick up to the trip in the log,
/// in order, at its time; no command after the trip above the torque limit or the rate limit;
/// the arm handed to its hold, never a bare zero torque; nothing sent after the hold.
pub fn check_stop(r: &Run, reason: frenet_rt::StopReason) {
    let o = &r.outcome;
    assert_eq!(o.reason, reason, "{}", o.trip);
    let (h, rows) = rows(&r.log);
    let ti = h.iter().position(|c| c == "t").unwrap();
    let si = h.iter().position(|c| c == "stopping").unwrap();
    assert_eq!(rows.len() as u64, o.ticks, "one row per tick");
    for (k, row) in rows.iter().enumerate().take(o.trip.tick as usize + 1) {
        assert!(
            (row[ti] - k as f64 * T).abs() < 1e-9 || k > 0 && row[ti] > rows[k - 1][ti],
            "row {k} t {}",
            row[ti]
        );
        assert_eq!(
            row[si] != 0.0,
            k as u64 >= o.trip.tick,
            "row {k}: stopping flag"
        );
    }
    let g = &r.guards;
    let n = g.torque_limit.len();
    for (j, u) in r.robot.sent.iter().enumerate() {
        for i in 0..n {
            assert!(
                u[i].is_finite() && u[i].abs() <= g.torque_limit[i] * (1.0 + 1e-12),
                "command {j} joint {i}: {}",
                u[i]
            );
            if j > 0 {
                let du = (u[i] - r.robot.sent[j - 1][i]).abs();
                assert!(
                    du <= g.torque_rate[i] * T * (1.0 + 1e-9),
                    "command {j} joint {i}: Δu {du}"
                );
            }
        }
    }
    assert!(r.robot.held, "handed to the arm's hold");
    assert_eq!(r.robot.sent_after_hold, 0);
    if let Some(last) = r.robot.sent.last() {
        assert!(
            last.iter().any(|v| *v != 0.0),
            "the last command is not a bare zero torque"
        );
    }
}
