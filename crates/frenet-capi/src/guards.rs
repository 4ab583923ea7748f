//! `FrenetGuards`: frenet-rt's guards on their own (`frenet_rt::GuardConfig`: the state and
//! command checks, the bounded stop's torque), for a loop written in C or C++, with the named
//! stop reasons.

use std::ffi::{CString, c_char};
use std::sync::OnceLock;

use frenet_rt::{GuardConfig, StopReason, TorqueLimitMode};

use crate::controller::load_scenario;
use crate::ptr::{boxed, free, handle, handle_mut, slice, slice_mut, text, write};
use crate::status::{Error, FrenetStatus, ffi};

/// The guards' limits (opaque), from the scenario's model (`GuardConfig::for_scenario`).
pub struct FrenetGuards {
    cfg: GuardConfig,
}

/// Why a guard tripped (frenet-rt's `StopReason`); `frenet_stop_reason_name` gives its name as
/// `frenet live` writes it (`torque-limit`, …).
#[repr(i32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrenetStopReason {
    /// The duration ran out (a loop's own reason; no guard trips it).
    Completed = 0,
    /// Stopped by the caller (SIGINT; a loop's own reason).
    Interrupted = 1,
    /// A NaN/∞ in q, q_dot or tau.
    NonFiniteState = 2,
    /// A NaN/∞ in u or ‖e_d‖.
    NonFiniteCommand = 3,
    /// |u_i| above the torque limit under `FRENET_TORQUE_MODE_STOP`.
    TorqueLimit = 4,
    /// |u_i(k) − u_i(k−1)| above the torque-rate limit times the measured step.
    TorqueRate = 5,
    /// q_i within the margin of a position limit.
    JointPosition = 6,
    /// |q̇_i| above its velocity limit.
    JointVelocity = 7,
    /// ‖e_d‖ above e_d_max.
    PathError = 8,
    /// The adaptive gain K above k_max.
    GainK = 9,
    /// Missed deadlines (a loop's own count).
    MissedDeadlines = 10,
    /// No new state for `stale_periods` ticks (a loop's own count).
    StaleState = 11,
    /// A sequence-number jump above `max_seq_gap` (a loop's own check).
    SequenceGap = 12,
    /// The law's task Jacobian singular (`FRENET_STATUS_SINGULAR` from a tick).
    Singular = 13,
    /// `frenet live`'s log queue full.
    LogOverflow = 14,
}

const REASONS: [FrenetStopReason; 15] = [
    FrenetStopReason::Completed,
    FrenetStopReason::Interrupted,
    FrenetStopReason::NonFiniteState,
    FrenetStopReason::NonFiniteCommand,
    FrenetStopReason::TorqueLimit,
    FrenetStopReason::TorqueRate,
    FrenetStopReason::JointPosition,
    FrenetStopReason::JointVelocity,
    FrenetStopReason::PathError,
    FrenetStopReason::GainK,
    FrenetStopReason::MissedDeadlines,
    FrenetStopReason::StaleState,
    FrenetStopReason::SequenceGap,
    FrenetStopReason::Singular,
    FrenetStopReason::LogOverflow,
];

impl From<StopReason> for FrenetStopReason {
    fn from(r: StopReason) -> FrenetStopReason {
        match r {
            StopReason::Completed => FrenetStopReason::Completed,
            StopReason::Interrupted => FrenetStopReason::Interrupted,
            StopReason::NonFiniteState => FrenetStopReason::NonFiniteState,
            StopReason::NonFiniteCommand => FrenetStopReason::NonFiniteCommand,
            StopReason::TorqueLimit => FrenetStopReason::TorqueLimit,
            StopReason::TorqueRate => FrenetStopReason::TorqueRate,
            StopReason::JointPosition => FrenetStopReason::JointPosition,
            StopReason::JointVelocity => FrenetStopReason::JointVelocity,
            StopReason::PathError => FrenetStopReason::PathError,
            StopReason::GainK => FrenetStopReason::GainK,
            StopReason::MissedDeadlines => FrenetStopReason::MissedDeadlines,
            StopReason::StaleState => FrenetStopReason::StaleState,
            StopReason::SequenceGap => FrenetStopReason::SequenceGap,
            StopReason::Singular => FrenetStopReason::Singular,
            StopReason::LogOverflow => FrenetStopReason::LogOverflow,
        }
    }
}

impl From<FrenetStopReason> for StopReason {
    fn from(r: FrenetStopReason) -> StopReason {
        match r {
            FrenetStopReason::Completed => StopReason::Completed,
            FrenetStopReason::Interrupted => StopReason::Interrupted,
            FrenetStopReason::NonFiniteState => StopReason::NonFiniteState,
            FrenetStopReason::NonFiniteCommand => StopReason::NonFiniteCommand,
            FrenetStopReason::TorqueLimit => StopReason::TorqueLimit,
            FrenetStopReason::TorqueRate => StopReason::TorqueRate,
            FrenetStopReason::JointPosition => StopReason::JointPosition,
            FrenetStopReason::JointVelocity => StopReason::JointVelocity,
            FrenetStopReason::PathError => StopReason::PathError,
            FrenetStopReason::GainK => StopReason::GainK,
            FrenetStopReason::MissedDeadlines => StopReason::MissedDeadlines,
            FrenetStopReason::StaleState => StopReason::StaleState,
            FrenetStopReason::SequenceGap => StopReason::SequenceGap,
            FrenetStopReason::Singular => StopReason::Singular,
            FrenetStopReason::LogOverflow => StopReason::LogOverflow,
        }
    }
}

impl FrenetStopReason {
    /// The reason with this code, if any.
    pub fn from_code(code: i32) -> Option<FrenetStopReason> {
        REASONS.iter().copied().find(|r| *r as i32 == code)
    }
}

/// Torques above the limit: clamped (the default), or a `torque-limit` trip.
#[repr(i32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrenetTorqueMode {
    Clamp = 0,
    Stop = 1,
}

/// A guard's trip, written by the checks when they return `FRENET_STATUS_TRIPPED`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrenetTrip {
    /// What tripped.
    pub reason: FrenetStopReason,
    /// The joint (0-based), −1 when no single joint tripped it.
    pub joint: i32,
    /// The offending value and the limit it broke (NaN where there is none).
    pub value: f64,
    pub limit: f64,
}

type Check = Option<(StopReason, Option<usize>, f64, f64)>;

/// The status of a check, its trip written to `trip`.
///
/// # Safety
/// `trip` is valid for a write (checked non-NULL already).
unsafe fn report(check: Check, trip: *mut FrenetTrip) -> Result<FrenetStatus, Error> {
    match check {
        None => Ok(FrenetStatus::Ok),
        Some((reason, joint, value, limit)) => {
            let t = FrenetTrip {
                reason: reason.into(),
                joint: joint.map_or(-1, |j| j as i32),
                value,
                limit,
            };
            // SAFETY: writable (the caller's contract).
            unsafe { write(trip, t, "trip")? };
            Ok(FrenetStatus::Tripped)
        }
    }
}

/// The guards' scalar settings, as `frenet_guards_limits` reports them (the per-joint limits
/// come from the model: URDF effort, velocity and position limits).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrenetGuardLimits {
    /// Joints.
    pub n: usize,
    /// A joint-position trip within this of a limit [rad].
    pub q_margin: f64,
    /// ‖e_d‖ bound [m].
    pub e_d_max: f64,
    /// K bound (laws with a state K).
    pub k_max: f64,
    /// The loop's own checks: missed deadlines in a row, in a window of ticks; ticks without a
    /// new state; the largest sequence gap.
    pub missed_in_row: u32,
    pub missed_in_window: u32,
    pub missed_window: u32,
    pub stale_periods: u32,
    pub max_seq_gap: u64,
    /// The bounded stop ends when max |q̇_i| < `still_q_dot` [rad/s] for `still_time` [s], or
    /// after `stop_timeout` [s]; then the arm's hold.
    pub still_q_dot: f64,
    pub still_time: f64,
    pub stop_timeout: f64,
}

/// Creates the guards of the scenario file at `scenario_path`: the limits of its nominal model
/// and law (as `frenet live`'s defaults, docs/realtime.md). Errors as for
/// `frenet_controller_create`.
///
/// # Safety
/// `scenario_path` is a NUL-terminated string; `out` is valid for a write of a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_guards_create(
    scenario_path: *const c_char,
    out: *mut *mut FrenetGuards,
) -> FrenetStatus {
    ffi("frenet_guards_create", || {
        // SAFETY: `out` is writable (the caller's contract); NULL is refused.
        unsafe { write(out, std::ptr::null_mut(), "out")? };
        // SAFETY: NUL-terminated (the caller's contract).
        let path = unsafe { text(scenario_path, "scenario_path")? };
        let sc = load_scenario(path)?;
        let g = FrenetGuards {
            cfg: GuardConfig::for_scenario(&sc),
        };
        // SAFETY: as above.
        unsafe { write(out, boxed(g), "out")? };
        Ok(FrenetStatus::Ok)
    })
}

/// Frees guards. NULL is a no-op.
///
/// # Safety
/// `guards` is NULL or a handle from `frenet_guards_create` not yet destroyed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_guards_destroy(guards: *mut FrenetGuards) {
    ffi("frenet_guards_destroy", || {
        // SAFETY: a handle from create, destroyed once (the caller's contract).
        unsafe { free(guards) };
        Ok(FrenetStatus::Ok)
    });
}

/// The scalar settings into `*limits`.
///
/// # Safety
/// `guards` is a live handle; `limits` is valid for a write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_guards_limits(
    guards: *const FrenetGuards,
    limits: *mut FrenetGuardLimits,
) -> FrenetStatus {
    ffi("frenet_guards_limits", || {
        // SAFETY: a live handle (the caller's contract).
        let c = &unsafe { handle(guards, "guards")? }.cfg;
        let l = FrenetGuardLimits {
            n: c.torque_limit.len(),
            q_margin: c.q_margin,
            e_d_max: c.e_d_max,
            k_max: c.k_max,
            missed_in_row: c.missed_in_row,
            missed_in_window: c.missed_in_window,
            missed_window: c.missed_window,
            stale_periods: c.stale_periods,
            max_seq_gap: c.max_seq_gap,
            still_q_dot: c.still_q_dot,
            still_time: c.still_time,
            stop_timeout: c.stop_timeout,
        };
        // SAFETY: a writable output (the caller's contract).
        unsafe { write(limits, l, "limits")? };
        Ok(FrenetStatus::Ok)
    })
}

fn positive(name: &str, v: f64, unit: &str) -> Result<(), Error> {
    if !(v.is_finite() && v > 0.0) {
        return Err(Error::argument(format!(
            "{name}: expected a positive number of {unit}, found {v}"
        )));
    }
    Ok(())
}

/// Sets the torque-rate limit [N·m/s] of every joint (`frenet live --torque-rate`).
///
/// # Safety
/// `guards` is a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_guards_set_torque_rate(
    guards: *mut FrenetGuards,
    rate: f64,
) -> FrenetStatus {
    ffi("frenet_guards_set_torque_rate", || {
        // SAFETY: a live handle used by this thread only (the caller's contract).
        let g = unsafe { handle_mut(guards, "guards")? };
        positive("rate", rate, "N·m/s")?;
        g.cfg.torque_rate.fill(rate);
        Ok(FrenetStatus::Ok)
    })
}

/// Sets the ‖e_d‖ bound [m] (`frenet live --e-d-max`).
///
/// # Safety
/// `guards` is a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_guards_set_e_d_max(
    guards: *mut FrenetGuards,
    e_d_max: f64,
) -> FrenetStatus {
    ffi("frenet_guards_set_e_d_max", || {
        // SAFETY: a live handle used by this thread only (the caller's contract).
        let g = unsafe { handle_mut(guards, "guards")? };
        positive("e_d_max", e_d_max, "metres")?;
        g.cfg.e_d_max = e_d_max;
        Ok(FrenetStatus::Ok)
    })
}

/// Sets what a torque above the limit does: `FRENET_TORQUE_MODE_CLAMP` (0, the default) or
/// `FRENET_TORQUE_MODE_STOP` (1) (`frenet live --torque-limit`).
///
/// # Safety
/// `guards` is a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_guards_set_torque_mode(
    guards: *mut FrenetGuards,
    mode: i32,
) -> FrenetStatus {
    ffi("frenet_guards_set_torque_mode", || {
        // SAFETY: a live handle used by this thread only (the caller's contract).
        let g = unsafe { handle_mut(guards, "guards")? };
        g.cfg.torque_mode = match mode {
            m if m == FrenetTorqueMode::Clamp as i32 => TorqueLimitMode::Clamp,
            m if m == FrenetTorqueMode::Stop as i32 => TorqueLimitMode::Stop,
            m => {
                return Err(Error::argument(format!(
                    "mode: {m}, expected FRENET_TORQUE_MODE_CLAMP (0) or FRENET_TORQUE_MODE_STOP (1)"
                )));
            }
        };
        Ok(FrenetStatus::Ok)
    })
}

/// Checks a measured state (n values each): non-finite values, q within the margin of a
/// position limit, |q̇| above its limit. `FRENET_STATUS_OK`, or `FRENET_STATUS_TRIPPED` with
/// `*trip` filled. Allocation-free.
///
/// # Safety
/// `guards` is a live handle; the arrays are readable for their lengths; `trip` is valid for a
/// write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_guards_check_state(
    guards: *const FrenetGuards,
    q: *const f64,
    q_len: usize,
    q_dot: *const f64,
    q_dot_len: usize,
    tau: *const f64,
    tau_len: usize,
    trip: *mut FrenetTrip,
) -> FrenetStatus {
    ffi("frenet_guards_check_state", || {
        // SAFETY: a live handle (the caller's contract).
        let c = &unsafe { handle(guards, "guards")? }.cfg;
        let n = c.torque_limit.len();
        // SAFETY: readable for the lengths given (the caller's contract), checked against n.
        let (q, q_dot, tau) = unsafe {
            (
                slice(q, q_len, n, "q")?,
                slice(q_dot, q_dot_len, n, "q_dot")?,
                slice(tau, tau_len, n, "tau")?,
            )
        };
        if trip.is_null() {
            return Err(Error::new(FrenetStatus::ErrNull, "trip: NULL"));
        }
        // SAFETY: `trip` is writable (the caller's contract).
        unsafe { report(c.check_state(q, q_dot, tau), trip) }
    })
}

/// Checks the law's command u (n values; clamped in place under the clamp mode): non-finite u
/// or ‖e_d‖, ‖e_d‖ above e_d_max, K above k_max (`k` NULL for a law without K), |u_i| above the
/// torque limit, and from the second command on (`u_last` = the command sent before, NULL at the
/// first) |u_i − u_last_i| above the torque rate × `dt`, the measured time [s] since `u_last`
/// was sent. `FRENET_STATUS_OK` (send u), or `FRENET_STATUS_TRIPPED` with `*trip` filled (send
/// the bounded stop instead). Allocation-free.
///
/// # Safety
/// `guards` is a live handle; `u` is readable and writable for `u_len` values, `u_last` NULL or
/// readable for `u_last_len`, `k` NULL or readable; `trip` is valid for a write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_guards_check_command(
    guards: *const FrenetGuards,
    u: *mut f64,
    u_len: usize,
    u_last: *const f64,
    u_last_len: usize,
    dt: f64,
    e_d_norm: f64,
    k: *const f64,
    trip: *mut FrenetTrip,
) -> FrenetStatus {
    ffi("frenet_guards_check_command", || {
        // SAFETY: a live handle (the caller's contract).
        let c = &unsafe { handle(guards, "guards")? }.cfg;
        let n = c.torque_limit.len();
        let last = if u_last.is_null() {
            None
        } else {
            // SAFETY: readable for u_last_len values (the caller's contract), checked.
            Some(unsafe { slice(u_last, u_last_len, n, "u_last")? })
        };
        let inputs: &[(&[f64], &str)] = match last {
            Some(l) => &[(l, "u_last")],
            None => &[],
        };
        // SAFETY: readable and writable for u_len values (the caller's contract); overlap with
        // u_last checked.
        let u = unsafe { slice_mut(u, u_len, n, "u", inputs)? };
        let k = if k.is_null() {
            None
        } else {
            // SAFETY: non-NULL, readable (the caller's contract), aligned (checked by handle).
            Some(*unsafe { handle(k, "k")? })
        };
        if last.is_some() {
            positive("dt", dt, "seconds since u_last was sent")?;
        }
        if trip.is_null() {
            return Err(Error::new(FrenetStatus::ErrNull, "trip: NULL"));
        }
        let check = c.check_command(u, last, dt, e_d_norm, k);
        // SAFETY: `trip` is writable (the caller's contract).
        unsafe { report(check, trip) }
    })
}

/// The bounded stop's command into `u` (n values): ĝ(q) − D q̇ (`gravity` from
/// `frenet_controller_gravity`, D the stop damping), clamped to the torque limit and to the rate
/// limit × `period` [s] from `u_last`, the command sent before. Send it every tick after a trip
/// until the arm is still (see `FrenetGuardLimits`), then hand the arm to its own hold; never a
/// bare zero torque. Allocation-free.
///
/// # Safety
/// `guards` is a live handle; the arrays are readable (u writable) for their lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_guards_stop_command(
    guards: *const FrenetGuards,
    gravity: *const f64,
    gravity_len: usize,
    q_dot: *const f64,
    q_dot_len: usize,
    u_last: *const f64,
    u_last_len: usize,
    period: f64,
    u: *mut f64,
    u_len: usize,
) -> FrenetStatus {
    ffi("frenet_guards_stop_command", || {
        // SAFETY: a live handle (the caller's contract).
        let c = &unsafe { handle(guards, "guards")? }.cfg;
        let n = c.torque_limit.len();
        // SAFETY: readable for the lengths given (the caller's contract), checked against n.
        let (g, q_dot, u_last) = unsafe {
            (
                slice(gravity, gravity_len, n, "gravity")?,
                slice(q_dot, q_dot_len, n, "q_dot")?,
                slice(u_last, u_last_len, n, "u_last")?,
            )
        };
        // SAFETY: writable for u_len values (the caller's contract); overlaps checked.
        let u = unsafe {
            slice_mut(
                u,
                u_len,
                n,
                "u",
                &[(g, "gravity"), (q_dot, "q_dot"), (u_last, "u_last")],
            )?
        };
        positive("period", period, "seconds")?;
        for (v, name) in [(g, "gravity"), (q_dot, "q_dot"), (u_last, "u_last")] {
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(Error::argument(format!(
                    "{name}[{i}]: expected a finite number, found {} (without a usable state, \
                     hand the arm to its hold at once)",
                    v[i]
                )));
            }
        }
        c.stop_command(g, q_dot, u_last, period, u);
        Ok(FrenetStatus::Ok)
    })
}

fn reason_names() -> &'static [CString] {
    static NAMES: OnceLock<Vec<CString>> = OnceLock::new();
    NAMES.get_or_init(|| {
        REASONS
            .iter()
            .map(|r| CString::new(StopReason::from(*r).as_str()).expect("names have no NUL"))
            .collect()
    })
}

/// The name of a stop reason as `frenet live` writes it (`torque-limit`, `path-error`, …): a
/// static NUL-terminated string; NULL for a code that is no `FrenetStopReason`.
#[unsafe(no_mangle)]
pub extern "C" fn frenet_stop_reason_name(reason: i32) -> *const c_char {
    std::panic::catch_unwind(|| {
        FrenetStopReason::from_code(reason)
            .and_then(|r| REASONS.iter().position(|x| *x == r))
            .map_or(std::ptr::null(), |i| reason_names()[i].as_ptr())
    })
    .unwrap_or(std::ptr::null())
}
