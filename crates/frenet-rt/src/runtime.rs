//! The live loop: one tick per control period at absolute deadlines t₀ + k·T. Each tick reads
//! the newest state, checks it (staleness, sequence gaps, the state guards), advances the law
//! by the measured step since its last tick and ticks it (the simulator's sampled-mode code,
//! [`frenet_sim::DrivenController`]), checks the command (the command guards), sends it, logs
//! the row and the tick's timing. A trip, the end of the duration or the stop flag (SIGINT)
//! starts the bounded stop (ĝ(q) − D q̇ within the torque and rate limits) until the arm is
//! still, then hands the arm to its own hold. Allocation-free per tick.

use std::sync::atomic::{AtomicBool, Ordering};

use frenet_sim::DrivenController;

use crate::clock::Clock;
use crate::guards::{GuardConfig, StopReason, Trip};
use crate::log::{LogQueue, RowNote};
use crate::robot::{Robot, RobotState};
use crate::timing::{TimingRecord, TimingSummary};

#[derive(Clone, Debug)]
pub struct LiveSettings {
    /// The control period T [s].
    pub period: f64,
    /// The run's duration [s]: then the bounded stop with reason `completed`.
    pub duration: f64,
    pub guards: GuardConfig,
}

#[derive(Clone, Debug)]
pub struct LiveOutcome {
    /// Why it ended; `trip` has the details. `trip.tick` is the first tick of the bounded stop
    /// (counted from 0, one log row each): the tick whose state or command tripped, the one
    /// that woke after the deadlines it counted missed, or the one after a tick that missed its
    /// deadline or found the log queue full (that tick's row is the one lost).
    pub reason: StopReason,
    pub trip: Trip,
    /// Ticks in all, and those of the bounded stop.
    pub ticks: u64,
    pub stop_ticks: u64,
    /// Whether the stop reached stillness (else its timeout, or no usable state, ended it).
    pub came_to_rest: bool,
    /// Rows the log queue dropped (see [`crate::log`]).
    pub log_dropped: u64,
    pub timing: TimingSummary,
}

/// The log's columns for `ctrl`: t, q1..n, q_dot1..n, u1..n (as sent), s, e_d1..3, the law's
/// signals, tau1..n (measured), seq (the state's), late (wake − the deadline slept to) and
/// latency (wake to the command sent) [s], stopping (0 or 1).
pub fn log_columns(ctrl: &DrivenController) -> Vec<String> {
    let n = ctrl.n();
    let j = |p: &'static str| (1..=n).map(move |i| format!("{p}{i}"));
    let mut c = vec!["t".to_string()];
    c.extend(j("q"));
    c.extend(j("q_dot"));
    c.extend(j("u"));
    c.push("s".into());
    c.extend((1..=3).map(|i| format!("e_d{i}")));
    for s in ctrl.closed_loop().controller.signals() {
        c.extend(s.columns(n));
    }
    c.extend(j("tau"));
    c.extend(["seq", "late", "latency", "stopping"].map(String::from));
    c
}

fn trip(
    reason: StopReason,
    tick: u64,
    t: f64,
    g: Option<(StopReason, Option<usize>, f64, f64)>,
) -> Trip {
    match g {
        Some((reason, joint, value, limit)) => Trip {
            reason,
            tick,
            t,
            joint,
            value,
            limit,
        },
        None => Trip {
            reason,
            tick,
            t,
            joint: None,
            value: f64::NAN,
            limit: f64::NAN,
        },
    }
}

/// The `missed-deadlines` trip's value and limit: the count in a row against `missed_in_row`
/// when that tripped, else the count in the window against `missed_in_window`.
fn missed_trip(
    gd: &GuardConfig,
    in_row: u32,
    in_window: u32,
) -> (StopReason, Option<usize>, f64, f64) {
    let (v, l) = if in_row >= gd.missed_in_row {
        (in_row, gd.missed_in_row)
    } else {
        (in_window, gd.missed_in_window)
    };
    (
        StopReason::MissedDeadlines,
        None,
        f64::from(v),
        f64::from(l),
    )
}

/// Runs the loop until the duration ends, a guard trips or `stop` is set, and the bounded stop
/// is over. `log` must have been made for [`log_columns`]`(ctrl)`.
pub fn run_live(
    robot: &mut dyn Robot,
    clock: &mut dyn Clock,
    ctrl: &mut DrivenController,
    set: &LiveSettings,
    log: &mut LogQueue,
    stop: &AtomicBool,
) -> LiveOutcome {
    let n = ctrl.n();
    let gd = &set.guards;
    let period = set.period;
    let total = (set.duration / period).round() as u64;
    let k_index = ctrl
        .closed_loop()
        .controller
        .state_names()
        .iter()
        .position(|s| s == "K");
    let stop_ticks_max = (gd.stop_timeout / period).ceil() as u64 + 1;
    let mut timing = TimingRecord::with_capacity((total + stop_ticks_max + 16) as usize);
    let mut st = RobotState::new(n);
    let mut u = vec![0.0; n];
    let mut u_last = vec![0.0; n];
    let mut have_last = false;
    let mut g = vec![0.0; n];
    let mut last_seq: Option<u64> = None;
    let mut last_received = 0u64;
    let mut stale = 0u32;
    let mut missed_row = 0u32;
    let mut window = vec![false; gd.missed_window.max(1) as usize];
    let mut missed_in_window = 0u32;
    let mut step = crate::measured::MeasuredStep::new();
    let mut t_sent = 0.0;
    let mut tripped: Option<Trip> = None;
    let mut still_since: Option<f64> = None;
    let mut stop_ticks = 0u64;
    let mut came_to_rest = false;
    let mut got = false;
    let t0 = clock.now();
    let mut k: u64 = 0;
    let mut ticks: u64 = 0;
    loop {
        clock.sleep_until(t0 + k as f64 * period);
        let wake = clock.now();
        let t = wake - t0;
        let late = wake - (t0 + k as f64 * period);
        // Woken after later deadlines than the one slept to (a stall of the machine, or the
        // last tick overran): those ticks never ran. Each is a missed deadline, counted here,
        // before the law would tick with the long measured step; the tick runs as the newest
        // deadline passed (no burst of late ticks).
        // (From `late` alone, so that the log's `late` column gives the same count.)
        let skipped = (late / period).floor().max(0.0) as u64;
        if skipped > 0 {
            timing.missed += skipped;
            missed_row = missed_row.saturating_add(u32::try_from(skipped).unwrap_or(u32::MAX));
            for j in k..k + skipped.min(window.len() as u64) {
                let slot = (j % window.len() as u64) as usize;
                missed_in_window += u32::from(!window[slot]);
                window[slot] = true;
            }
            k += skipped;
            if tripped.is_none()
                && (missed_row >= gd.missed_in_row || missed_in_window >= gd.missed_in_window)
            {
                // From this tick: the law never ticks with the stall as its step (it would
                // extrapolate its states over it, and its command be held as long again).
                tripped = Some(trip(
                    StopReason::MissedDeadlines,
                    ticks,
                    t,
                    Some(missed_trip(gd, missed_row, missed_in_window)),
                ));
            }
        }
        // Wake-up − this tick's deadline, in [0, T).
        let late_in_tick = late - skipped as f64 * period;
        got |= robot.read(&mut st);
        let fresh = got && last_seq.is_none_or(|s| st.seq > s);
        if fresh {
            // The packets lost since the last fresh state: its seq jump less the packets
            // received meanwhile (those the loop slept through were not lost: a stall of the
            // loop is `missed-deadlines`, not a gap).
            let received = robot.received();
            if let Some(s) = last_seq {
                let lost = (st.seq - s).saturating_sub(received.saturating_sub(last_received));
                if lost > gd.max_seq_gap && tripped.is_none() {
                    tripped = Some(trip(
                        StopReason::SequenceGap,
                        ticks,
                        t,
                        Some((
                            StopReason::SequenceGap,
                            None,
                            lost as f64,
                            gd.max_seq_gap as f64,
                        )),
                    ));
                }
            }
            last_seq = Some(st.seq);
            last_received = received;
            stale = 0;
        } else {
            stale += 1;
            if stale >= gd.stale_periods && tripped.is_none() {
                tripped = Some(trip(
                    StopReason::StaleState,
                    ticks,
                    t,
                    Some((
                        StopReason::StaleState,
                        None,
                        f64::from(stale),
                        f64::from(gd.stale_periods),
                    )),
                ));
            }
        }
        if tripped.is_none() {
            if stop.load(Ordering::Relaxed) {
                tripped = Some(trip(StopReason::Interrupted, ticks, t, None));
            } else if k >= total {
                tripped = Some(trip(StopReason::Completed, ticks, t, None));
            } else if !got {
                // No state yet: nothing to control; the stale count above bounds the wait.
            } else if let Some(g) = gd.check_state(&st.q, &st.q_dot, &st.tau) {
                tripped = Some(trip(g.0, ticks, t, Some(g)));
            }
        }
        let mut stopping = tripped.is_some();
        let mut sent = false;
        if !stopping && got {
            let out = step.tick(ctrl, t, &st.q, &st.q_dot);
            u.copy_from_slice(out.u.as_slice());
            let singular = out.status == frenet_control::Status::Singular;
            let e_d_norm = out.e_d.norm();
            let k_gain = k_index.map(|i| ctrl.states()[i]);
            let g = if singular {
                Some((StopReason::Singular, None, f64::NAN, f64::NAN))
            } else {
                gd.check_command(
                    &mut u,
                    have_last.then_some(&u_last[..]),
                    t - t_sent,
                    e_d_norm,
                    k_gain,
                )
            };
            match g {
                Some(g) => {
                    tripped = Some(trip(g.0, ticks, t, Some(g)));
                    stopping = true;
                }
                None => {
                    robot.send(k, &u);
                    u_last.copy_from_slice(&u);
                    have_last = true;
                    t_sent = t;
                    sent = true;
                }
            }
        }
        let mut done = false;
        // Why this tick's row is a comment line (it sent nothing), if it is one.
        let mut note = (!got).then_some(RowNote::NoStateYet);
        if stopping {
            stop_ticks += 1;
            let since = tripped.map_or(t, |tr| tr.t);
            // A state is usable for the stop when finite and fresh: damping an old velocity
            // or compensating gravity at an old q is not safe.
            let usable = got
                && stale < gd.stale_periods
                && st.q.iter().chain(&st.q_dot).all(|v| v.is_finite());
            if usable {
                if !have_last {
                    // The first command: rate-limited from what the arm applies now.
                    for i in 0..n {
                        u_last[i] = if st.tau[i].is_finite() {
                            st.tau[i]
                        } else {
                            0.0
                        };
                    }
                    have_last = true;
                }
                let cl = ctrl.closed_loop_mut();
                g.copy_from_slice(frenet_robot::gravity(&cl.model, &mut cl.data, &st.q).as_slice());
                gd.stop_command(&g, &st.q_dot, &u_last, period, &mut u);
                robot.send(k, &u);
                u_last.copy_from_slice(&u);
                sent = true;
                let still = st.q_dot.iter().all(|v| v.abs() < gd.still_q_dot);
                match (still, still_since) {
                    (true, None) => still_since = Some(t),
                    (false, _) => still_since = None,
                    _ => {}
                }
                if still_since.is_some_and(|s0| t - s0 >= gd.still_time) {
                    came_to_rest = true;
                    done = true;
                } else if t - since >= gd.stop_timeout {
                    done = true;
                }
            } else {
                // No usable state: no torque can be computed safely; the arm's hold at once.
                done = true;
                if got {
                    note = tripped.map(|tr| RowNote::NoCommand(tr.reason));
                }
            }
        }
        let end = clock.now();
        let latency = end - wake;
        // Its command after the next deadline (as the log's late and latency give it).
        let missed = late_in_tick + latency > period;
        if missed {
            timing.missed += 1;
            missed_row += 1;
        } else {
            missed_row = 0;
        }
        let slot = (k % window.len() as u64) as usize;
        missed_in_window = missed_in_window + u32::from(missed) - u32::from(window[slot]);
        window[slot] = missed;
        if tripped.is_none()
            && (missed_row >= gd.missed_in_row || missed_in_window >= gd.missed_in_window)
        {
            // Takes effect from the next tick: this tick's command is already out.
            tripped = Some(trip(
                StopReason::MissedDeadlines,
                ticks + 1,
                end - t0,
                Some(missed_trip(gd, missed_row, missed_in_window)),
            ));
        }
        let out = ctrl.out();
        let s = ctrl.s();
        let pushed = log.push_noted(note, |row| {
            row[0] = t;
            row[1..1 + n].copy_from_slice(&st.q);
            row[1 + n..1 + 2 * n].copy_from_slice(&st.q_dot);
            // A tick that sent nothing (no state yet, or a stop without a usable state) logs
            // the command as NaN, in a comment line saying why (`note`).
            if sent {
                row[1 + 2 * n..1 + 3 * n].copy_from_slice(&u);
            } else {
                row[1 + 2 * n..1 + 3 * n].fill(f64::NAN);
            }
            let mut c = 1 + 3 * n;
            row[c] = s;
            row[c + 1] = out.e_d.x;
            row[c + 2] = out.e_d.y;
            row[c + 3] = out.e_d.z;
            c += 4;
            let w = out.signals.len();
            row[c..c + w].copy_from_slice(&out.signals);
            c += w;
            row[c..c + n].copy_from_slice(&st.tau);
            c += n;
            row[c] = st.seq as f64;
            row[c + 1] = late;
            row[c + 2] = latency;
            row[c + 3] = f64::from(u8::from(stopping));
        });
        if !pushed && tripped.is_none() {
            tripped = Some(trip(StopReason::LogOverflow, ticks + 1, end - t0, None));
        }
        timing.push(t, late, latency);
        ticks += 1;
        if done {
            robot.hold();
            break;
        }
        k += 1;
    }
    let trip = tripped.expect("the loop ends only after a trip or the end");
    LiveOutcome {
        reason: trip.reason,
        trip,
        ticks,
        stop_ticks,
        came_to_rest,
        log_dropped: log.dropped,
        timing: timing.summary(period),
    }
}
