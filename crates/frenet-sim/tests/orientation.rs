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
