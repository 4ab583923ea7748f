//! Effects of the real loop (friction, saturation, noise, delay) do what they must.

use frenet_sim::integrators::rk4::Rk4;
use frenet_sim::scenario::PAPER_HELIX_TOML;
use frenet_sim::{Scenario, simulate};

mod common;
use common::{column, scenario};

const SAMPLED: (&str, &str) = (
    "integrator = \"semi-implicit\"\nstep = 0.001",
    "control = \"sampled\"\ncontrol_rate = 1000.0\nsubsteps = 4",
);
const ARMATURE: (&str, &str) = ("q0_deg", "armature = 0.2\nq0_deg");

/// Total energy T + V of the unactuated plant along an RK4 swing from q0 with q̇0.
fn swing_energy(friction: &str) -> Vec<f64> {
    let s = scenario(&[(
        "[controller.kinematic]",
        &format!("[plant]\n{friction}\n\n[controller.kinematic]"),
    )]);
    let mut sim = s.simulation();
    let cl = sim.closed_loop_mut();
    cl.u_applied.fill(0.0);
    let n = 7;
    let mut x = vec![0.0; 2 * n];
    x[..n].copy_from_slice(s.q0());
    for (i, v) in x[n..].iter_mut().enumerate() {
        *v = 0.5 - 0.1 * i as f64;
    }
    let mut rk4 = Rk4::new(2 * n);
    let mut energies = Vec::new();
    let h = 2e-5;
    for k in 0..25_000 {
        if k % 500 == 0 {
            let (q, v) = x.split_at(n);
            let t = frenet_robot::kinetic_energy(&cl.plant_model, &mut cl.plant_data, q, v);
            let u = frenet_robot::potential_energy(&cl.plant_model, &mut cl.plant_data, q);
            energies.push(t + u);
        }
        rk4.step(&mut cl.plant(), k as f64 * h, &mut x, h);
    }
    energies
}

#[test]
fn friction_dissipates_energy_in_an_unactuated_swing() {
    // Without friction the swing conserves energy (to the integrator's accuracy) ...
    let free = swing_energy("mass_scale = 1.0");
    let drift = free.iter().map(|e| (e - free[0]).abs()).fold(0.0, f64::max);
    assert!(drift < 1e-6 * free[0].abs().max(1.0), "drift {drift:e}");
    // ... with friction it decreases monotonically and by a visible amount.
    let damped = swing_energy("friction_viscous = 0.05\nfriction_coulomb = 0.1");
    for w in damped.windows(2) {
        assert!(w[1] <= w[0] + 1e-9, "energy rose: {} → {}", w[0], w[1]);
    }
    assert!(damped[0] - damped.last().unwrap() > 1e-3, "{damped:?}");
}

#[test]
fn saturation_is_never_exceeded_and_is_reported() {
    // The experiment-like scenario with Menagerie's armature 0.1 kg·m²: as K grows past ≈ 21
    // (t ≈ 16 s) the delayed loop drives the wrist joints 5–7 into their 9 N·m limits.
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/paper-experiment-like.toml");
    let text = std::fs::read_to_string(&file).unwrap();
    let line = text
        .lines()
        .find(|l| l.starts_with("armature"))
        .expect("the scenario sets an armature");
    let text =
        text.replacen(line, "armature = 0.1", 1)
            .replacen("duration = 30.0", "duration = 20.0", 1);
    let limited = Scenario::from_toml(&text, "sat.toml", "sat", file.parent()).unwrap();
    let r = simulate(&limited, true, &mut |_| {});
    let limits = [39.0, 39.0, 39.0, 39.0, 9.0, 9.0, 9.0];
    let every = limited.every();
    let mut saturated_joints = 0;
    for (i, &l) in limits.iter().enumerate() {
        let applied = column(&r, &format!("u_applied{}", i + 1));
        assert!(
            applied.iter().all(|u| u.abs() <= l),
            "joint {} exceeded {l}",
            i + 1
        );
        // The applied torque sits on the limit exactly when the joint was clamped.
        let on_limit = applied.iter().filter(|u| u.abs() == l).count() as f64 * every;
        let reported = r.metrics.saturated_time[i];
        assert!(
            (reported - on_limit).abs() <= 0.02 * reported.max(1e-3) + every,
            "joint {}: reported {reported} s, on the limit in the samples {on_limit} s",
            i + 1
        );
        if reported > 0.0 {
            saturated_joints += 1;
        }
    }
    assert!(
        saturated_joints >= 3,
        "this run must saturate several joints: {:?}",
        r.metrics.saturated_time
    );
    assert_eq!(r.metrics.saturation_limit.as_deref(), Some(&limits[..]));
    // Hard limits well above the torques here: nothing saturates, nothing is reported.
    let hard = scenario(&[
        ("duration = 30.0", "duration = 1.0"),
        (
            "[controller.kinematic]",
            "[plant]\ntorque_limit = \"hard\"\n\n[controller.kinematic]",
        ),
    ]);
    let r = simulate(&hard, true, &mut |_| {});
    assert!(r.metrics.saturated_time.iter().all(|&t| t == 0.0));
    assert_eq!(column(&r, "u1"), column(&r, "u_applied1"));
}

#[test]
fn a_small_wrist_limit_saturates_and_the_time_is_counted() {
    // The paper case commands about 0.7 N·m on joint 5 at t = 0: a plant limited to 9 N·m does
    // not saturate, but the continuous limits on a plant of three times the mass do (joint 2 holds
    // ~30 N·m on the nominal one).
    let s = scenario(&[
        ("duration = 30.0", "duration = 1.0"),
        (
            "[controller.kinematic]",
            "[plant]\nmass_scale = 3.0\ntorque_limit = \"continuous\"\n\n[controller.kinematic]",
        ),
    ]);
    let r = simulate(&s, true, &mut |_| {});
    let applied = column(&r, "u_applied2");
    assert!(applied.iter().all(|u| u.abs() <= 39.0));
    assert!(
        r.metrics.saturated_time[1] > 0.0,
        "{:?}",
        r.metrics.saturated_time
    );
}

#[test]
fn a_command_delay_of_k_periods_shifts_the_applied_torque_by_k_samples() {
    for k in [1_usize, 3] {
        let s = scenario(&[
            ("duration = 30.0", "duration = 0.5"),
            ARMATURE,
            SAMPLED,
            (
                "control_rate = 1000.0",
                &format!("control_rate = 1000.0\ndelay_periods = {k}"),
            ),
        ]);
        let r = simulate(&s, true, &mut |_| {});
        assert!(r.termination.is_completed(), "{}", r.termination);
        for j in 1..=7 {
            let (u, applied) = (
                column(&r, &format!("u{j}")),
                column(&r, &format!("u_applied{j}")),
            );
            assert!(applied[..k].iter().all(|&a| a == 0.0));
            assert_eq!(&applied[k..], &u[..u.len() - k], "joint {j}, k = {k}");
        }
    }
}

#[test]
fn noise_in_the_loop_is_reproducible_by_seed() {
    let run = |seed: u64| {
        let s = scenario(&[
            ("duration = 30.0", "duration = 0.3"),
            ARMATURE,
            SAMPLED,
            (
                "[controller.kinematic]",
                &format!(
                    "[sensors]\nnoise_q = 1e-5\nnoise_q_dot = 1e-3\nseed = {seed}\n\n[controller.kinematic]"
                ),
            ),
        ]);
        let r = simulate(&s, true, &mut |_| {});
        let mut csv = Vec::new();
        frenet_sim::output::write_timeseries_csv(&mut csv, &r.recorder).unwrap();
        csv
    };
    assert_eq!(run(5), run(5));
    assert_ne!(run(5), run(6));
}

#[test]
fn sensors_and_delay_are_refused_without_sampled_control() {
    let text = PAPER_HELIX_TOML.replace(
        "[controller.kinematic]",
        "[sensors]\nnoise_q = 1e-5\n\n[controller.kinematic]",
    );
    let e = Scenario::from_toml(&text, "t.toml", "t", None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("sensors") && e.contains("sampled"), "{e}");
    let text = PAPER_HELIX_TOML.replace("step = 0.001", "step = 0.001\ndelay_periods = 2");
    let e = Scenario::from_toml(&text, "t.toml", "t", None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("simulation.delay_periods"), "{e}");
    let text = PAPER_HELIX_TOML.replace(
        "[controller.kinematic]",
        "[plant]\ntorque_limit = \"max\"\n\n[controller.kinematic]",
    );
    let e = Scenario::from_toml(&text, "t.toml", "t", None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("plant.torque_limit"), "{e}");
    let text = PAPER_HELIX_TOML.replace(
        "[controller.kinematic]",
        "[plant]\nfriction_viscous = [0.1, 0.1]\n\n[controller.kinematic]",
    );
    let e = Scenario::from_toml(&text, "t.toml", "t", None)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("plant.friction_viscous") && e.contains('7'),
        "{e}"
    );
}

#[test]
fn the_experiment_like_scenario_runs_30_s_without_divergence() {
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/paper-experiment-like.toml");
    let s = Scenario::from_file(&file).unwrap();
    assert_eq!(s.duration(), 30.0);
    let r = simulate(&s, false, &mut |_| {});
    assert!(r.termination.is_completed(), "{}", r.termination);
    assert!(
        r.metrics.e_d_norm.after(1.0).unwrap().max.unwrap() < 2e-3,
        "{:?}",
        r.metrics.e_d_norm.after(1.0).unwrap()
    );
}

#[test]
fn a_separate_but_identical_plant_model_gives_the_same_run() {
    // The nominal plant shares the controller's kinematics; a plant loaded separately computes
    // its own (by another code path, so equal only to rounding). Both integrate the same dynamics.
    let short = ("duration = 30.0", "duration = 0.5");
    let separate = (
        "[controller.kinematic]",
        "[plant]\nmodel = \"kinova-gen3\"\n\n[controller.kinematic]",
    );
    let a = simulate(&scenario(&[short]), true, &mut |_| {});
    let b = simulate(&scenario(&[short, separate]), true, &mut |_| {});
    assert_eq!(a.recorder.data.len(), b.recorder.data.len());
    let worst = a
        .recorder
        .data
        .iter()
        .zip(&b.recorder.data)
        .map(|(x, y)| (x - y).abs() / (1.0 + x.abs()))
        .fold(0.0, f64::max);
    assert!(worst < 1e-10, "largest relative difference {worst:e}");
}
