//! The C ABI called as C calls it: NULL pointers and wrong lengths refused with a message, a bad
//! scenario file refused naming the file and the field, tick's u, e_d and signals bit for bit
//! those of `frenet_sim::DrivenController` ticked with the same measured steps, the guards on
//! their own, the UDP client against an in-process `frenet_rt::udp::serve`, and no allocation
//! per tick (counted).
#![allow(unsafe_code)]

use std::ffi::{CStr, CString, c_char};
use std::ptr::{null, null_mut};

use frenet_capi::controller::*;
use frenet_capi::guards::*;
use frenet_capi::status::frenet_last_error;
use frenet_capi::udp::*;
use frenet_capi::{FrenetStatus, FrenetStopReason};
use frenet_sim::{DrivenController, Scenario};

#[global_allocator]
static ALLOC: frenet_alloc_count::CountingAlloc = frenet_alloc_count::CountingAlloc;

fn scenario_file() -> String {
    format!(
        "{}/../../scenarios/paper-experiment-like.toml",
        env!("CARGO_MANIFEST_DIR")
    )
}

fn last_error() -> String {
    // SAFETY: frenet_last_error returns a NUL-terminated string, never NULL, valid until the
    // next failing call on this thread (copied at once).
    unsafe { CStr::from_ptr(frenet_last_error()) }
        .to_str()
        .unwrap()
        .to_string()
}

struct Controller(*mut FrenetController);

impl Controller {
    fn new(path: &str) -> Controller {
        let p = CString::new(path).unwrap();
        let mut c = null_mut();
        // SAFETY: a NUL-terminated path and a writable out pointer.
        let s = unsafe { frenet_controller_create(p.as_ptr(), &mut c) };
        assert_eq!(s, FrenetStatus::Ok, "{}", last_error());
        assert!(!c.is_null());
        Controller(c)
    }

    fn tick(&self, t: f64, q: &[f64], q_dot: &[f64], u: &mut [f64]) -> FrenetStatus {
        // SAFETY: a live handle; each pointer valid for the length passed with it.
        unsafe {
            frenet_controller_tick(
                self.0,
                t,
                q.as_ptr(),
                q.len(),
                q_dot.as_ptr(),
                q_dot.len(),
                u.as_mut_ptr(),
                u.len(),
            )
        }
    }
}

impl Drop for Controller {
    fn drop(&mut self) {
        // SAFETY: the handle from create, destroyed once.
        unsafe { frenet_controller_destroy(self.0) };
    }
}

/// Measured-looking states and irregular tick times: q0 plus small smooth motions, steps of
/// 1.0–1.2 ms.
fn inputs(sc: &Scenario, ticks: usize) -> Vec<(f64, Vec<f64>, Vec<f64>)> {
    let mut t = 0.0;
    (0..ticks)
        .map(|k| {
            let q: Vec<f64> = sc
                .q0()
                .iter()
                .enumerate()
                .map(|(i, q)| q + 0.01 * (t * (1.0 + i as f64)).sin())
                .collect();
            let q_dot: Vec<f64> = (0..q.len())
                .map(|i| 0.01 * (1.0 + i as f64) * (t * (1.0 + i as f64)).cos())
                .collect();
            let row = (t, q, q_dot);
            t += 1e-3 * (1.1 + 0.2 * ((k * 7919) % 13) as f64 / 13.0 - 0.2 * 0.5);
            row
        })
        .collect()
}

#[test]
fn tick_is_driven_controllers_with_the_measured_step() {
    let sc = Scenario::from_file(std::path::Path::new(&scenario_file())).unwrap();
    let mut reference = DrivenController::from_scenario(&sc);
    let c = Controller::new(&scenario_file());
    let n = sc.n();
    let mut count = 0usize;
    // SAFETY: a live handle and writable outputs.
    unsafe {
        let mut m = 0;
        assert_eq!(frenet_controller_joints(c.0, &mut m), FrenetStatus::Ok);
        assert_eq!(m, n);
        let mut p = 0.0;
        assert_eq!(frenet_controller_period(c.0, &mut p), FrenetStatus::Ok);
        assert_eq!(p, 1e-3);
        assert_eq!(
            frenet_controller_signal_count(c.0, &mut count),
            FrenetStatus::Ok
        );
    }
    // λ-tracking: q_dot_ref, e_q_dot, e_q per joint, E_norm and K (the log's columns).
    let names: Vec<String> = (0..count)
        .map(|i| {
            let mut s: *const c_char = null();
            // SAFETY: a live handle, a writable out pointer; the name lives as long as ctrl.
            unsafe {
                assert_eq!(
                    frenet_controller_signal_name(c.0, i, &mut s),
                    FrenetStatus::Ok
                );
                CStr::from_ptr(s).to_str().unwrap().to_string()
            }
        })
        .collect();
    let expected: Vec<String> = reference
        .closed_loop()
        .controller
        .signals()
        .iter()
        .flat_map(|s| s.columns(n))
        .collect();
    assert_eq!(names, expected);
    assert!(names.contains(&"K".to_string()) && names.contains(&"q_dot_ref7".to_string()));
    let k_index = reference
        .closed_loop()
        .controller
        .state_names()
        .iter()
        .position(|s| s == "K")
        .unwrap();
    let mut u = vec![0.0; n];
    let mut sig = vec![0.0; count];
    let mut e_d = [0.0; 3];
    let mut t_prev = None;
    for (t, q, q_dot) in inputs(&sc, 300) {
        assert_eq!(
            c.tick(t, &q, &q_dot, &mut u),
            FrenetStatus::Ok,
            "{}",
            last_error()
        );
        if let Some(tp) = t_prev {
            reference.advance(t - tp);
        }
        t_prev = Some(t);
        let out = reference.tick(t, &q, &q_dot);
        // SAFETY: a live handle; outputs of the lengths passed.
        unsafe {
            assert_eq!(
                frenet_controller_signals(c.0, sig.as_mut_ptr(), count),
                FrenetStatus::Ok
            );
            assert_eq!(
                frenet_controller_path_error(c.0, e_d.as_mut_ptr(), 3),
                FrenetStatus::Ok
            );
        }
        // Bit for bit: the same code with the same numbers.
        assert_eq!(u.as_slice(), out.u.as_slice(), "u at t = {t}");
        assert_eq!(sig, out.signals, "signals at t = {t}");
        assert_eq!(e_d.as_slice(), out.e_d.as_slice());
        let mut k = 0.0;
        let mut s = 0.0;
        // SAFETY: a live handle, writable outputs.
        unsafe {
            assert_eq!(frenet_controller_gain_k(c.0, &mut k), FrenetStatus::Ok);
            assert_eq!(frenet_controller_s(c.0, &mut s), FrenetStatus::Ok);
        }
        assert_eq!(k, reference.states()[k_index]);
        assert_eq!(s, reference.s());
    }
    // The law moved: e_d is not zero, K adapted, u not constant.
    assert!(e_d.iter().any(|e| e.abs() > 1e-6));
    // Reset: back to the first tick's output.
    let first = inputs(&sc, 1).remove(0);
    let mut u0 = vec![0.0; n];
    // SAFETY: a live handle.
    assert_eq!(unsafe { frenet_controller_reset(c.0) }, FrenetStatus::Ok);
    c.tick(first.0, &first.1, &first.2, &mut u0);
    reference.reset();
    assert_eq!(
        u0.as_slice(),
        reference.tick(first.0, &first.1, &first.2).u.as_slice()
    );
}

#[test]
fn null_pointers_and_wrong_lengths_are_refused_with_a_message() {
    let c = Controller::new(&scenario_file());
    let q = [0.1; 7];
    let mut u = [0.0; 7];
    // SAFETY: every call passes NULL or valid pointers with their lengths; NULL is what is
    // tested.
    unsafe {
        let mut out = null_mut();
        assert_eq!(
            frenet_controller_create(null(), &mut out),
            FrenetStatus::ErrNull
        );
        assert!(out.is_null());
        assert!(
            last_error().contains("frenet_controller_create: scenario_path: NULL"),
            "{}",
            last_error()
        );
        let p = CString::new(scenario_file()).unwrap();
        assert_eq!(
            frenet_controller_create(p.as_ptr(), null_mut()),
            FrenetStatus::ErrNull
        );
        assert!(last_error().contains("out: NULL"));
        let s = frenet_controller_tick(
            null_mut(),
            0.0,
            q.as_ptr(),
            7,
            q.as_ptr(),
            7,
            u.as_mut_ptr(),
            7,
        );
        assert_eq!(s, FrenetStatus::ErrNull);
        assert!(last_error().contains("frenet_controller_tick: ctrl: NULL"));
        let s = frenet_controller_tick(c.0, 0.0, null(), 7, q.as_ptr(), 7, u.as_mut_ptr(), 7);
        assert_eq!(s, FrenetStatus::ErrNull);
        assert!(last_error().contains("q: NULL"));
        let s = frenet_controller_tick(c.0, 0.0, q.as_ptr(), 7, q.as_ptr(), 7, null_mut(), 7);
        assert_eq!(s, FrenetStatus::ErrNull);
        assert!(last_error().contains("u: NULL"));
        let s = frenet_controller_tick(c.0, 0.0, q.as_ptr(), 6, q.as_ptr(), 7, u.as_mut_ptr(), 7);
        assert_eq!(s, FrenetStatus::ErrLength);
        assert!(
            last_error().contains("q: length 6, expected 7"),
            "{}",
            last_error()
        );
        // u aliasing q: refused (Rust may not hold & and &mut to the same memory).
        let mut qu = [0.1; 7];
        let s = frenet_controller_tick(c.0, 0.0, qu.as_ptr(), 7, q.as_ptr(), 7, qu.as_mut_ptr(), 7);
        assert_eq!(s, FrenetStatus::ErrArgument);
        assert!(last_error().contains("u overlaps q"));
        let mut nan = q;
        nan[3] = f64::NAN;
        let s = frenet_controller_tick(c.0, 0.0, nan.as_ptr(), 7, q.as_ptr(), 7, u.as_mut_ptr(), 7);
        assert_eq!(s, FrenetStatus::ErrArgument);
        assert!(
            last_error().contains("q[3]: expected a finite number"),
            "{}",
            last_error()
        );
        let s = frenet_controller_tick(
            c.0,
            f64::INFINITY,
            q.as_ptr(),
            7,
            q.as_ptr(),
            7,
            u.as_mut_ptr(),
            7,
        );
        assert_eq!(s, FrenetStatus::ErrArgument);
        // Time must move forward.
        assert_eq!(c.tick(0.5, &q, &q, &mut u), FrenetStatus::Ok);
        assert_eq!(c.tick(0.5, &q, &q, &mut u), FrenetStatus::ErrArgument);
        assert!(
            last_error().contains("not after the previous tick's 0.5 s"),
            "{}",
            last_error()
        );
        let mut n = 0usize;
        assert_eq!(
            frenet_controller_joints(null(), &mut n),
            FrenetStatus::ErrNull
        );
        assert_eq!(
            frenet_controller_joints(c.0, null_mut()),
            FrenetStatus::ErrNull
        );
        assert_eq!(
            frenet_controller_signals(c.0, u.as_mut_ptr(), 7),
            FrenetStatus::ErrLength
        );
        let mut name = null();
        assert_eq!(
            frenet_controller_signal_name(c.0, 10_000, &mut name),
            FrenetStatus::ErrArgument
        );
        assert!(last_error().contains("index: 10000"));
        let mut e_d = [0.0; 3];
        assert_eq!(
            frenet_controller_path_error(c.0, e_d.as_mut_ptr(), 2),
            FrenetStatus::ErrLength
        );
        // Destroying NULL is a no-op.
        frenet_controller_destroy(null_mut());
        frenet_guards_destroy(null_mut());
        frenet_udp_robot_destroy(null_mut());
        // Misaligned pointers are refused, not dereferenced.
        let bytes = [0u8; 80];
        let odd = bytes.as_ptr().wrapping_add(1) as *const f64;
        let s = frenet_controller_tick(c.0, 1.0, odd, 7, q.as_ptr(), 7, u.as_mut_ptr(), 7);
        assert_eq!(s, FrenetStatus::ErrNull);
        assert!(last_error().contains("q: not aligned"));
    }
}

#[test]
fn a_bad_scenario_file_is_refused_naming_the_file_and_the_field() {
    let dir = std::env::temp_dir().join(format!("frenet-capi-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("bad.toml");
    let text = std::fs::read_to_string(scenario_file())
        .unwrap()
        .replace("k_p = 5.0", "k_p = -5.0");
    std::fs::write(&f, text).unwrap();
    let p = CString::new(f.to_str().unwrap()).unwrap();
    let mut c = null_mut();
    let mut g = null_mut();
    // SAFETY: NUL-terminated paths, writable out pointers.
    let (sc, sg) = unsafe {
        (
            frenet_controller_create(p.as_ptr(), &mut c),
            frenet_guards_create(p.as_ptr(), &mut g),
        )
    };
    let m = last_error();
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(sc, FrenetStatus::ErrScenario);
    assert_eq!(sg, FrenetStatus::ErrScenario);
    assert!(c.is_null() && g.is_null());
    assert!(m.starts_with("frenet_guards_create: "), "{m}");
    assert!(m.contains("bad.toml"), "{m}");
    assert!(m.contains("controller.dynamic.k_p"), "{m}");
    let missing = CString::new("/nonexistent/frenet/none.toml").unwrap();
    // SAFETY: as above.
    let s = unsafe { frenet_controller_create(missing.as_ptr(), &mut c) };
    assert_eq!(s, FrenetStatus::ErrScenario);
    assert!(
        last_error().contains("/nonexistent/frenet/none.toml"),
        "{}",
        last_error()
    );
}

fn guards() -> *mut FrenetGuards {
    let p = CString::new(scenario_file()).unwrap();
    let mut g = null_mut();
    // SAFETY: a NUL-terminated path, a writable out pointer.
    assert_eq!(
        unsafe { frenet_guards_create(p.as_ptr(), &mut g) },
        FrenetStatus::Ok
    );
    g
}

#[test]
fn the_guards_on_their_own_trip_with_named_reasons() {
    let g = guards();
    let sc = Scenario::from_file(std::path::Path::new(&scenario_file())).unwrap();
    let q0 = sc.q0().to_vec();
    let z = [0.0; 7];
    let nan_trip = FrenetTrip {
        reason: FrenetStopReason::Completed,
        joint: 99,
        value: 0.0,
        limit: 0.0,
    };
    // SAFETY: a live guards handle; every array 7 long as passed; writable trip.
    unsafe {
        let mut lim = std::mem::zeroed::<FrenetGuardLimits>();
        assert_eq!(frenet_guards_limits(g, &mut lim), FrenetStatus::Ok);
        assert_eq!((lim.n, lim.e_d_max, lim.stale_periods), (7, 0.05, 20));
        // The scenario's law: λ-tracking without k_max → the default 100.
        assert_eq!(lim.k_max, 100.0);
        let mut trip = nan_trip;
        let s =
            frenet_guards_check_state(g, q0.as_ptr(), 7, z.as_ptr(), 7, z.as_ptr(), 7, &mut trip);
        assert_eq!(s, FrenetStatus::Ok);
        assert_eq!(trip, nan_trip, "untouched when nothing trips");
        let mut fast = z;
        fast[4] = 100.0;
        let s = frenet_guards_check_state(
            g,
            q0.as_ptr(),
            7,
            fast.as_ptr(),
            7,
            z.as_ptr(),
            7,
            &mut trip,
        );
        assert_eq!(s, FrenetStatus::Tripped);
        assert_eq!(
            (trip.reason, trip.joint, trip.value),
            (FrenetStopReason::JointVelocity, 4, 100.0)
        );
        let name = CStr::from_ptr(frenet_stop_reason_name(trip.reason as i32));
        assert_eq!(name.to_str().unwrap(), "joint-velocity");
        // Command: clamped to the URDF effort (39 N·m on joint 1), or a stop under mode stop.
        let mut u = [50.0, 0.0, 0.0, 0.0, 0.0, 0.0, -20.0];
        let s = frenet_guards_check_command(
            g,
            u.as_mut_ptr(),
            7,
            null(),
            0,
            0.0,
            0.01,
            null(),
            &mut trip,
        );
        assert_eq!(s, FrenetStatus::Ok);
        assert_eq!((u[0], u[6]), (39.0, -9.0));
        let k = 150.0;
        let s =
            frenet_guards_check_command(g, u.as_mut_ptr(), 7, null(), 0, 0.0, 0.01, &k, &mut trip);
        assert_eq!(
            (s, trip.reason, trip.limit),
            (FrenetStatus::Tripped, FrenetStopReason::GainK, 100.0)
        );
        let s = frenet_guards_check_command(
            g,
            u.as_mut_ptr(),
            7,
            null(),
            0,
            0.0,
            0.06,
            null(),
            &mut trip,
        );
        assert_eq!(
            (s, trip.reason, trip.joint),
            (FrenetStatus::Tripped, FrenetStopReason::PathError, -1)
        );
        // Rate: 10⁴ N·m/s × 1 ms = 10 N·m per tick.
        let last = [0.0; 7];
        let mut v = [0.0, 11.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let s = frenet_guards_check_command(
            g,
            v.as_mut_ptr(),
            7,
            last.as_ptr(),
            7,
            1e-3,
            0.0,
            null(),
            &mut trip,
        );
        assert_eq!(
            (s, trip.reason, trip.joint),
            (FrenetStatus::Tripped, FrenetStopReason::TorqueRate, 1)
        );
        assert_eq!(frenet_guards_set_torque_rate(g, 2e4), FrenetStatus::Ok);
        let s = frenet_guards_check_command(
            g,
            v.as_mut_ptr(),
            7,
            last.as_ptr(),
            7,
            1e-3,
            0.0,
            null(),
            &mut trip,
        );
        assert_eq!(s, FrenetStatus::Ok);
        assert_eq!(
            frenet_guards_set_torque_rate(g, -1.0),
            FrenetStatus::ErrArgument
        );
        assert_eq!(
            frenet_guards_set_torque_mode(g, 7),
            FrenetStatus::ErrArgument
        );
        assert!(last_error().contains("mode: 7"));
        assert_eq!(
            frenet_guards_set_torque_mode(g, FrenetTorqueMode::Stop as i32),
            FrenetStatus::Ok
        );
        let mut u = [50.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let s = frenet_guards_check_command(
            g,
            u.as_mut_ptr(),
            7,
            null(),
            0,
            0.0,
            0.0,
            null(),
            &mut trip,
        );
        assert_eq!(
            (s, trip.reason, trip.value, trip.limit),
            (
                FrenetStatus::Tripped,
                FrenetStopReason::TorqueLimit,
                50.0,
                39.0
            )
        );
        assert_eq!(frenet_guards_set_e_d_max(g, 0.1), FrenetStatus::Ok);
        // The bounded stop's torque: ĝ − D q̇ within the limits, rate-limited from u_last.
        let grav = [1.0, 30.0, 0.0, 5.0, 0.0, 1.0, 0.0];
        let q_dot = [0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let mut u = [0.0; 7];
        let s = frenet_guards_stop_command(
            g,
            grav.as_ptr(),
            7,
            q_dot.as_ptr(),
            7,
            last.as_ptr(),
            7,
            1e-3,
            u.as_mut_ptr(),
            7,
        );
        assert_eq!(s, FrenetStatus::Ok);
        // Joint 2: ĝ − 5·1 = 25, rate-limited to 2·10⁴ × 1 ms = 20 from 0.
        assert_eq!(u, [1.0, 20.0, 0.0, 5.0, 0.0, 1.0, 0.0]);
        let s =
            frenet_guards_check_state(g, q0.as_ptr(), 7, z.as_ptr(), 6, z.as_ptr(), 7, &mut trip);
        assert_eq!(s, FrenetStatus::ErrLength);
        let s =
            frenet_guards_check_state(g, q0.as_ptr(), 7, z.as_ptr(), 7, z.as_ptr(), 7, null_mut());
        assert_eq!(s, FrenetStatus::ErrNull);
        frenet_guards_destroy(g);
    }
    // Every reason has its frenet-rt name; other codes have none.
    for code in 0..15 {
        let r = FrenetStopReason::from_code(code).unwrap();
        let name = frenet_stop_reason_name(code);
        assert!(!name.is_null());
        // SAFETY: a static NUL-terminated string.
        let name = unsafe { CStr::from_ptr(name) }.to_str().unwrap();
        assert_eq!(name, frenet_rt::StopReason::from(r).as_str());
    }
    assert!(frenet_stop_reason_name(15).is_null());
    assert!(frenet_stop_reason_name(-1).is_null());
}

#[test]
fn a_tick_with_its_guards_allocates_nothing() {
    assert!(frenet_alloc_count::is_installed());
    let sc = Scenario::from_file(std::path::Path::new(&scenario_file())).unwrap();
    let c = Controller::new(&scenario_file());
    let g = guards();
    let ticks = inputs(&sc, 400);
    let mut u = [0.0; 7];
    let mut u_last = [0.0; 7];
    let mut grav = [0.0; 7];
    let mut sig = [0.0; 64];
    let mut count = 0;
    let mut e_d = [0.0; 3];
    let tau = [0.0; 7];
    // SAFETY: live handles; every array as long as passed.
    unsafe { frenet_controller_signal_count(c.0, &mut count) };
    let mut run = |range: std::ops::Range<usize>| {
        let before = frenet_alloc_count::thread_allocations();
        for (t, q, q_dot) in &ticks[range] {
            let mut trip = std::mem::MaybeUninit::<FrenetTrip>::uninit();
            let mut k = 0.0;
            // SAFETY: as above; trip is written, never read, by the checks.
            unsafe {
                assert_eq!(
                    frenet_guards_check_state(
                        g,
                        q.as_ptr(),
                        7,
                        q_dot.as_ptr(),
                        7,
                        tau.as_ptr(),
                        7,
                        trip.as_mut_ptr()
                    ),
                    FrenetStatus::Ok
                );
                assert_eq!(c.tick(*t, q, q_dot, &mut u), FrenetStatus::Ok);
                frenet_controller_path_error(c.0, e_d.as_mut_ptr(), 3);
                frenet_controller_signals(c.0, sig.as_mut_ptr(), count);
                frenet_controller_gain_k(c.0, &mut k);
                let e = (e_d[0] * e_d[0] + e_d[1] * e_d[1] + e_d[2] * e_d[2]).sqrt();
                frenet_guards_check_command(
                    g,
                    u.as_mut_ptr(),
                    7,
                    u_last.as_ptr(),
                    7,
                    1e-3,
                    e,
                    &k,
                    trip.as_mut_ptr(),
                );
                frenet_controller_gravity(c.0, q.as_ptr(), 7, grav.as_mut_ptr(), 7);
                frenet_guards_stop_command(
                    g,
                    grav.as_ptr(),
                    7,
                    q_dot.as_ptr(),
                    7,
                    u_last.as_ptr(),
                    7,
                    1e-3,
                    u.as_mut_ptr(),
                    7,
                );
            }
            u_last.copy_from_slice(&u);
        }
        frenet_alloc_count::thread_allocations() - before
    };
    // The first tick may set up lazily; then none.
    run(0..1);
    let a = run(1..400);
    assert_eq!(a, 0, "{a} allocations in 399 ticks");
    // SAFETY: the handle from create, destroyed once.
    unsafe { frenet_guards_destroy(g) };
}

#[test]
fn the_udp_client_talks_to_arm_sims_server() {
    let sc = Scenario::from_file(std::path::Path::new(&scenario_file())).unwrap();
    let sock = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    let addr = sock.local_addr().unwrap();
    let plant = frenet_rt::plant::PlantSim::from_scenario(&sc);
    let server = std::thread::spawn(move || {
        frenet_rt::udp::serve(
            &sock,
            plant,
            1e-3,
            std::time::Duration::from_secs(5),
            frenet_rt::faults::SimFaults::default(),
        )
        .unwrap()
    });
    let a = CString::new(addr.to_string()).unwrap();
    let mut r = null_mut();
    // SAFETY: NUL-terminated addresses, writable outputs, arrays as long as passed.
    unsafe {
        let far = CString::new("192.168.1.10:9").unwrap();
        assert_eq!(
            frenet_udp_robot_connect(far.as_ptr(), 7, &mut r),
            FrenetStatus::ErrArgument
        );
        assert!(last_error().contains("loopback"), "{}", last_error());
        assert_eq!(
            frenet_udp_robot_connect(a.as_ptr(), 0, &mut r),
            FrenetStatus::ErrArgument
        );
        assert_eq!(
            frenet_udp_robot_connect(a.as_ptr(), 7, &mut r),
            FrenetStatus::Ok
        );
        let (mut seq, mut t) = (0u64, 0.0);
        let (mut q, mut q_dot, mut tau) = ([0.0; 7], [0.0; 7], [0.0; 7]);
        let (qp, qdp, tp) = (q.as_mut_ptr(), q_dot.as_mut_ptr(), tau.as_mut_ptr());
        let read =
            |seq: &mut u64, t: &mut f64| frenet_udp_robot_read(r, seq, t, qp, 7, qdp, 7, tp, 7);
        let start = std::time::Instant::now();
        while read(&mut seq, &mut t) != FrenetStatus::Ok {
            assert!(start.elapsed().as_secs() < 5, "no state from the server");
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
        let first = seq;
        // Nothing newer right after a read (the server sends one per ms).
        let again = read(&mut seq, &mut t);
        assert!(again == FrenetStatus::NoState || seq > first);
        assert_eq!(q.as_slice(), sc.q0());
        let u = [1.0; 7];
        assert_eq!(
            frenet_udp_robot_send_torque(r, 1, u.as_ptr(), 7),
            FrenetStatus::Ok
        );
        let bad = [f64::NAN; 7];
        assert_eq!(
            frenet_udp_robot_send_torque(r, 2, bad.as_ptr(), 7),
            FrenetStatus::ErrArgument
        );
        assert_eq!(
            frenet_udp_robot_send_torque(r, 2, u.as_ptr(), 6),
            FrenetStatus::ErrLength
        );
        while seq < first + 5 {
            read(&mut seq, &mut t);
            assert!(start.elapsed().as_secs() < 5);
        }
        assert!(t > 0.0);
        assert_eq!(frenet_udp_robot_hold(r), FrenetStatus::Ok);
        frenet_udp_robot_destroy(r);
    }
    let rep = server.join().unwrap();
    // hello, one torque, hold, bye (the NaN and short commands never left).
    assert_eq!(rep.commands, 4);
    assert!(rep.held && rep.states_sent >= 5);
}
