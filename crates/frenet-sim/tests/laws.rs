//! The rival laws against properties and closed forms: computed torque makes the joint error
//! obey ë + K_d ė + K_p e = 0, PD + gravity regulates a set point to zero static error, PID's
//! integral finds the gravity load of a plant heavier than the model (at rest), the
//! analytic q̈_ref is the time derivative of q̇_ref, and every law steps without allocating.

use frenet_sim::{RunResult, Scenario, TerminationKind, simulate};

mod common;
use common::column;

const LAMBDA: &str = "type = \"lambda-tracking\"\nk_p = 5.0\nk_d = 5.0\nlambda = 0.1\nk0 = 1.0";

/// A shipped scenario with `[controller.dynamic]` replaced and text edits applied.
fn with_law(file: &str, law: &str, edits: &[(&str, &str)]) -> Scenario {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(file);
    let mut text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains(LAMBDA), "{file}: the λ-tracking section");
    text = text.replacen(LAMBDA, law, 1);
    for (from, to) in edits {
        assert!(text.contains(from), "{from}");
        text = text.replacen(from, to, 1);
    }
    Scenario::from_toml(&text, file, "law", path.parent()).unwrap()
}

/// Critically damped: K_p = ω², K_d = 2ω with ω = 10 1/s.
const CT: &str = "type = \"computed-torque\"\nk_p = 100.0\nk_d = 20.0";
const OMEGA: f64 = 10.0;

/// e(t) = ė(0)·t·e^{−ωt} and ė(t) = ė(0)(1 − ωt)e^{−ωt}: the solution of
/// ë + 2ωė + ω²e = 0 from e(0) = 0 (the integral state starts at zero).
fn closed_form(e_dot0: f64, t: f64) -> (f64, f64) {
    let x = (-OMEGA * t).exp();
    (e_dot0 * t * x, e_dot0 * (1.0 - OMEGA * t) * x)
}

/// The largest deviation of e_q and ė_q from the closed form over the run, and the largest |e_q|.
fn ct_deviation(r: &RunResult) -> (f64, f64, f64) {
    let t = column(r, "t");
    let (mut de, mut de_dot, mut e_max) = (0.0_f64, 0.0_f64, 0.0_f64);
    for j in 1..=7 {
        let e = column(r, &format!("e_q{j}"));
        let e_dot = column(r, &format!("e_q_dot{j}"));
        let e_dot0 = e_dot[0];
        for k in 0..t.len() {
            let (ce, ce_dot) = closed_form(e_dot0, t[k]);
            de = de.max((e[k] - ce).abs());
            de_dot = de_dot.max((e_dot[k] - ce_dot).abs());
            e_max = e_max.max(ce.abs());
        }
    }
    (de, de_dot, e_max)
}

#[test]
fn computed_torque_error_follows_the_closed_form_under_radau5() {
    let s = with_law(
        "paper-helix.toml",
        CT,
        &[
            ("duration = 30.0", "duration = 1.0"),
            (
                "integrator = \"semi-implicit\"\nstep = 0.001",
                "integrator = \"radau5\"\nrtol = 1e-10\natol = 1e-12",
            ),
        ],
    );
    let r = simulate(&s, true, &mut |_| {});
    assert!(r.termination.is_completed(), "{}", r.termination);
    let (de, de_dot, e_max) = ct_deviation(&r);
    // ė(0) = −q̇_ref(0) ≈ 0.43 rad/s on joint 1: e peaks at ė(0)/(ωe) ≈ 16 mrad.
    assert!(
        e_max > 1e-2,
        "the test must start from a real error: {e_max}"
    );
    assert!(de < 1e-6, "|e_q − closed form| = {de:e} rad");
    assert!(de_dot < 1e-5, "|ė_q − closed form| = {de_dot:e} rad/s");
}

#[test]
fn computed_torque_compensating_the_plants_friction_keeps_the_closed_form() {
    // The plant has viscous and (smoothed) Coulomb friction; the law's nominal model is the
    // same: the compensation cancels it, and the error obeys the closed form again. Without
    // it the friction is an unmodelled torque and the error leaves the closed form.
    let plant = "[plant]\nfriction_viscous = [0.5, 0.5, 0.5, 0.5, 0.2, 0.2, 0.2]\nfriction_coulomb = 0.3\nfriction_v_s = 0.05\n\n[simulation]";
    let run = |law: &str| {
        let s = with_law(
            "paper-helix.toml",
            law,
            &[
                ("duration = 30.0", "duration = 1.0"),
                (
                    "integrator = \"semi-implicit\"\nstep = 0.001",
                    "integrator = \"radau5\"\nrtol = 1e-10\natol = 1e-12",
                ),
                ("[simulation]", plant),
            ],
        );
        let r = simulate(&s, true, &mut |_| {});
        assert!(r.termination.is_completed(), "{}", r.termination);
        ct_deviation(&r)
    };
    let compensated = format!(
        "{CT}\nfriction_viscous = [0.5, 0.5, 0.5, 0.5, 0.2, 0.2, 0.2]\nfriction_coulomb = 0.3\nfriction_v_s = 0.05"
    );
    let (de, de_dot, e_max) = run(&compensated);
    assert!(e_max > 1e-2, "a real error to follow: {e_max}");
    assert!(
        de < 1e-6,
        "|e_q − closed form| = {de:e} rad with compensation"
    );
    assert!(
        de_dot < 1e-5,
        "|ė_q − closed form| = {de_dot:e} rad/s with compensation"
    );
    let (de_off, _, _) = run(CT);
    eprintln!("friction: |Δe_q| = {de:e} rad compensated, {de_off:e} rad not (peak e {e_max:e})");
    assert!(
        de_off > 1e3 * de && de_off > 1e-4,
        "without compensation the friction must show: {de_off:e} rad (with: {de:e})"
    );
}

#[test]
fn computed_torque_at_the_semi_implicit_step_converges_at_first_order() {
    let deviation = |step: &str| {
        let s = with_law(
            "paper-helix.toml",
            CT,
            &[
                ("duration = 30.0", "duration = 1.0"),
                ("step = 0.001", step),
            ],
        );
        let r = simulate(&s, true, &mut |_| {});
        assert!(r.termination.is_completed(), "{}", r.termination);
        ct_deviation(&r)
    };
    let (de_1ms, _, e_max) = deviation("step = 0.001");
    let (de_half, _, _) = deviation("step = 0.0005");
    // The 1 kHz step's bound: 4.1 % of the peak joint error was measured (ω h = 0.01); 5 % is
    // that with a margin (empirical, docs/scenario.md), the first order below is the property.
    assert!(
        de_1ms < 0.05 * e_max,
        "|e_q − closed form| = {de_1ms:e} rad, peak {e_max:e}"
    );
    // First order: halving the step halves the error.
    let ratio = de_1ms / de_half;
    assert!(
        (1.8..2.2).contains(&ratio),
        "error ratio {ratio} for h and h/2"
    );
}

#[test]
fn the_analytic_q_ddot_ref_is_the_time_derivative_of_q_dot_ref() {
    // A spline (κ, τ vary), the stop-at-end profile inside its ramp (s̈ ≠ 0), a moving arm.
    let s = with_law("spline-wave.toml", CT, &[]);
    let mut sim = s.simulation();
    for _ in 0..400 {
        sim.step().unwrap();
    }
    let (t, x) = (sim.t(), sim.x().to_vec());
    let cl = sim.closed_loop_mut();
    let l = cl.layout;
    let n = l.n;
    assert!(
        x[l.q_dot()].iter().any(|v| v.abs() > 1e-2),
        "the arm must move"
    );
    cl.control(t, &x);
    let q_ddot_ref = cl.out.signals[3 * n..4 * n].to_vec();
    let s_dot = cl.s_dot;
    // q̇_ref at (q + ε q̇, s + ε ṡ + ε² s̈/2, t + ε): a central difference in ε.
    let s_ddot = cl.path.profile().s_ddot(t);
    let mut q_dot_ref_at = |eps: f64| -> Vec<f64> {
        let mut xe = x.clone();
        for i in 0..n {
            xe[i] += eps * x[n + i];
        }
        xe[l.s()] += eps * s_dot + 0.5 * eps * eps * s_ddot;
        cl.control(t + eps, &xe);
        cl.out.signals[..n].to_vec()
    };
    let h = 1e-5;
    let (p, m) = (q_dot_ref_at(h), q_dot_ref_at(-h));
    for i in 0..n {
        let fd = (p[i] - m[i]) / (2.0 * h);
        assert!(
            (q_ddot_ref[i] - fd).abs() < 1e-5 * (1.0 + fd.abs()),
            "joint {}: analytic {} vs central difference {fd}",
            i + 1,
            q_ddot_ref[i]
        );
    }
}

#[test]
fn pd_gravity_regulates_a_set_point_to_zero_static_error() {
    // A path that stops (stop-at-end): after t ≈ 2.5 s the reference is a fixed point.
    let law = "type = \"pd-gravity\"\nk_p = 100.0\nk_d = 20.0";
    let s = with_law(
        "paper-helix.toml",
        law,
        &[
            (
                "type = \"helix\"\na = 0.5\nb = 0.05",
                "type = \"formula\"\nx = \"0.5 * cos(t)\"\ny = \"0.5 * sin(t)\"\nz = \"0.05 * t\"\nt0 = 0.0\nt1 = 1.0",
            ),
            (
                "type = \"constant\"\ns_dot = 0.25",
                "type = \"stop-at-end\"\ns_dot = 0.25\nt_ramp = 0.5",
            ),
            ("duration = 30.0", "duration = 8.0"),
        ],
    );
    let r = simulate(&s, true, &mut |_| {});
    assert!(r.termination.is_completed(), "{}", r.termination);
    let e = column(&r, "e_d_norm");
    let q_dot1 = column(&r, "q_dot1");
    let last = e.len() - 1;
    assert!(e[0] > 1e-4, "it starts off the set point: {}", e[0]);
    assert!(e[last] < 1e-7, "static error {:e} m", e[last]);
    assert!(q_dot1[last].abs() < 1e-6, "still moving: {}", q_dot1[last]);
}

#[test]
fn pid_finds_the_gravity_load_of_a_heavier_plant_in_its_integral() {
    // The stopping path of the PD + gravity test, on a plant 30 % heavier than the model (PID
    // uses no model): at rest the task error vanishes, e_q → 0, and the integral term alone holds
    // the plant's gravity load, −K_i ∫e_q dt = g_plant(q*).
    let k_i = 50.0;
    let law = format!("type = \"pid\"\nk_p = 100.0\nk_i = {k_i:?}\nk_d = 20.0");
    let s = with_law(
        "paper-helix.toml",
        &law,
        &[
            (
                "type = \"helix\"\na = 0.5\nb = 0.05",
                "type = \"formula\"\nx = \"0.5 * cos(t)\"\ny = \"0.5 * sin(t)\"\nz = \"0.05 * t\"\nt0 = 0.0\nt1 = 1.0",
            ),
            (
                "type = \"constant\"\ns_dot = 0.25",
                "type = \"stop-at-end\"\ns_dot = 0.25\nt_ramp = 0.5",
            ),
            ("[robot]", "[plant]\nmass_scale = 1.3\n\n[robot]"),
            ("duration = 30.0", "duration = 40.0"),
        ],
    );
    let r = simulate(&s, true, &mut |_| {});
    assert!(r.termination.is_completed(), "{}", r.termination);
    let last = column(&r, "t").len() - 1;
    let at_end = |name: &str| column(&r, name)[last];
    let n = 7;
    let q: Vec<f64> = (1..=n).map(|i| at_end(&format!("q{i}"))).collect();
    let mut data = s.plant_model().new_data();
    let g = frenet_robot::gravity(s.plant_model(), &mut data, &q).clone();
    let g_norm = g.norm();
    assert!(g_norm > 1.0, "a gravity load to hold: ‖g‖ = {g_norm}");
    assert!(
        at_end("e_d_norm") < 1e-7,
        "static task error {:e} m",
        at_end("e_d_norm")
    );
    for i in 1..=n {
        let (e_q, e_int, u) = (
            at_end(&format!("e_q{i}")),
            at_end(&format!("e_q_int{i}")),
            at_end(&format!("u{i}")),
        );
        let g_i = g[i - 1];
        assert!(e_q.abs() < 1e-5, "joint {i}: e_q = {e_q:e} rad");
        assert!(
            (-k_i * e_int - g_i).abs() < 1e-3 * g_norm,
            "joint {i}: −K_i ∫e_q = {} against g = {g_i}",
            -k_i * e_int
        );
        assert!(
            (u - g_i).abs() < 1e-3 * g_norm,
            "joint {i}: u = {u} against g = {g_i}"
        );
    }
    // The model is not what the integral found: the nominal load differs by the 30 %.
    let mut nominal = s.model().new_data();
    let g_nominal = frenet_robot::gravity(s.model(), &mut nominal, &q).clone();
    assert!((g_nominal * 1.3 - &g).norm() < 1e-9 * g_norm);
}

#[test]
fn pid_holds_the_path_and_every_law_completes_the_paper_case() {
    for law in [
        "type = \"pd-gravity\"\nk_p = 100.0\nk_d = 20.0",
        "type = \"pid\"\nk_p = 100.0\nk_i = 50.0\nk_d = 20.0",
        CT,
    ] {
        let s = with_law(
            "paper-helix.toml",
            law,
            &[("duration = 30.0", "duration = 3.0")],
        );
        let r = simulate(&s, false, &mut |_| {});
        assert_eq!(
            r.termination.kind,
            TerminationKind::Completed,
            "{law}: {}",
            r.termination
        );
        let after = r.metrics.e_d_norm.after(1.0).unwrap().max.unwrap();
        assert!(after < 1e-3, "{law}: max ‖e_d‖ after 1 s = {after:e}");
        // No band is claimed by these laws, and K is not among their signals.
        assert!(r.metrics.bands.is_empty(), "{law}");
        assert!(r.metrics.signal("K").is_none(), "{law}");
    }
}

#[test]
fn the_shootout_scenarios_load_and_differ_from_the_paper_case_only_in_the_law() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let paper = Scenario::from_file(&dir.join("paper-helix.toml")).unwrap();
    let mut laws = Vec::new();
    for law in ["lambda-tracking", "pd-gravity", "pid", "computed-torque"] {
        let s = Scenario::from_file(&dir.join(format!("shootout/{law}.toml"))).unwrap();
        assert_eq!(s.dynamic().name(), law);
        assert_eq!(
            (s.q0().to_vec(), s.k_k(), s.duration()),
            (paper.q0().to_vec(), paper.k_k(), 30.0)
        );
        assert_eq!(s.path(), paper.path(), "{law}");
        assert_eq!(s.integrator(), paper.integrator(), "{law}");
        laws.push(s.dynamic().clone());
    }
    assert_eq!(
        &laws[0],
        paper.dynamic(),
        "the λ-tracking entry is the paper's law"
    );
}

#[test]
fn the_error_slowdown_path_speed_waits_for_the_arm() {
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/helix-off-path.toml");
    let text = std::fs::read_to_string(&file).unwrap();
    let slow_text = text.replacen(
        "k_k = 10.0",
        "k_k = 10.0\npath_speed = { type = \"error-slowdown\", e_ref = 0.005 }",
        1,
    );
    let load = |t: &str| {
        let t = t.replacen("duration = 30.0", "duration = 3.0", 1);
        Scenario::from_toml(&t, "off.toml", "off", file.parent()).unwrap()
    };
    let (open, slow) = (
        simulate(&load(&text), true, &mut |_| {}),
        simulate(&load(&slow_text), true, &mut |_| {}),
    );
    assert!(slow.termination.is_completed(), "{}", slow.termination);
    let (s_dot_d, t) = (column(&open, "s_dot"), column(&open, "t"));
    let (s_dot, e, s) = (
        column(&slow, "s_dot"),
        column(&slow, "e_d_norm"),
        column(&slow, "s"),
    );
    assert_eq!(column(&slow, "t"), t);
    // ṡ = φ(‖e_d‖)·ṡ_d(t) with φ = 1 / (1 + (‖e_d‖/e_ref)²), at every sample (ṡ_d: the
    // open-loop run's profile).
    for k in 0..t.len() {
        let phi = 1.0 / (1.0 + (e[k] / 0.005).powi(2));
        assert!((s_dot[k] - phi * s_dot_d[k]).abs() < 1e-15, "t = {}", t[k]);
    }
    // s is integrated in the state: it lags the open-loop s while the arm is far off the path.
    let s_open = column(&open, "s");
    let k1 = t.iter().position(|&x| x >= 1.0).unwrap();
    assert!(s[k1] < 0.5 * s_open[k1], "{} vs {}", s[k1], s_open[k1]);
    let ds: f64 = s_dot.iter().take(k1).sum::<f64>() * 1e-3;
    assert!((s[k1] - ds).abs() < 2e-3, "s = {} vs ∫ṡ ≈ {ds}", s[k1]);
    // Computed torque's q̈_ref assumes ṡ = ṡ_d: refused with the law by name.
    let ct = slow_text.replacen(LAMBDA, CT, 1);
    let e = Scenario::from_toml(&ct, "off.toml", "off", file.parent()).unwrap_err();
    assert_eq!(e.field, "controller.kinematic.path_speed");
}
