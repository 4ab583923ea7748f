//! A simulation built in code is held to the scenario file's rules: every malformed part given
//! to `SimulationBuilder` is refused by `build()` with the part's name and what was expected,
//! instead of a panic in the first step or a silently ignored value.

use frenet_sim::effects::{Friction, Saturation, Sensors, VelocitySource};
use frenet_sim::scenario::IntegratorKind;
use frenet_sim::{RunSettings, Scenario, SimulationBuilder};

/// The paper case's parts in a builder (the scenario's model, path, controller and q0).
fn paper() -> SimulationBuilder {
    let s = Scenario::paper();
    SimulationBuilder::new(s.model().clone(), s.built_path().clone(), s.controller()).q0(s.q0())
}

fn refused(b: SimulationBuilder, part: &str, says: &str) {
    match b.build() {
        Ok(_) => panic!("{part}: built"),
        Err(e) => {
            assert_eq!(e.part, part, "{e}");
            assert!(e.message.contains(says), "{part}: '{}'", e.message);
        }
    }
}

fn settings(duration: f64, every: f64) -> RunSettings {
    RunSettings {
        duration,
        every,
        ..RunSettings::default()
    }
}

fn friction(viscous: Vec<f64>, coulomb: Vec<f64>, v_s: f64) -> Friction {
    Friction {
        viscous,
        coulomb,
        v_s,
    }
}

#[test]
fn the_paper_parts_build_and_run() {
    let mut sim = paper()
        .settings(settings(0.2, 1e-3))
        .friction(friction(vec![0.1; 7], vec![0.2; 7], 0.01))
        .build()
        .unwrap();
    let r = sim.run(false, &mut |_| {});
    assert!(r.termination.is_completed(), "{}", r.termination);
}

#[test]
fn bad_settings_are_refused_by_name() {
    let positive = "expected a positive finite number";
    refused(
        paper().settings(settings(f64::NAN, 1e-3)),
        "settings.duration",
        positive,
    );
    refused(
        paper().settings(settings(-1.0, 1e-3)),
        "settings.duration",
        positive,
    );
    refused(
        paper().settings(settings(1.0, 0.0)),
        "settings.every",
        positive,
    );
    refused(
        paper().settings(settings(1.0, 2.0)),
        "settings.every",
        "longer than the duration",
    );
    refused(
        paper().settings(settings(1.0, 1.5e-3)),
        "settings.every",
        "whole multiple of the period set by integrator.step",
    );
    let mut s = settings(1.0, 1e-3);
    s.limits.max_q_dot = f64::INFINITY;
    refused(paper().settings(s), "settings.limits.max_q_dot", positive);
}

#[test]
fn bad_integrators_are_refused_by_name() {
    let positive = "expected a positive finite number";
    let semi = |step| IntegratorKind::SemiImplicit { step };
    let short = settings(1.0, 1e-3);
    refused(paper().continuous(semi(-1e-3)), "integrator.step", positive);
    refused(
        paper().continuous(semi(f64::NAN)),
        "integrator.step",
        positive,
    );
    refused(
        paper().settings(short).continuous(semi(2.0)),
        "integrator.step",
        "longer than the duration",
    );
    let radau = |rtol, atol| IntegratorKind::Radau5 { rtol, atol };
    refused(
        paper().continuous(radau(1e-20, 1e-8)),
        "integrator.rtol",
        "1e-13 ≤ rtol < 0.1",
    );
    refused(
        paper().continuous(radau(1e-6, 2.0)),
        "integrator.atol",
        "atol < 1",
    );
    refused(paper().sampled(-5.0, 10), "sampled.rate", positive);
    refused(paper().sampled(1000.0, 0), "sampled.substeps", "at least 1");
    refused(
        paper().sampled(1000.0, 10).delay_periods(5000),
        "delay_periods",
        "at most 1000",
    );
}

#[test]
fn bad_effects_are_refused_by_name() {
    refused(
        paper().friction(friction(vec![0.1; 3], vec![0.0; 7], 0.01)),
        "friction.viscous",
        "expected 7 values (one per joint), found 3",
    );
    refused(
        paper().friction(friction(
            vec![0.1; 7],
            vec![0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            0.01,
        )),
        "friction.coulomb[1]",
        "joint 2: expected a non-negative finite number, found -1",
    );
    refused(
        paper().friction(friction(vec![0.1; 7], vec![0.0; 7], 0.0)),
        "friction.v_s",
        "positive",
    );
    let saturation = |limit| Saturation {
        limit,
        kind: "continuous".into(),
    };
    refused(
        paper().saturation(saturation(vec![10.0; 6])),
        "saturation.limit",
        "expected 7 values",
    );
    refused(
        paper().saturation(saturation(vec![-1.0; 7])),
        "saturation.limit[0]",
        "joint 1: expected a positive finite number",
    );
    let sensors =
        |resolution, noise_q, velocity| Sensors::new(7, resolution, noise_q, 0.0, velocity, 1);
    let measured = VelocitySource::Measured;
    refused(
        paper()
            .sampled(1000.0, 10)
            .sensors(sensors(vec![0.0; 8], 0.0, measured)),
        "sensors.resolution",
        "expected 7 values",
    );
    refused(
        paper()
            .sampled(1000.0, 10)
            .sensors(sensors(vec![0.0; 7], f64::NAN, measured)),
        "sensors.noise_q",
        "non-negative finite",
    );
    let filtered = VelocitySource::FilteredDifference { cutoff_hz: -3.0 };
    refused(
        paper()
            .sampled(1000.0, 10)
            .sensors(sensors(vec![0.0; 7], 0.0, filtered)),
        "sensors.velocity.cutoff_hz",
        "positive",
    );
    refused(
        paper().sensors(sensors(vec![0.0; 7], 0.0, measured)),
        "sensors",
        "need sampled control",
    );
}
