//! `FrenetController`: the scenario's law ticked with the measured step
//! (`frenet_rt::MeasuredStep` over `frenet_sim::DrivenController`, the code `frenet live` and
//! Python's `frenet.Controller` run), its path error, s, gain K and named signals, and the
//! nominal model's gravity torques for the bounded stop.

use std::ffi::{CString, c_char};
use std::path::Path;

use frenet_rt::MeasuredStep;
use frenet_sim::{DrivenController, Scenario};

use crate::ptr::{boxed, free, handle, handle_mut, slice, slice_mut, text, write};
use crate::status::{Error, FrenetStatus, ffi};

/// The scenario's controller (opaque): the law with its states and the path parameter s. One
/// handle per loop; not to be used from two threads at once.
pub struct FrenetController {
    ctrl: DrivenController,
    step: MeasuredStep,
    period: f64,
    /// The law's signal columns (`q_dot_ref1`, …, `K`), NUL-terminated for C.
    signal_names: Vec<CString>,
    /// The index of the law's state named K, if it has one.
    k_index: Option<usize>,
}

/// Reads and validates a scenario file (the `frenet run` and `frenet live` reader).
pub(crate) fn load_scenario(path: &str) -> Result<Scenario, Error> {
    Scenario::from_file(Path::new(path))
        .map_err(|e| Error::new(FrenetStatus::ErrScenario, e.to_string()))
}

fn finite(v: &[f64], name: &str) -> Result<(), Error> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(Error::argument(format!(
            "{name}[{i}]: expected a finite number, found {}",
            v[i]
        ))),
        None => Ok(()),
    }
}

/// Creates the controller of the scenario file at `scenario_path` (TOML, docs/scenario.md): its
/// model, path, kinematic stage and `[controller.dynamic]` law, starting from its q0, with the
/// control period 1/control_rate (sampled) or the fixed step (continuous).
///
/// On success `*out` is the new handle (free it with `frenet_controller_destroy`); on an error
/// `*out` is NULL and `frenet_last_error()` names the file and the field
/// (`FRENET_STATUS_ERR_SCENARIO`).
///
/// # Safety
/// `scenario_path` is a NUL-terminated string; `out` is valid for a write of a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_controller_create(
    scenario_path: *const c_char,
    out: *mut *mut FrenetController,
) -> FrenetStatus {
    ffi("frenet_controller_create", || {
        // SAFETY: `out` is writable (the caller's contract); NULL is refused.
        unsafe { write(out, std::ptr::null_mut(), "out")? };
        // SAFETY: NUL-terminated (the caller's contract).
        let path = unsafe { text(scenario_path, "scenario_path")? };
        let sc = load_scenario(path)?;
        let period = frenet_sim::driven::scenario_period(&sc)
            .map_err(|m| Error::new(FrenetStatus::ErrScenario, format!("{path}: {m}")))?;
        let ctrl = DrivenController::from_scenario(&sc);
        let law = &ctrl.closed_loop().controller;
        let signal_names = law
            .signals()
            .iter()
            .flat_map(|s| s.columns(ctrl.n()))
            .map(|c| CString::new(c).expect("signal names have no NUL"))
            .collect();
        let k_index = law.state_names().iter().position(|s| s == "K");
        let c = FrenetController {
            ctrl,
            step: MeasuredStep::new(),
            period,
            signal_names,
            k_index,
        };
        // SAFETY: as above.
        unsafe { write(out, boxed(c), "out")? };
        Ok(FrenetStatus::Ok)
    })
}

/// Frees a controller. NULL is a no-op; the handle must not be used afterwards.
///
/// # Safety
/// `ctrl` is NULL or a handle from `frenet_controller_create` not yet destroyed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_controller_destroy(ctrl: *mut FrenetController) {
    ffi("frenet_controller_destroy", || {
        // SAFETY: a handle from create, destroyed once (the caller's contract).
        unsafe { free(ctrl) };
        Ok(FrenetStatus::Ok)
    });
}

/// The joint count n into `*n` (the length of q, q_dot and u).
///
/// # Safety
/// `ctrl` is a live handle; `n` is valid for a write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_controller_joints(
    ctrl: *const FrenetController,
    n: *mut usize,
) -> FrenetStatus {
    ffi("frenet_controller_joints", || {
        // SAFETY: a live handle and a writable output (the caller's contract).
        unsafe { write(n, handle(ctrl, "ctrl")?.ctrl.n(), "n")? };
        Ok(FrenetStatus::Ok)
    })
}

/// The scenario's control period [s] into `*period`: the loop's tick interval (1/control_rate).
///
/// # Safety
/// `ctrl` is a live handle; `period` is valid for a write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_controller_period(
    ctrl: *const FrenetController,
    period: *mut f64,
) -> FrenetStatus {
    ffi("frenet_controller_period", || {
        // SAFETY: a live handle and a writable output (the caller's contract).
        unsafe { write(period, handle(ctrl, "ctrl")?.period, "period")? };
        Ok(FrenetStatus::Ok)
    })
}

/// One tick at the measured time `t` [s] (from the loop's start, increasing) with the measured
/// q [rad] and q_dot [rad/s] (n values each): the law's states and s first advance by the
/// measured step t − t_previous (not at the first tick), then u [N·m] (n values) is the law's
/// torque. Returns `FRENET_STATUS_OK`, or `FRENET_STATUS_SINGULAR` /
/// `FRENET_STATUS_PROJECTION_FAILED` (u is the law's fallback: stop).
///
/// Refused, with nothing changed: NULL, a length not n, a non-finite t, q or q_dot, t not after
/// the previous tick's, u overlapping q or q_dot. Allocation-free.
///
/// # Safety
/// `ctrl` is a live handle; `q` and `q_dot` are readable for `q_len` and `q_dot_len` values,
/// `u` writable for `u_len` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_controller_tick(
    ctrl: *mut FrenetController,
    t: f64,
    q: *const f64,
    q_len: usize,
    q_dot: *const f64,
    q_dot_len: usize,
    u: *mut f64,
    u_len: usize,
) -> FrenetStatus {
    ffi("frenet_controller_tick", || {
        // SAFETY: a live handle used by this thread only (the caller's contract).
        let c = unsafe { handle_mut(ctrl, "ctrl")? };
        let n = c.ctrl.n();
        // SAFETY: readable for the lengths given (the caller's contract), checked against n.
        let q = unsafe { slice(q, q_len, n, "q")? };
        // SAFETY: as for q.
        let q_dot = unsafe { slice(q_dot, q_dot_len, n, "q_dot")? };
        // SAFETY: writable for u_len values (the caller's contract); overlap checked.
        let u = unsafe { slice_mut(u, u_len, n, "u", &[(q, "q"), (q_dot, "q_dot")])? };
        if !t.is_finite() {
            return Err(Error::argument(format!(
                "t: expected a finite time [s], found {t}"
            )));
        }
        if let Some(tp) = c.step.t_prev()
            && t <= tp
        {
            return Err(Error::argument(format!(
                "t: {t} s is not after the previous tick's {tp} s (the measured step must be positive)"
            )));
        }
        finite(q, "q")?;
        finite(q_dot, "q_dot")?;
        let out = c.step.tick(&mut c.ctrl, t, q, q_dot);
        u.copy_from_slice(out.u.as_slice());
        Ok(if out.status == frenet_control::Status::Singular {
            FrenetStatus::Singular
        } else if c.ctrl.closed_loop().projection_failure.is_some() {
            FrenetStatus::ProjectionFailed
        } else {
            FrenetStatus::Ok
        })
    })
}

/// Back to the scenario's start: the law's initial states and s; the next tick is a first tick
/// again (no step before it).
///
/// # Safety
/// `ctrl` is a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_controller_reset(ctrl: *mut FrenetController) -> FrenetStatus {
    ffi("frenet_controller_reset", || {
        // SAFETY: a live handle used by this thread only (the caller's contract).
        let c = unsafe { handle_mut(ctrl, "ctrl")? };
        c.ctrl.reset();
        c.step = MeasuredStep::new();
        Ok(FrenetStatus::Ok)
    })
}

/// The last tick's path error e_d = (e_T, e_N, e_B) [m] in the Serret–Frenet frame (eq. 12)
/// into `e_d` (`len` = 3). Zero before the first tick.
///
/// # Safety
/// `ctrl` is a live handle; `e_d` is writable for `len` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_controller_path_error(
    ctrl: *const FrenetController,
    e_d: *mut f64,
    len: usize,
) -> FrenetStatus {
    ffi("frenet_controller_path_error", || {
        // SAFETY: a live handle (the caller's contract).
        let c = unsafe { handle(ctrl, "ctrl")? };
        // SAFETY: writable for len values (the caller's contract), checked against 3.
        let e = unsafe { slice_mut(e_d, len, 3, "e_d", &[])? };
        e.copy_from_slice(c.ctrl.out().e_d.as_slice());
        Ok(FrenetStatus::Ok)
    })
}

/// The path parameter s [m] the next tick starts from into `*s`.
///
/// # Safety
/// `ctrl` is a live handle; `s` is valid for a write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_controller_s(
    ctrl: *const FrenetController,
    s: *mut f64,
) -> FrenetStatus {
    ffi("frenet_controller_s", || {
        // SAFETY: a live handle and a writable output (the caller's contract).
        unsafe { write(s, handle(ctrl, "ctrl")?.ctrl.s(), "s")? };
        Ok(FrenetStatus::Ok)
    })
}

/// The law's adaptive gain K (its state named K, as of the last tick) into `*k`, for the
/// guards' k_max check; `FRENET_STATUS_NO_VALUE` (and `*k` untouched) for a law without K.
///
/// # Safety
/// `ctrl` is a live handle; `k` is valid for a write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_controller_gain_k(
    ctrl: *const FrenetController,
    k: *mut f64,
) -> FrenetStatus {
    ffi("frenet_controller_gain_k", || {
        // SAFETY: a live handle (the caller's contract).
        let c = unsafe { handle(ctrl, "ctrl")? };
        match c.k_index {
            Some(i) => {
                // SAFETY: a writable output (the caller's contract).
                unsafe { write(k, c.ctrl.states()[i], "k")? };
                Ok(FrenetStatus::Ok)
            }
            None => Ok(FrenetStatus::NoValue),
        }
    })
}

/// The number of the law's signal values (columns: a per-joint signal has n) into `*count`.
///
/// # Safety
/// `ctrl` is a live handle; `count` is valid for a write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_controller_signal_count(
    ctrl: *const FrenetController,
    count: *mut usize,
) -> FrenetStatus {
    ffi("frenet_controller_signal_count", || {
        // SAFETY: a live handle and a writable output (the caller's contract).
        unsafe { write(count, handle(ctrl, "ctrl")?.signal_names.len(), "count")? };
        Ok(FrenetStatus::Ok)
    })
}

/// The name of signal column `index` (0-based, < count: `q_dot_ref1`, …, `E_norm`, `K` for
/// λ-tracking; the log's column names) into `*name`: a NUL-terminated string owned by the
/// controller, valid until it is destroyed.
///
/// # Safety
/// `ctrl` is a live handle; `name` is valid for a write of a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_controller_signal_name(
    ctrl: *const FrenetController,
    index: usize,
    name: *mut *const c_char,
) -> FrenetStatus {
    ffi("frenet_controller_signal_name", || {
        // SAFETY: a live handle (the caller's contract).
        let c = unsafe { handle(ctrl, "ctrl")? };
        let s = c.signal_names.get(index).ok_or_else(|| {
            Error::argument(format!(
                "index: {index}, expected below the signal count {}",
                c.signal_names.len()
            ))
        })?;
        // SAFETY: a writable output (the caller's contract).
        unsafe { write(name, s.as_ptr(), "name")? };
        Ok(FrenetStatus::Ok)
    })
}

/// The last tick's signal values into `values` (`len` = the signal count), in the order of
/// `frenet_controller_signal_name`. Allocation-free.
///
/// # Safety
/// `ctrl` is a live handle; `values` is writable for `len` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_controller_signals(
    ctrl: *const FrenetController,
    values: *mut f64,
    len: usize,
) -> FrenetStatus {
    ffi("frenet_controller_signals", || {
        // SAFETY: a live handle (the caller's contract).
        let c = unsafe { handle(ctrl, "ctrl")? };
        let sig = &c.ctrl.out().signals;
        // SAFETY: writable for len values (the caller's contract), checked against the count.
        let v = unsafe { slice_mut(values, len, sig.len(), "values", &[])? };
        v.copy_from_slice(sig);
        Ok(FrenetStatus::Ok)
    })
}

/// The nominal model's gravity torques ĝ(q) [N·m] into `g` (n values): what the bounded stop
/// (`frenet_guards_stop_command`) compensates. Does not change the law's state.
/// Allocation-free.
///
/// # Safety
/// `ctrl` is a live handle; `q` is readable for `q_len` values, `g` writable for `g_len`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_controller_gravity(
    ctrl: *mut FrenetController,
    q: *const f64,
    q_len: usize,
    g: *mut f64,
    g_len: usize,
) -> FrenetStatus {
    ffi("frenet_controller_gravity", || {
        // SAFETY: a live handle used by this thread only (the caller's contract).
        let c = unsafe { handle_mut(ctrl, "ctrl")? };
        let n = c.ctrl.n();
        // SAFETY: readable for q_len values (the caller's contract), checked against n.
        let q = unsafe { slice(q, q_len, n, "q")? };
        // SAFETY: writable for g_len values (the caller's contract); overlap checked.
        let g = unsafe { slice_mut(g, g_len, n, "g", &[(q, "q")])? };
        finite(q, "q")?;
        let cl = c.ctrl.closed_loop_mut();
        g.copy_from_slice(frenet_robot::gravity(&cl.model, &mut cl.data, q).as_slice());
        Ok(FrenetStatus::Ok)
    })
}
