//! Formula curves: the helix as formulas equals the built-in helix; arc length is accurate.

use std::collections::BTreeMap;

use frenet_path::{ArcLength, Curve, CurveSpec, Formula, PathSpec};

fn formula_spec(x: &str, y: &str, z: &str, t0: f64, t1: f64, params: &[(&str, f64)]) -> PathSpec {
    let mut spec = PathSpec::paper_helix();
    spec.curve = CurveSpec::Formula {
        x: x.into(),
        y: y.into(),
        z: z.into(),
        t0,
        t1,
        params: params.iter().map(|(k, v)| (k.to_string(), *v)).collect(),
    };
    spec
}

#[test]
fn formula_helix_equals_builtin_over_two_turns() {
    // t is the turning angle: s = c·t, two turns are t ∈ [0, 4π].
    let spec = formula_spec(
        "a*cos(t)",
        "a*sin(t)",
        "b*t",
        0.0,
        4.0 * std::f64::consts::PI,
        &[("a", 0.5), ("b", 0.05)],
    );
    let f = spec.build().unwrap();
    let h = PathSpec::paper_helix().build().unwrap();
    let c = 0.5f64.hypot(0.05);
    let len = f.domain().s_end;
    assert!(
        (len - 4.0 * std::f64::consts::PI * c).abs() < 1e-10,
        "length {len}"
    );
    for i in 0..=1000 {
        let s = len * i as f64 / 1000.0;
        let (a, b) = (f.frame(s), h.frame(s));
        assert!((a.r - b.r).norm() < 1e-9, "r at s = {s}");
        assert!((a.s_mat() - b.s_mat()).abs().max() < 1e-9, "S at s = {s}");
        assert!((a.kappa - b.kappa).abs() < 1e-9, "κ at s = {s}");
        assert!((a.tau - b.tau).abs() < 1e-9, "τ at s = {s}");
        assert!((f.point(s).r1.norm() - 1.0).abs() < 1e-9);
    }
    assert!((f.report().kappa_min.value - 0.5 / (c * c)).abs() < 1e-9);
}

/// An elliptic helix whose speed |r′(t)| varies: x = 0.5 cos t, y = 0.3 sin t, z = 0.05 t.
fn ellipse_speed(t: f64) -> f64 {
    let (s, c) = t.sin_cos();
    ((0.5 * s).powi(2) + (0.3 * c).powi(2) + 0.05f64.powi(2)).sqrt()
}

#[test]
fn arc_length_is_inverted_accurately_with_unit_speed() {
    let params = BTreeMap::new();
    let f = Formula::new("0.5*cos(t)", "0.3*sin(t)", "0.05*t", 0.0, 8.0, &params).unwrap();
    let arc = ArcLength::new(f).unwrap();
    // Independent reference: composite Simpson on the closed-form speed, 2·10⁵ panels.
    let simpson = |t: f64| {
        let n = 200_000;
        let h = t / n as f64;
        let mut acc = ellipse_speed(0.0) + ellipse_speed(t);
        for i in 1..n {
            acc += if i % 2 == 1 { 4.0 } else { 2.0 } * ellipse_speed(h * i as f64);
        }
        acc * h / 3.0
    };
    let len = arc.length();
    assert!((len - simpson(8.0)).abs() < 1e-10, "length");
    for i in 0..=20 {
        let s = len * i as f64 / 20.0;
        let t = arc.t_at_s(s);
        assert!((simpson(t) - s).abs() <= 1e-10, "s(t(s)) − s at s = {s}");
    }
    // |r′(s)| = 1, and r″, r‴ equal central differences of r′, r″ in s.
    let h = 1e-5;
    for i in 1..200 {
        let s = len * i as f64 / 200.0;
        let p = arc.eval(s);
        assert!((p.r1.norm() - 1.0).abs() < 1e-9, "|r′| at s = {s}");
        let d1 = (arc.eval(s + h).r - arc.eval(s - h).r) / (2.0 * h);
        let d2 = (arc.eval(s + h).r1 - arc.eval(s - h).r1) / (2.0 * h);
        let d3 = (arc.eval(s + h).r2 - arc.eval(s - h).r2) / (2.0 * h);
        assert!((d1 - p.r1).norm() < 1e-6, "r′ at s = {s}");
        assert!((d2 - p.r2).norm() < 1e-6, "r″ at s = {s}");
        assert!(
            (d3 - p.r3).norm() < 1e-6,
            "r‴ at s = {s}: {:e}",
            (d3 - p.r3).norm()
        );
    }
}

#[test]
fn formula_curve_obeys_eq3_and_reports_its_ranges() {
    let spec = formula_spec(
        "0.5*cos(t)",
        "0.3*sin(t)",
        "0.05*t + 0.01*t^2",
        0.0,
        6.0,
        &[],
    );
    let p = spec.build().unwrap();
    let h = 1e-4;
    let len = p.domain().s_end;
    for i in 1..100 {
        let s = len * i as f64 / 100.0;
        let ds = (p.frame(s + h).s_mat() - p.frame(s - h).s_mat()) / (2.0 * h);
        let f = p.frame(s);
        assert!((ds - f.s_mat() * f.w()).abs().max() < 1e-6, "at s = {s}");
        assert!((f.s_mat().determinant() - 1.0).abs() < 1e-12);
    }
    let r = p.report();
    assert!(!r.periodic && r.length == len);
    // κ of the ellipse-like curve is largest near the ends of the major axis (t = 0, π, 2π).
    assert!(r.kappa_max.value > r.kappa_min.value);
    let t = r.kappa_max.t.unwrap();
    let m = (t / std::f64::consts::PI).round();
    assert!(
        (t - m * std::f64::consts::PI).abs() < 0.3,
        "κ max at t = {t}"
    );
    // The reported extremum is at least as extreme as every sample.
    for i in 0..=500 {
        let k = p.frame(len * i as f64 / 500.0).kappa;
        assert!(k <= r.kappa_max.value + 1e-12 && k >= r.kappa_min.value - 1e-12);
    }
}
