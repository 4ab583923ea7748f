//! `[controller.constraints]` (docs/constraints.md): the joint-velocity limit on q̇_ref holds at
//! every step, for every law that takes it, and binds on the off-path starts.

use frenet_sim::Scenario;

const OFF_PATH: &str = include_str!("../../../scenarios/helix-off-path.toml");

/// The largest |q̇_ref,i|/limit_i over `steps` steps (checked at every step) and over the
/// same steps without the limit.
fn max_ratio(law: &str, origin_z: &str, steps: usize) -> (f64, f64) {
    let lambda = "type = \"lambda-tracking\"\nk_p = 5.0\nk_d = 5.0\nlambda = 0.1\nk0 = 1.0";
    let base = OFF_PATH.replace(lambda, law).replace(
        "origin = [0.0, 0.0, 0.03]",
        &format!("origin = [0.0, 0.0, {origin_z}]"),
    );
    assert!(base.contains(law) && base.contains(origin_z));
    let limited = format!("{base}\n[controller.constraints]\njoint_velocity = \"gen3\"\n");
    let mut out = [0.0; 2];
    for (k, text) in [limited, base].iter().enumerate() {
        let s = Scenario::from_toml(text, "t.toml", "t", None).unwrap();
        let mut sim = s.simulation();
        let signals = sim.closed_loop().controller.signals();
        let at = signals.iter().position(|s| s.name == "q_dot_ref").unwrap();
        let offset: usize = signals[..at].iter().map(|s| s.width(7)).sum();
        for step in 0..steps {
            if sim.step().is_err() {
                break;
            }
            let q_dot_ref = &sim.closed_loop().out.signals[offset..offset + 7];
            for (i, v) in q_dot_ref.iter().enumerate() {
                let r = v.abs() / 0.8727;
                if k == 0 {
                    assert!(r <= 1.0, "{law}, step {step}: |q̇_ref,{}| = {v}", i + 1);
                }
                out[k] = f64::max(out[k], r);
            }
        }
    }
    (out[0], out[1])
}

#[test]
fn joint_velocity_limits_hold_at_every_step_and_bind() {
    for law in [
        "type = \"lambda-tracking\"\nk_p = 5.0\nk_d = 5.0\nlambda = 0.1\nk0 = 1.0",
        "type = \"pd-gravity\"\nk_p = 100.0\nk_d = 20.0",
        "type = \"pid\"\nk_p = 100.0\nk_i = 50.0\nk_d = 20.0",
    ] {
        let (with, without) = max_ratio(law, "0.10", 1500);
        // The 10 cm start asks for more than the limit; with it, exactly the limit.
        assert!(without > 1.2, "{law}: {without}");
        assert!((with - 1.0).abs() < 1e-12, "{law}: {with}");
    }
}

#[test]
fn velocity_limits_are_refused_with_computed_torque_and_bad_values() {
    let refuse = |extra: &str, law: Option<&str>| {
        let lambda = "type = \"lambda-tracking\"\nk_p = 5.0\nk_d = 5.0\nlambda = 0.1\nk0 = 1.0";
        let mut text = format!("{OFF_PATH}\n[controller.constraints]\n{extra}\n");
        if let Some(l) = law {
            text = text.replace(lambda, l);
        }
        Scenario::from_toml(&text, "bad.toml", "bad", None)
            .unwrap_err()
            .to_string()
    };
    let ct = "type = \"computed-torque\"\nk_p = 100.0\nk_d = 20.0";
    let msg = refuse("joint_velocity = \"gen3\"", Some(ct));
    assert!(
        msg.contains("controller.constraints") && msg.contains("computed-torque"),
        "{msg}"
    );
    let msg = refuse("joint_velocity = \"fast\"", None);
    assert!(
        msg.contains("controller.constraints.joint_velocity") && msg.contains("\"gen3\""),
        "{msg}"
    );
    let msg = refuse("joint_velocity_limit = [1.0, 1.0]", None);
    assert!(
        msg.contains("controller.constraints.joint_velocity_limit"),
        "{msg}"
    );
    let msg = refuse("joint_velocity_limit = -1.0", None);
    assert!(
        msg.contains("controller.constraints.joint_velocity_limit"),
        "{msg}"
    );
    let msg = refuse(
        "joint_velocity = \"gen3\"\njoint_velocity_limit = 1.0",
        None,
    );
    assert!(msg.contains("not both"), "{msg}");
    let msg = refuse("torque_anti_windup = true", None);
    assert!(
        msg.contains("controller.constraints.torque_anti_windup") && msg.contains("torque_limit"),
        "{msg}"
    );
    let pid = "type = \"pid\"\nk_p = 100.0\nk_i = 50.0\nk_d = 20.0";
    let msg = refuse("torque_anti_windup = true", Some(pid));
    assert!(
        msg.contains("controller.constraints.torque_anti_windup")
            && msg.contains("lambda-tracking"),
        "{msg}"
    );
    let msg = refuse("torque = true", None);
    assert!(msg.contains("torque"), "{msg}");
    // The URDF's limits (1.3963 and 1.2218 rad/s on the Gen3) are read from the model.
    let ok = format!("{OFF_PATH}\n[controller.constraints]\njoint_velocity = \"urdf\"\n");
    let s = Scenario::from_toml(&ok, "ok.toml", "ok", None).unwrap();
    let l = s.joint_velocity_limit().unwrap();
    assert_eq!(l.len(), 7);
    assert!(l.iter().all(|&v| v == 1.3963 || v == 1.2218), "{l:?}");
}

/// The anti-windup's rule at every step of the 10 cm start with K_k = 50 under the continuous
/// torque limits: while a joint's command is saturated K does not grow, and a held e_q,i does
/// not move; without it the same run winds K up and ends on the torque guard within 10 ms.
#[test]
fn the_anti_windup_holds_k_and_e_q_while_u_saturates() {
    let base = OFF_PATH
        .replace("origin = [0.0, 0.0, 0.03]", "origin = [0.0, 0.0, 0.10]")
        .replace("k_k = 10.0", "k_k = 50.0")
        .replace(
            "[controller.kinematic]",
            "[plant]\ntorque_limit = \"continuous\"\n\n[controller.kinematic]",
        );
    let with = format!("{base}\n[controller.constraints]\ntorque_anti_windup = true\n");
    let s = Scenario::from_toml(&with, "t.toml", "t", None).unwrap();
    let limit = s.plant().saturation.as_ref().unwrap().limit.clone();
    let mut sim = s.simulation();
    let (n, mut saturated_steps) = (7, 0);
    for step in 0..300 {
        let before = sim.x().to_vec();
        if sim.step().is_err() {
            break;
        }
        let cl = sim.closed_loop();
        let u = &cl.out.u;
        let l = cl.layout;
        let (states0, states1) = (&before[l.states()], &sim.x()[l.states()]);
        if (0..n).any(|i| u[i].abs() >= limit[i]) {
            saturated_steps += 1;
            assert!(
                states1[n] <= states0[n],
                "step {step}: K grew while saturated"
            );
        }
        for i in 0..n {
            let growing = u[i].abs() >= limit[i] && cl.out.signals[n + i] * u[i] < 0.0;
            if growing {
                assert_eq!(states1[i], states0[i], "step {step}: e_q{} moved", i + 1);
            }
        }
    }
    assert!(saturated_steps > 10, "{saturated_steps}");
    let s = Scenario::from_toml(&base, "t.toml", "t", None).unwrap();
    let r = frenet_sim::simulate(&s, false, &mut |_| {});
    assert_eq!(
        r.termination.kind,
        frenet_sim::TerminationKind::TorqueLimit,
        "{}",
        r.termination
    );
}
