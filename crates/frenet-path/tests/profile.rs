//! Speed profiles: ∫ṡ matches s_at, s̈ matches dṡ/dt, stop-at-end lands on s_end.

use frenet_path::{Domain, ProfileSpec};

fn finite(len: f64) -> Domain {
    Domain {
        s_start: 1.0,
        s_end: 1.0 + len,
    }
}

/// Composite Simpson of ṡ over [0, t] with many panels (independent of the closed form).
fn integrate(p: &frenet_path::SpeedProfile, t: f64) -> f64 {
    let n = 20_000;
    let h = t / n as f64;
    let mut acc = p.s_dot(0.0) + p.s_dot(t);
    for i in 1..n {
        acc += if i % 2 == 1 { 4.0 } else { 2.0 } * p.s_dot(h * i as f64);
    }
    acc * h / 3.0
}

fn check_consistency(p: &frenet_path::SpeedProfile, t_max: f64) {
    for i in 1..=40 {
        let t = t_max * i as f64 / 40.0;
        let s = integrate(p, t);
        assert!(
            (s - p.s_at(t)).abs() < 1e-9,
            "∫ṡ = {s} vs s_at = {} at t = {t}",
            p.s_at(t)
        );
        let h = 1e-5;
        let fd = (p.s_dot(t + h) - p.s_dot(t - h)) / (2.0 * h);
        assert!((fd - p.s_ddot(t)).abs() < 1e-6, "s̈ at t = {t}");
    }
}

#[test]
fn constant_profile() {
    let p = ProfileSpec::Constant { s_dot: 0.25 }
        .build(finite(2.0))
        .unwrap();
    assert_eq!(p.s_dot(10.0), 0.25);
    assert_eq!(p.s_ddot(10.0), 0.0);
    assert!((p.s_at(30.0) - 7.5).abs() < 1e-12);
    check_consistency(&p, 30.0);
}

#[test]
fn ramp_profile_is_smooth_and_reaches_cruise() {
    let p = ProfileSpec::Ramp {
        s_dot: 0.3,
        t_ramp: 2.0,
    }
    .build(finite(5.0))
    .unwrap();
    assert_eq!(p.s_dot(0.0), 0.0);
    assert_eq!(p.s_ddot(0.0), 0.0);
    assert!(
        (p.s_dot(1.0) - 0.15).abs() < 1e-15,
        "half speed at half ramp"
    );
    assert_eq!(p.s_dot(2.0), 0.3);
    assert!(
        p.s_ddot(2.0).abs() < 1e-15,
        "s̈ continuous at the end of the ramp"
    );
    // s̈ is continuous: no jump across the ramp ends.
    for t in [0.0, 2.0] {
        assert!((p.s_ddot(t + 1e-9) - p.s_ddot(t - 1e-9)).abs() < 1e-6);
    }
    check_consistency(&p, 6.0);
}

#[test]
fn stop_at_end_lands_on_s_end_and_stays() {
    let len = 7.5;
    let p = ProfileSpec::StopAtEnd {
        s_dot: 0.25,
        t_ramp: 4.0,
    }
    .build(finite(len))
    .unwrap();
    let t_end = p.t_end().unwrap();
    // Ramps cover 0.25·4 = 1 m in total, cruise 6.5 m at 0.25 m/s = 26 s, plus 8 s of ramps.
    assert!((t_end - 34.0).abs() < 1e-12);
    assert_eq!(p.s_at(t_end), len);
    assert_eq!(p.s_at(t_end + 100.0), len);
    assert_eq!(p.s_dot(t_end + 1.0), 0.0);
    assert!(p.s_dot(t_end).abs() < 1e-15);
    assert!((integrate(&p, t_end) - len).abs() < 1e-9);
    assert!((p.s_at(t_end - 1e-9) - len).abs() < 1e-9);
    check_consistency(&p, 40.0);
}

#[test]
fn stop_at_end_refusals_name_the_field() {
    let spec = ProfileSpec::StopAtEnd {
        s_dot: 0.25,
        t_ramp: 4.0,
    };
    let e = spec
        .build(Domain {
            s_start: 0.0,
            s_end: f64::INFINITY,
        })
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("path.profile.type") && e.contains("endless"),
        "{e}"
    );
    let e = spec.build(finite(0.5)).unwrap_err().to_string();
    assert!(
        e.contains("path.profile.t_ramp") && e.contains("too short"),
        "{e}"
    );
    let e = ProfileSpec::Constant { s_dot: -1.0 }
        .build(finite(1.0))
        .unwrap_err()
        .to_string();
    assert!(e.contains("path.profile.s_dot"), "{e}");
}
