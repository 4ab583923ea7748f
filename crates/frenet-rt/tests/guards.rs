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
    // The trip's row says so: nothing sent, the arm's hold; its q3 the NaN received.
    let row = noted_row(
        &r,
        "# no command sent (non-finite-state; no usable state, the arm's hold): ",
    );
    assert!(row[3].is_nan() && row[1].is_finite(), "{row:?}");
}

/// The one row written as a comment line starting with `prefix`, parsed (the tick's t first).
fn noted_row(r: &Run, prefix: &str) -> Vec<f64> {
    let noted: Vec<&str> = r.log.lines().filter(|l| l.starts_with(prefix)).collect();
    assert_eq!(noted.len(), 1, "{}", r.log);
    // Written as what happened, not as a non-finite row.
    assert!(!r.log.contains("# non-finite row"), "{}", r.log);
    let row = frenet_rt::log::commented_row(noted[0]).unwrap();
    let row: Vec<f64> = row.split(',').map(|v| v.parse().unwrap()).collect();
    assert!(
        (row[0] - r.outcome.trip.tick as f64 * T).abs() < 1e-9,
        "{row:?}"
    );
    row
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
    // Every tick overruns: the default 2 in a row trips.
    assert_eq!(r.outcome.trip.value, 2.0);
    assert!(r.outcome.timing.missed >= 2);
}

/// A stall of the machine in the loop's sleep: tick AT wakes 12.5 periods late. The 12 deadlines
/// it slept through are missed deadlines, counted at the wake-up, so `missed-deadlines` (2 in a
/// row) trips at that tick before the law ticks: the law never runs with the 13.5-period step
/// (it would advance its states over it, and on this stiff loop a held torque 13 ms long is
/// unstable, docs/realtime.md).
#[test]
fn a_stall_in_the_sleep_trips_missed_deadlines_before_the_law_ticks_with_it() {
    let r = run(
        0.2,
        AT,
        Sabotage::None,
        StateFault::SleepStall(12.5),
        |_| {},
    );
    check_stop(&r, StopReason::MissedDeadlines);
    let o = &r.outcome;
    assert_eq!(o.trip.tick, AT, "{}", o.trip);
    assert_eq!((o.trip.value, o.trip.limit), (12.0, 2.0));
    assert!(
        (o.trip.t - (AT as f64 + 12.5) * T).abs() < 1e-9,
        "{}",
        o.trip
    );
    assert_eq!(o.timing.missed, 12);
    let (h, rows) = rows(&r.log);
    let (ti, si) = (0, h.iter().position(|c| c == "stopping").unwrap());
    // The law's rows: ticks 0 … AT − 1, one period apart; the row of the late tick is the stop's.
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row[si] == 0.0, (k as u64) < AT, "row {k}");
        if k > 0 && k < AT as usize {
            assert!((row[ti] - rows[k - 1][ti] - T).abs() < 1e-9, "row {k}");
        }
    }
    assert!((rows[AT as usize][ti] - (AT as f64 + 12.5) * T).abs() < 1e-9);
}

/// A stall shorter than `missed_in_row` periods: its deadlines are counted missed, the law
/// ticks once with the longer step, the run goes on to its end. (With the default 2 in a row,
/// a wake-up 1.5 periods late; raised to 5, one 3.5 periods late.)
#[test]
fn a_short_stall_is_counted_and_the_run_goes_on() {
    for (stall, in_row) in [(1.5, 2), (3.5, 5)] {
        let r = run(
            0.2,
            AT,
            Sabotage::None,
            StateFault::SleepStall(stall),
            |g| g.missed_in_row = in_row,
        );
        check_stop(&r, StopReason::Completed);
        let skipped = stall.floor() as u64;
        assert_eq!(r.outcome.timing.missed, skipped);
        let (_, rows) = rows(&r.log);
        let step = rows[AT as usize][0] - rows[AT as usize - 1][0];
        assert!((step - (stall + 1.0) * T).abs() < 1e-9, "{step}");
        // Ticks run as the deadlines they woke at: 200 deadlines, `skipped` never ticked.
        assert_eq!(r.outcome.trip.tick, 200 - skipped);
    }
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
    // The trip's tick sent nothing (no fresh state for the stop): its row says that, with the
    // last packet's q, q̇ (finite) and u NaN (n = 7: u1 is column 15).
    let row = noted_row(
        &r,
        "# no command sent (stale-state; no usable state, the arm's hold): ",
    );
    assert!(row[1..15].iter().all(|v| v.is_finite()), "{row:?}");
    assert!(row[15..22].iter().all(|v| v.is_nan()), "{row:?}");
    assert_eq!(r.outcome.stop_ticks, 1);
}

#[test]
fn sequence_gap() {
    let r = run(0.2, AT, Sabotage::None, StateFault::SeqJump(20), |_| {});
    check_stop(&r, StopReason::SequenceGap);
    assert_eq!(r.outcome.trip.tick, AT);
    assert_eq!(r.outcome.trip.value, 20.0, "20 packets lost");
}

/// The same seq jump with the packets in between received (superseded before the loop read
/// them): nothing was lost, no `sequence-gap`.
#[test]
fn superseded_packets_are_not_a_gap() {
    let r = run(0.2, AT, Sabotage::None, StateFault::Superseded(20), |_| {});
    check_stop(&r, StopReason::Completed);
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
