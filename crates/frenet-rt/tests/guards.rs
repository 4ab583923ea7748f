//! Every guard tripped by fault injection on the lockstep plant with a fake clock (fast: the
//! real-time part is not what is tested here). See common::check_stop for what each checks.

mod common;

use common::*;
use frenet_rt::{StopReason, TorqueLimitMode};

const AT: u64 = 50;

#[test]
fn an_unfaulted_run_completes_and_comes_to_rest() {
    let r = run(0.2, AT, Sabotage::None, StateFault::None, |_| {});
    check_stop(&r, StopReason::Completed);
    assert_eq!(r.outcome.trip.tick, 200);
    assert!(r.outcome.came_to_rest, "{:?}", r.outcome);
}

#[test]
fn non_finite_state() {
    let r = run(0.2, AT, Sabotage::None, StateFault::NanQ, |_| {});
    check_stop(&r, StopReason::NonFiniteState);
    assert_eq!(r.outcome.trip.tick, AT);
    // No usable state: the hold at once, no stop torque.
    assert_eq!(r.outcome.stop_ticks, 1);
    assert_eq!(r.robot.sent.len() as u64, AT);
}

#[test]
fn non_finite_command() {
    let r = run(0.2, AT, Sabotage::NanU, StateFault::None, |_| {});
    check_stop(&r, StopReason::NonFiniteCommand);
    assert_eq!(r.outcome.trip.tick, AT);
    assert_eq!(r.outcome.trip.joint, Some(3));
}

#[test]
fn torque_limit_stop() {
    let r = run(0.2, AT, Sabotage::ScaleU(100.0), StateFault::None, |g| {
        g.torque_mode = TorqueLimitMode::Stop
    });
    check_stop(&r, StopReason::TorqueLimit);
    assert_eq!(r.outcome.trip.tick, AT);
}

#[test]
fn torque_limit_clamp() {
    // Rate limit off: the clamped command is sent and the run goes on.
    let r = run(0.1, AT, Sabotage::ScaleU(100.0), StateFault::None, |g| {
        g.torque_rate.fill(f64::INFINITY);
        g.e_d_max = f64::INFINITY;
        g.q_dot_limit.fill(f64::INFINITY);
        g.q_margin = f64::NEG_INFINITY;
    });
    let clamped = r.robot.sent[AT as usize..]
        .iter()
        .filter(|u| {
            u.iter()
                .zip(&r.guards.torque_limit)
                .any(|(v, l)| v.abs() == *l)
        })
        .count();
    assert!(clamped > 0, "some commands sit on the limit");
    check_stop(&r, StopReason::Completed);
}

#[test]
fn torque_rate() {
    let r = run(0.2, AT, Sabotage::AddU(25.0), StateFault::None, |_| {});
    check_stop(&r, StopReason::TorqueRate);
    assert_eq!(r.outcome.trip.tick, AT);
    assert_eq!(r.outcome.trip.joint, Some(1));
}

#[test]
fn joint_position_margin() {
    let sc = scenario();
    let upper = sc.model().joints()[1].upper.unwrap();
    let r = run(
        0.2,
        AT,
        Sabotage::None,
        StateFault::SetQ(1, upper - 0.01),
        |_| {},
    );
    check_stop(&r, StopReason::JointPosition);
    assert_eq!(r.outcome.trip.joint, Some(1));
}

#[test]
fn joint_velocity() {
    let r = run(
        0.2,
        AT,
        Sabotage::None,
        StateFault::SetQDot(0, 10.0),
        |_| {},
    );
    check_stop(&r, StopReason::JointVelocity);
    assert_eq!(r.outcome.trip.tick, AT);
}

#[test]
fn path_error_bound() {
    let r = run(0.2, AT, Sabotage::None, StateFault::AddQ(0, 0.2), |_| {});
    check_stop(&r, StopReason::PathError);
    assert_eq!(r.outcome.trip.tick, AT);
    assert!(r.outcome.trip.value > 0.05);
}

#[test]
fn gain_k_above_k_max() {
    let r = run(0.2, AT, Sabotage::KDot(1e6), StateFault::None, |_| {});
    check_stop(&r, StopReason::GainK);
    // K̇ of tick AT reaches K at the advance before tick AT + 1.
    assert_eq!(r.outcome.trip.tick, AT + 1);
}

#[test]
fn missed_deadlines_in_a_row() {
    let r = run(0.3, AT, Sabotage::None, StateFault::Slow(1.5), |_| {});
    check_stop(&r, StopReason::MissedDeadlines);
    assert!(r.outcome.timing.missed >= 5);
}

#[test]
fn missed_deadlines_in_a_window() {
    let r = run(
        0.5,
        0,
        Sabotage::None,
        StateFault::SlowEvery(10, 1.5),
        |g| {
            g.missed_in_window = 10;
            g.missed_window = 200;
        },
    );
    check_stop(&r, StopReason::MissedDeadlines);
    assert!(r.outcome.trip.tick < 150, "{}", r.outcome.trip);
}

#[test]
fn stale_state() {
    let r = run(0.2, AT, Sabotage::None, StateFault::Freeze, |_| {});
    check_stop(&r, StopReason::StaleState);
    // The packet of tick AT is new; 20 stale ones follow.
    assert_eq!(r.outcome.trip.tick, AT + 20);
}

#[test]
fn sequence_gap() {
    let r = run(0.2, AT, Sabotage::None, StateFault::SeqJump(20), |_| {});
    check_stop(&r, StopReason::SequenceGap);
    assert_eq!(r.outcome.trip.tick, AT);
}

#[test]
fn interrupted_stops_and_loses_nothing() {
    let r = run(0.2, AT, Sabotage::None, StateFault::Interrupt, |_| {});
    check_stop(&r, StopReason::Interrupted);
    assert!(r.outcome.came_to_rest);
}

#[test]
fn a_full_log_queue_trips_log_overflow_with_every_earlier_row_written() {
    // A writer that stalls 20 ms on its 10th row; the loop (fake clock) fills 8 rows at once.
    let r = run_with_sink(
        0.2,
        AT,
        Sabotage::None,
        StateFault::None,
        |_| {},
        8,
        |row| {
            if row == 10 {
                std::thread::sleep(std::time::Duration::from_millis(200));
            }
        },
    );
    let o = &r.outcome;
    assert_eq!(o.reason, StopReason::LogOverflow, "{}", o.trip);
    assert!(o.log_dropped >= 1);
    let (h, rows) = rows(&r.log);
    let ti = h.iter().position(|c| c == "t").unwrap();
    // Rows of ticks 0 … trip − 1 are all there, in order; the tick that found no room is not.
    for k in 0..o.trip.tick as usize - 1 {
        assert!((rows[k][ti] - k as f64 * T).abs() < 1e-12, "row {k}");
    }
    assert_eq!(rows.len() as u64 + o.log_dropped, o.ticks);
    assert!(r.robot.held);
}
