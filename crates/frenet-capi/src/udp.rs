//! `FrenetUdpRobot`: the client of `frenet arm-sim --udp` (frenet-rt's `UdpRobot`, the datagram
//! protocol of docs/realtime.md), for a C loop: it stands where Kortex's BaseCyclic client
//! stands in Kinova's examples (read the feedback, send the torques).

use std::ffi::c_char;

use frenet_rt::udp::{UdpRobot, loopback};
use frenet_rt::{Robot, RobotState};

use crate::ptr::{boxed, free, handle_mut, slice, slice_mut, text, write};
use crate::status::{Error, FrenetStatus, ffi};

/// A connection to `frenet arm-sim` (opaque). Non-blocking; one thread at a time.
pub struct FrenetUdpRobot {
    robot: UdpRobot,
    state: RobotState,
    last_seq: Option<u64>,
}

/// The largest joint count of the protocol's client.
const MAX_JOINTS: usize = 64;

/// Connects to the simulated arm at `address` (`127.0.0.1:PORT`; loopback only) for an `n`-joint
/// arm and says hello: the arm then sends a state every period. Errors:
/// `FRENET_STATUS_ERR_ARGUMENT` (not a loopback address, n not in 1..=64),
/// `FRENET_STATUS_ERR_IO` (the socket).
///
/// # Safety
/// `address` is a NUL-terminated string; `out` is valid for a write of a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_udp_robot_connect(
    address: *const c_char,
    n: usize,
    out: *mut *mut FrenetUdpRobot,
) -> FrenetStatus {
    ffi("frenet_udp_robot_connect", || {
        // SAFETY: `out` is writable (the caller's contract); NULL is refused.
        unsafe { write(out, std::ptr::null_mut(), "out")? };
        // SAFETY: NUL-terminated (the caller's contract).
        let a = unsafe { text(address, "address")? };
        let addr = loopback(a).map_err(|m| Error::argument(format!("address {m}")))?;
        if !(1..=MAX_JOINTS).contains(&n) {
            return Err(Error::argument(format!(
                "n: {n} joints, expected 1 to {MAX_JOINTS}"
            )));
        }
        let robot = UdpRobot::connect(addr, n)
            .map_err(|e| Error::new(FrenetStatus::ErrIo, format!("cannot reach {addr}: {e}")))?;
        let r = FrenetUdpRobot {
            robot,
            state: RobotState::new(n),
            last_seq: None,
        };
        // SAFETY: as above.
        unsafe { write(out, boxed(r), "out")? };
        Ok(FrenetStatus::Ok)
    })
}

/// Closes the connection, telling the arm goodbye (the server ends). NULL is a no-op.
///
/// # Safety
/// `robot` is NULL or a handle from `frenet_udp_robot_connect` not yet destroyed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_udp_robot_destroy(robot: *mut FrenetUdpRobot) {
    ffi("frenet_udp_robot_destroy", || {
        // SAFETY: a handle from connect, destroyed once (the caller's contract).
        unsafe { free(robot) };
        Ok(FrenetStatus::Ok)
    });
}

/// The newest state the arm sent, without blocking: `FRENET_STATUS_OK` with its sequence
/// number, the arm's timestamp [s], q [rad], q̇ [rad/s] and the measured torque τ [N·m] (n values
/// each) written, when one newer than the last read has arrived (datagrams that fail the
/// protocol's checks are refused and not counted as states); `FRENET_STATUS_NO_STATE` and
/// nothing written otherwise. A jump in `seq` of more than one means lost packets.
/// Allocation-free.
///
/// # Safety
/// `robot` is a live handle; `seq` and `t` are valid for a write; the arrays writable for their
/// lengths.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_udp_robot_read(
    robot: *mut FrenetUdpRobot,
    seq: *mut u64,
    t: *mut f64,
    q: *mut f64,
    q_len: usize,
    q_dot: *mut f64,
    q_dot_len: usize,
    tau: *mut f64,
    tau_len: usize,
) -> FrenetStatus {
    ffi("frenet_udp_robot_read", || {
        // SAFETY: a live handle used by this thread only (the caller's contract).
        let r = unsafe { handle_mut(robot, "robot")? };
        let n = r.state.q.len();
        // SAFETY: writable for the lengths given (the caller's contract), checked against n
        // and for overlaps.
        let (q, q_dot, tau) = unsafe {
            let q = slice_mut(q, q_len, n, "q", &[])?;
            let q_dot = slice_mut(q_dot, q_dot_len, n, "q_dot", &[(q, "q")])?;
            let tau = slice_mut(tau, tau_len, n, "tau", &[(q, "q"), (q_dot, "q_dot")])?;
            (q, q_dot, tau)
        };
        if seq.is_null() || t.is_null() {
            let which = if seq.is_null() { "seq" } else { "t" };
            return Err(Error::new(FrenetStatus::ErrNull, format!("{which}: NULL")));
        }
        let got = r.robot.read(&mut r.state);
        if !got || r.last_seq.is_some_and(|s| r.state.seq <= s) {
            return Ok(FrenetStatus::NoState);
        }
        r.last_seq = Some(r.state.seq);
        q.copy_from_slice(&r.state.q);
        q_dot.copy_from_slice(&r.state.q_dot);
        tau.copy_from_slice(&r.state.tau);
        // SAFETY: writable outputs (the caller's contract), non-NULL (checked).
        unsafe {
            write(seq, r.state.seq, "seq")?;
            write(t, r.state.t, "t")?;
        }
        Ok(FrenetStatus::Ok)
    })
}

/// Sends the torque command u [N·m] (n values, finite); `seq` is the loop's tick number. The arm
/// holds the newest command until the next. Allocation-free.
///
/// # Safety
/// `robot` is a live handle; `u` is readable for `u_len` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_udp_robot_send_torque(
    robot: *mut FrenetUdpRobot,
    seq: u64,
    u: *const f64,
    u_len: usize,
) -> FrenetStatus {
    ffi("frenet_udp_robot_send_torque", || {
        // SAFETY: a live handle used by this thread only (the caller's contract).
        let r = unsafe { handle_mut(robot, "robot")? };
        // SAFETY: readable for u_len values (the caller's contract), checked against n.
        let u = unsafe { slice(u, u_len, r.state.q.len(), "u")? };
        if let Some(i) = u.iter().position(|x| !x.is_finite()) {
            return Err(Error::argument(format!(
                "u[{i}]: expected a finite torque, found {} (nothing sent)",
                u[i]
            )));
        }
        r.robot.send(seq, u);
        Ok(FrenetStatus::Ok)
    })
}

/// Hands the arm back to its own hold (on the simulated arm: its brakes hold the joints where
/// they are): the end of every run, after the bounded stop.
///
/// # Safety
/// `robot` is a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn frenet_udp_robot_hold(robot: *mut FrenetUdpRobot) -> FrenetStatus {
    ffi("frenet_udp_robot_hold", || {
        // SAFETY: a live handle used by this thread only (the caller's contract).
        unsafe { handle_mut(robot, "robot")? }.robot.hold();
        Ok(FrenetStatus::Ok)
    })
}
