//! The closed loop on the paper's case: stability of the integrators, agreement of the fast
//! default with the reference, the properties of eqs. (15) and (18), determinism.

use frenet_sim::integrators::OdeSystem;
use frenet_sim::integrators::rk4::Rk4;
use frenet_sim::{Scenario, Simulation, TerminationKind, simulate};

mod common;
use common::{column, scenario};

#[test]
fn kinematic_only_loop_decays_as_eq_15_on_the_gen3() {
    // q̇ = q̇_ref imposed exactly: only (q, s) evolve.
    struct Kinematic(Simulation);
    impl OdeSystem for Kinematic {
        fn dim(&self) -> usize {
            8
        }
        fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
            let cl = self.0.closed_loop_mut();
            let l = cl.layout;
            let mut full = vec![0.0; l.dim()];
            full[l.q()].copy_from_slice(&x[..7]);
            full[l.states().start + 7] = 1.0; // K
            full[l.s()] = x[7];
            cl.control(t, &full);
            // The first signal of λ-tracking is q_dot_ref1..7.
            dx[..7].copy_from_slice(&cl.out.signals[..7]);
            dx[7] = cl.s_dot;
        }
    }
    let s = Scenario::paper();
    let mut sys = Kinematic(s.simulation());
    let mut x: Vec<f64> = s.q0().to_vec();
    x.push(0.0);
    let mut dx = vec![0.0; 8];
    sys.rhs(0.0, &x, &mut dx);
    let e0 = sys.0.closed_loop().out.e_d;
    let mut rk4 = Rk4::new(8);
    let h = 1e-4;
    for k in 0..1000 {
        rk4.step(&mut sys, k as f64 * h, &mut x, h);
        if (k + 1) % 100 == 0 {
            let t = (k + 1) as f64 * h;
            sys.rhs(t, &x, &mut dx);
            let e = sys.0.closed_loop().out.e_d;
            for i in 0..3 {
                let expected = (-50.0 * t).exp() * e0[i];
                assert!(
                    (e[i] - expected).abs() < 1e-10,
                    "t = {t}, e_d{}: {} vs {}",
                    i + 1,
                    e[i],
                    expected
                );
            }
        }
    }
}

#[test]
fn semi_implicit_default_agrees_with_radau5_reference() {
    let fast = simulate(
        &scenario(&[("duration = 30.0", "duration = 5.0")]),
        true,
        &mut |_| {},
    );
    let reference = simulate(
        &scenario(&[
            ("duration = 30.0", "duration = 5.0"),
            (
                "integrator = \"semi-implicit\"\nstep = 0.001",
                "integrator = \"radau5\"\nrtol = 1e-8\natol = 1e-10",
            ),
        ]),
        true,
        &mut |_| {},
    );
    assert!(fast.termination.is_completed() && reference.termination.is_completed());
    let (t, a, b) = (
        column(&fast, "t"),
        column(&fast, "e_d_norm"),
        column(&reference, "e_d_norm"),
    );
    assert_eq!(a.len(), b.len());
    let mut worst = 0.0_f64;
    let mut worst_after = 0.0_f64;
    for i in 0..a.len() {
        let d = (a[i] - b[i]).abs();
        worst = worst.max(d);
        if t[i] >= 1.0 {
            worst_after = worst_after.max(d);
        }
    }
    // Figures stated in README: about 1.5e-4 m during the transient, 4e-6 m after 1 s.
    assert!(worst < 3e-4, "max |Δ‖e_d‖| = {worst:e} m");
    assert!(
        worst_after < 1e-5,
        "max |Δ‖e_d‖| after 1 s = {worst_after:e} m"
    );
}

#[test]
fn semi_implicit_converges_at_first_order() {
    let run = |step: &str, every: &str| {
        let r = simulate(
            &scenario(&[
                ("duration = 30.0", "duration = 0.2"),
                ("step = 0.001", step),
                ("every = 0.001", every),
            ]),
            true,
            &mut |_| {},
        );
        assert!(r.termination.is_completed());
        *column(&r, "q5").last().unwrap()
    };
    let reference = {
        let r = simulate(
            &scenario(&[
                ("duration = 30.0", "duration = 0.2"),
                (
                    "integrator = \"semi-implicit\"\nstep = 0.001",
                    "integrator = \"radau5\"\nrtol = 1e-11\natol = 1e-13",
                ),
            ]),
            true,
            &mut |_| {},
        );
        *column(&r, "q5").last().unwrap()
    };
    let e1 = (run("step = 0.002", "every = 0.002") - reference).abs();
    let e2 = (run("step = 0.001", "every = 0.002") - reference).abs();
    let e3 = (run("step = 0.0005", "every = 0.002") - reference).abs();
    let (o1, o2) = ((e1 / e2).log2(), (e2 / e3).log2());
    assert!(
        (o1 - 1.0).abs() < 0.3 && (o2 - 1.0).abs() < 0.3,
        "orders {o1}, {o2} ({e1:e} {e2:e} {e3:e})"
    );
}

#[test]
fn adaptive_gain_grows_only_outside_the_dead_zone() {
    // On the paper's gains ‖E‖ stays above λ = 0.1 for the whole 30 s (gravity is held by
    // K·K_p·e_q, so ‖E‖ ≈ ‖g‖/K); a wider dead zone shows both regimes.
    let r = simulate(
        &scenario(&[
            ("duration = 30.0", "duration = 3.0"),
            ("lambda = 0.1", "lambda = 3.0"),
        ]),
        true,
        &mut |_| {},
    );
    let (k, e) = (column(&r, "K"), column(&r, "E_norm"));
    let mut grew = 0;
    let mut held = 0;
    for i in 0..k.len() - 1 {
        assert!(k[i + 1] >= k[i], "K decreased at sample {i}");
        // One sample per step: K̇ₖ = 0 exactly iff ‖Eₖ‖ ≤ λ.
        if e[i] <= 3.0 {
            assert_eq!(
                k[i + 1],
                k[i],
                "K changed inside the dead zone at sample {i}"
            );
            held += 1;
        } else {
            assert!(
                k[i + 1] > k[i],
                "K did not grow outside the dead zone at sample {i}"
            );
            grew += 1;
        }
    }
    assert!(
        grew > 10 && held > 10,
        "both regimes must occur: grew {grew}, held {held}"
    );
}

#[test]
fn explicit_rk4_at_1ms_ends_with_a_divergence_termination() {
    let r = simulate(
        &scenario(&[
            ("duration = 30.0", "duration = 1.0"),
            ("integrator = \"semi-implicit\"", "integrator = \"rk4\""),
        ]),
        true,
        &mut |_| {},
    );
    assert!(
        matches!(
            r.termination.kind,
            TerminationKind::Diverged | TerminationKind::NonFinite | TerminationKind::TorqueLimit
        ),
        "{}",
        r.termination
    );
    assert!(r.termination.time < 0.1, "{}", r.termination);
    // What was computed before is kept, and is finite.
    assert!(r.recorder.rows() >= 1);
    assert!(r.recorder.data.iter().all(|v| v.is_finite()));
}

#[test]
fn sampled_1khz_controller_diverges_on_the_bare_model_and_is_stable_with_armature() {
    let sampled = "integrator = \"semi-implicit\"\nstep = 0.001";
    let bare = simulate(
        &scenario(&[
            ("duration = 30.0", "duration = 1.0"),
            (sampled, "control = \"sampled\"\ncontrol_rate = 1000.0"),
        ]),
        false,
        &mut |_| {},
    );
    assert!(!bare.termination.is_completed(), "{}", bare.termination);
    assert!(bare.termination.time < 0.05, "{}", bare.termination);
    let with_armature = simulate(
        &scenario(&[
            ("q0_deg", "armature = 0.1\nq0_deg"),
            (
                sampled,
                "control = \"sampled\"\ncontrol_rate = 1000.0\nsubsteps = 4",
            ),
        ]),
        false,
        &mut |_| {},
    );
    assert!(
        with_armature.termination.is_completed(),
        "{}",
        with_armature.termination
    );
    assert!(
        with_armature
            .metrics
            .e_d_norm
            .after(1.0)
            .unwrap()
            .max
            .unwrap()
            < 5e-3,
        "{:?}",
        with_armature.metrics.e_d_norm
    );
}

#[test]
fn same_scenario_twice_gives_identical_output() {
    let s = scenario(&[("duration = 30.0", "duration = 2.0")]);
    let (a, b) = (
        simulate(&s, true, &mut |_| {}),
        simulate(&s, true, &mut |_| {}),
    );
    let (mut ca, mut cb) = (Vec::new(), Vec::new());
    frenet_sim::output::write_timeseries_csv(&mut ca, &a.recorder).unwrap();
    frenet_sim::output::write_timeseries_csv(&mut cb, &b.recorder).unwrap();
    assert!(ca.len() > 1000);
    assert_eq!(ca, cb);
}

#[test]
fn a_state_that_overflows_ends_with_a_non_finite_termination() {
    // With the divergence guards opened wide, explicit RK4 runs until the state is inf/NaN.
    let r = simulate(
        &scenario(&[
            ("duration = 30.0", "duration = 1.0"),
            ("integrator = \"semi-implicit\"", "integrator = \"rk4\""),
            (
                "[output]",
                "[simulation.limits]\nmax_q_dot = 1e300\ntorque_factor = 1e300\nstop_at_joint_limits = false\nmin_sigma = 1e-300\n\n[output]",
            ),
        ]),
        true,
        &mut |_| {},
    );
    assert_eq!(
        r.termination.kind,
        TerminationKind::NonFinite,
        "{}",
        r.termination
    );
    assert!(r.termination.time < 1.0);
}

#[test]
fn metrics_come_from_every_step_not_from_the_recorded_samples() {
    // Recorded every 30 ms, the samples miss the 15.9 mm peak at t = 0.075 s, which lies between
    // them; the metrics do not.
    let every_step = simulate(
        &scenario(&[("duration = 30.0", "duration = 0.3")]),
        false,
        &mut |_| {},
    );
    let sparse = simulate(
        &scenario(&[
            ("duration = 30.0", "duration = 0.3"),
            ("every = 0.001", "every = 0.03"),
        ]),
        true,
        &mut |_| {},
    );
    let recorded_peak = column(&sparse, "e_d_norm").into_iter().fold(0.0, f64::max);
    let peak = every_step.metrics.e_d_norm.peak;
    assert!(recorded_peak < peak - 1e-4, "{recorded_peak} vs {peak}");
    assert_eq!(sparse.metrics.e_d_norm.peak, peak);
    assert_eq!(sparse.metrics.e_d_norm.peak_time, 0.075);
    assert!(sparse.metrics.e_d_norm.peak > 1.5e-2);
    assert_eq!(sparse.metrics.e_d_norm.whole.samples, 301);
}

#[test]
fn a_run_that_ends_at_t0_reports_empty_windows_as_null() {
    // A torque bound below u(0) (2.2 N·m on joint 1): the run stops at its first evaluation.
    let r = simulate(
        &scenario(&[(
            "[simulation]",
            "[simulation]\nlimits = { torque_factor = 0.001 }",
        )]),
        false,
        &mut |_| {},
    );
    assert_eq!(r.termination.kind, TerminationKind::TorqueLimit);
    assert_eq!(r.termination.time, 0.0);
    for w in &r.metrics.e_d_norm.after {
        assert_eq!(
            (w.max, w.rms, w.samples),
            (None, None, 0),
            "after {}",
            w.from
        );
    }
}

#[test]
fn the_speed_and_torque_guards_stop_at_the_first_step_beyond_their_bound() {
    // The paper's arm and law, whose state and torque checks run with lengths known at compile
    // time: each guard must stop the run at the first step (recorded every step here) where a
    // joint's |q̇| or |u| passes its bound, found from the unguarded run's own columns.
    let every_step = [
        ("duration = 30.0", "duration = 0.2"),
        ("every = 0.001", "every = 0.001"),
    ];
    let free = simulate(&scenario(&every_step), true, &mut |_| {});
    assert_eq!(free.termination.kind, TerminationKind::Completed);
    let t = column(&free, "t");
    let first_beyond = |prefix: &str, bound: f64| {
        let cols: Vec<Vec<f64>> = (1..=7)
            .map(|i| column(&free, &format!("{prefix}{i}")))
            .collect();
        (0..t.len())
            .find(|&k| cols.iter().any(|c| c[k].abs() > bound))
            .map(|k| t[k])
    };
    let max_abs = |prefix: &str| {
        (1..=7)
            .flat_map(|i| column(&free, &format!("{prefix}{i}")))
            .fold(0.0, |m: f64, v| m.max(v.abs()))
    };
    // Bounds at half the run's largest |q̇| and |u|: passed after the start, not at it.
    let q_dot_bound = 0.5 * max_abs("q_dot");
    let guarded = |limits: &str| {
        let mut edits = every_step.to_vec();
        edits.push(("[output]", limits));
        simulate(&scenario(&edits), false, &mut |_| {})
    };
    let r = guarded(&format!(
        "[simulation.limits]\nmax_q_dot = {q_dot_bound:e}\n\n[output]"
    ));
    assert_eq!(
        r.termination.kind,
        TerminationKind::Diverged,
        "{}",
        r.termination
    );
    let expected = first_beyond("q_dot", q_dot_bound).unwrap();
    assert!(expected > 0.0);
    assert_eq!(r.termination.time, expected);
    // The torque guard: |u_i| > torque_factor × the hard limit of joint i (Gen3: 105 N·m for
    // joints 1–4, 52 N·m for 5–7); one factor, so the bound differs per joint.
    let hard = [105.0, 105.0, 105.0, 105.0, 52.0, 52.0, 52.0];
    let u: Vec<Vec<f64>> = (1..=7).map(|i| column(&free, &format!("u{i}"))).collect();
    let peak_ratio = (0..7)
        .map(|i| u[i].iter().fold(0.0, |m: f64, v| m.max(v.abs())) / hard[i])
        .fold(0.0, f64::max);
    let factor = 0.5 * peak_ratio;
    let r = guarded(&format!(
        "[simulation.limits]\ntorque_factor = {factor:e}\n\n[output]"
    ));
    assert_eq!(
        r.termination.kind,
        TerminationKind::TorqueLimit,
        "{}",
        r.termination
    );
    let expected = (0..t.len())
        .find(|&k| (0..7).any(|i| u[i][k].abs() > factor * hard[i]))
        .map(|k| t[k])
        .unwrap();
    assert_eq!(r.termination.time, expected);
}
