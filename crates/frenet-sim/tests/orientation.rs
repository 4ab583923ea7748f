//! Orientation control on the paper's helix (docs/orientation.md), the shipped scenarios: the
//! acceptance bounds of the issue, and the drift the paper's controller leaves.

use frenet_sim::{Scenario, simulate};

fn run(path: &str) -> frenet_sim::RunResult {
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path);
    let s = Scenario::from_file(&file).unwrap();
    let r = simulate(&s, false, &mut |_| {});
    assert!(r.termination.is_completed(), "{path}: {}", r.termination);
    r
}

fn after_1s(r: &frenet_sim::RunResult) -> f64 {
    let m = &r.metrics.e_d_norm;
    m.after.iter().find(|w| w.from == 1.0).unwrap().max.unwrap()
}

#[test]
fn full_orientation_holds_the_tool_within_half_a_degree_of_s_r0() {
    let paper = run("scenarios/paper-helix.toml");
    let full = run("scenarios/paper-helix-orientation.toml");
    let o = &full.metrics.orientation;
    // Without orientation control the tool turns by tens of degrees relative to the frame.
    assert!(paper.metrics.orientation.drift_max > 60f64.to_radians());
    assert!(o.error_max_after_1s.unwrap() < 0.5f64.to_radians(), "{o:?}");
    assert!(after_1s(&full) < 2.0 * after_1s(&paper));
}

#[test]
fn the_axis_goal_holds_the_tool_axis_and_leaves_the_roll_free() {
    let paper = run("scenarios/paper-helix.toml");
    let axis = run("scenarios/paper-helix-axis.toml");
    let o = &axis.metrics.orientation;
    assert!(
        o.axis_angle_max_after_1s.unwrap() < 0.5f64.to_radians(),
        "{o:?}"
    );
    // The rotation about the tool axis is free: the full relative orientation still turns.
    assert!(o.drift_max > 30f64.to_radians(), "{o:?}");
    assert!(after_1s(&axis) < 2.0 * after_1s(&paper));
}

#[test]
fn the_recorded_orientation_columns_agree_with_the_trace_metrics() {
    // The recorder's orient_drift and e_o come from log maps, the metrics from traces
    // (cos ∠ = (tr − 1)/2): their maxima over the same samples agree, without a given R_0
    // (the error is then the drift) and with one. The paper case's R̃(0) is about
    // rpy (90°, 6°, 0°): R_0 = rpy (90°, 20°, 0°) starts the error at ~14° and the drift at 0.
    use frenet_sim::Scenario;
    let base = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-helix.toml"),
    )
    .unwrap()
    .replace("duration = 30.0", "duration = 3.0");
    for goal in [
        "",
        "\norientation = { goal = \"full\", k_o = 5.0, rpy_deg = [90.0, 20.0, 0.0] }",
    ] {
        let text = base.replace("k_k = 50.0", &format!("k_k = 50.0{goal}"));
        assert!(text.contains(goal) && text.contains("duration = 3.0"));
        let s = Scenario::from_toml(&text, "paper-helix.toml", "paper-helix", None).unwrap();
        let r = simulate(&s, true, &mut |_| {});
        assert!(r.termination.is_completed(), "{goal}: {}", r.termination);
        let rec = &r.recorder;
        let [drift, e1, e2, e3] =
            ["orient_drift", "e_o1", "e_o2", "e_o3"].map(|c| rec.index(c).unwrap());
        let error = |i: usize| {
            let row = rec.row(i);
            (row[e1].powi(2) + row[e2].powi(2) + row[e3].powi(2)).sqrt()
        };
        let drift_max = rec.column(drift).fold(0.0, f64::max);
        let error_max = (0..rec.rows()).map(error).fold(0.0, f64::max);
        let o = &r.metrics.orientation;
        assert!((drift_max - o.drift_max).abs() < 1e-9, "{goal}: {o:?}");
        assert!((error_max - o.error_max).abs() < 1e-9, "{goal}: {o:?}");
        assert!(rec.row(0)[drift] < 1e-12, "{goal}: the drift starts at 0");
        if goal.is_empty() {
            assert_eq!(drift_max, error_max);
        } else {
            assert!(
                error(0) > 10f64.to_radians(),
                "{goal}: {}",
                error(0).to_degrees()
            );
        }
    }
}
