//! The `sim` backend in real time (short runs): packets arrive through the injected faults,
//! and a backend that stops sending trips `stale-state`. The deadline guards are loosened: the
//! machine running the tests is shared, and what is tested here is the backend.

use std::sync::atomic::AtomicBool;

use frenet_rt::log::log_channel;
use frenet_rt::sim::{SimFaults, SimRobot};
use frenet_rt::{
    GuardConfig, LiveOutcome, LiveSettings, MonotonicClock, StopReason, log_columns, run_live,
};
use frenet_sim::{DrivenController, Scenario};

fn live(duration: f64, faults: SimFaults) -> LiveOutcome {
    let f = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/paper-experiment-like.toml");
    let sc = Scenario::from_file(&f).unwrap();
    let mut ctrl = DrivenController::from_scenario(&sc);
    let mut robot = SimRobot::start(&sc, 1e-3, faults, None).unwrap();
    let mut guards = GuardConfig::for_model(sc.model(), None);
    guards.missed_in_row = u32::MAX;
    guards.missed_in_window = u32::MAX;
    // A stall of 0.1 s of this machine is not a fault of the backend.
    guards.max_seq_gap = 100;
    guards.stale_periods = 100;
    // Nor is the torque step after one: the law ticks once over the stall and u jumps (a fresh
    // CI clone on 2 loaded cores tripped 12 819 against 10 000 N·m/s at 0.106 s). The rate
    // guard is tested by fault injection in tests/guards.rs and the live CLI tests.
    guards.torque_rate.iter_mut().for_each(|r| *r = 1e6);
    let set = LiveSettings {
        period: 1e-3,
        duration,
        guards,
    };
    let (mut q, w) = log_channel(std::io::sink(), &log_columns(&ctrl), 4096).unwrap();
    let stop = AtomicBool::new(false);
    let o = run_live(
        &mut robot,
        &mut MonotonicClock::new(),
        &mut ctrl,
        &set,
        &mut q,
        &stop,
    );
    drop(q);
    w.finish("").unwrap();
    o
}

#[test]
fn latency_jitter_drops_and_late_packets_are_ridden_through() {
    let o = live(
        0.3,
        SimFaults {
            latency: 3e-4,
            jitter: 2e-4,
            drop: 0.05,
            late: 0.02,
            late_by: 3e-3,
            seed: 7,
            ..SimFaults::default()
        },
    );
    assert_eq!(o.reason, StopReason::Completed, "{}", o.trip);
}

#[test]
fn a_silent_arm_trips_stale_state() {
    let o = live(
        0.3,
        SimFaults {
            drop: 1.0,
            ..SimFaults::default()
        },
    );
    // Its first packet (before the thread starts) is all the loop ever gets.
    assert_eq!(o.reason, StopReason::StaleState, "{}", o.trip);
}
