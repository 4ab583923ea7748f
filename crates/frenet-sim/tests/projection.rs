//! The orthogonal projection (`controller.kinematic.projection = "orthogonal"`) against the
//! paper's non-orthogonal one: on the path both give the same motion; off it, where the closest
//! point is not unique, the orthogonal one jumps between turns of the helix or stops with a
//! named termination while the non-orthogonal one does not care.

use frenet_control::ProjectionFailure;
use frenet_sim::{RunResult, Scenario, TerminationKind, simulate};

mod common;
use common::column;

/// The paper's scenario (or helix-off-path.toml) with text edits.
fn scenario(file: &str, edits: &[(&str, String)]) -> Scenario {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(file);
    let mut text = std::fs::read_to_string(&path).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "{from}");
        text = text.replacen(from, to, 1);
    }
    Scenario::from_toml(&text, file, "projection", path.parent()).unwrap()
}

/// p(q0) of the paper's arm [m].
fn p0(s: &Scenario) -> [f64; 3] {
    let model = s.model();
    let mut data = model.new_data();
    let p = frenet_robot::position_and_jacobian(model, &mut data, s.q0(), model.tip());
    [p.x, p.y, p.z]
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

/// The largest difference of q (any joint), ‖e_d‖ and s between two runs, from `t0` on.
fn differences(a: &RunResult, b: &RunResult, t0: f64) -> (f64, f64, f64) {
    let t = column(a, "t");
    let from = t.iter().position(|&t| t >= t0).unwrap();
    let dq = (1..=7)
        .map(|j| {
            let name = format!("q{j}");
            max_abs_diff(&column(a, &name)[from..], &column(b, &name)[from..])
        })
        .fold(0.0, f64::max);
    let de = max_abs_diff(
        &column(a, "e_d_norm")[from..],
        &column(b, "e_d_norm")[from..],
    );
    let ds = max_abs_diff(&column(a, "s")[from..], &column(b, "s")[from..]);
    (dq, de, ds)
}

/// The helix moved so that r(0) = p(q0): the paper's arm starts exactly on the path.
fn on_path_edits(
    law: &str,
    projection: &str,
    extra: &[(&'static str, String)],
) -> Vec<(&'static str, String)> {
    let paper = scenario("paper-helix.toml", &[]);
    let p = p0(&paper);
    let origin = [p[0] - 0.5, p[1], p[2]];
    let mut e = vec![
        (
            "a = 0.5\nb = 0.05",
            format!("a = 0.5\nb = 0.05\norigin = {origin:?}"),
        ),
        (
            "k_k = 50.0",
            format!("k_k = 50.0\nprojection = \"{projection}\""),
        ),
    ];
    if !law.is_empty() {
        e.push((
            "type = \"lambda-tracking\"\nk_p = 5.0\nk_d = 5.0\nlambda = 0.1\nk0 = 1.0",
            law.to_string(),
        ));
    }
    e.extend(extra.iter().cloned());
    e
}

#[test]
fn on_the_path_with_the_reference_velocity_both_projections_give_the_same_motion() {
    // Computed torque on the exact model, started on the path moving with q̇_ref(q0, s = 0):
    // in exact arithmetic e_d ≡ 0 and s = ṡ_d t for both projections, so they may differ only
    // by the semi-implicit step's error: first order, so halving the step halves it.
    let ct = "type = \"computed-torque\"\nk_p = 100.0\nk_d = 20.0";
    let build = |projection: &str, step: &str, q_dot0: Option<&[f64]>| {
        let mut extra = vec![
            ("duration = 30.0", "duration = 5.0".to_string()),
            ("step = 0.001", format!("step = {step}")),
        ];
        if let Some(v) = q_dot0 {
            let q0 = "q0_deg = [-1.34, 87.65, -3.02, 108.60, -1.54, -106.32, -87.16]";
            extra.push((q0, format!("{q0}\nq_dot0 = {v:?}")));
        }
        scenario("paper-helix.toml", &on_path_edits(ct, projection, &extra))
    };
    let mut sim = build("non-orthogonal", "0.001", None).simulation();
    sim.evaluate();
    let q_dot_ref0 = sim.closed_loop().out.signals[..7].to_vec();
    assert!(
        sim.closed_loop().out.e_d.norm() < 1e-12,
        "starts on the path"
    );
    let compare = |step: &str| {
        let non = simulate(
            &build("non-orthogonal", step, Some(&q_dot_ref0)),
            true,
            &mut |_| {},
        );
        let orth = simulate(
            &build("orthogonal", step, Some(&q_dot_ref0)),
            true,
            &mut |_| {},
        );
        assert!(non.termination.is_completed(), "{}", non.termination);
        assert!(orth.termination.is_completed(), "{}", orth.termination);
        let (dq, de, ds) = differences(&non, &orth, 0.0);
        let d1 = column(&orth, "e_d1")
            .iter()
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        let e = column(&non, "e_d_norm")
            .iter()
            .fold(0.0_f64, |m, v| m.max(*v));
        eprintln!(
            "on the path, computed torque, h = {step} s: max |Δq| = {dq:.3e} rad, max |Δ‖e_d‖| = \
             {de:.3e} m, max |Δs| = {ds:.3e} m, max ‖e_d‖ = {e:.3e} m, max |d1| (orthogonal) = \
             {d1:.3e} m"
        );
        assert!(d1 < 1e-9, "|d1| = {d1:e} m");
        (dq, de, ds)
    };
    let (dq, de, ds) = compare("0.001");
    assert!(dq < 5e-5, "|Δq| = {dq:e} rad");
    assert!(de < 1e-7, "|Δ‖e_d‖| = {de:e} m");
    assert!(ds < 5e-5, "|Δs| = {ds:e} m");
    let (dq_half, _, ds_half) = compare("0.0005");
    for (what, ratio) in [("q", dq / dq_half), ("s", ds / ds_half)] {
        assert!(
            (1.8..2.2).contains(&ratio),
            "Δ{what}(h)/Δ{what}(h/2) = {ratio}"
        );
    }
}

#[test]
fn the_paper_case_started_on_the_path_has_the_same_path_error_under_both_projections() {
    // λ-tracking from q̇ = 0: the first 0.1 s sag under gravity (peak ‖e_d‖ 16 mm). The
    // non-orthogonal law pulls the arm back to the moving point s = ṡ_d t; the orthogonal one
    // has no along-path error, so the sag leaves a phase along the path (a few cm of s) but the
    // distance to the path is the same after the transient.
    let dur = ("duration = 30.0", "duration = 10.0".to_string());
    let non = simulate(
        &scenario(
            "paper-helix.toml",
            &on_path_edits("", "non-orthogonal", std::slice::from_ref(&dur)),
        ),
        true,
        &mut |_| {},
    );
    let orth = simulate(
        &scenario("paper-helix.toml", &on_path_edits("", "orthogonal", &[dur])),
        true,
        &mut |_| {},
    );
    assert!(non.termination.is_completed(), "{}", non.termination);
    assert!(orth.termination.is_completed(), "{}", orth.termination);
    let (dq, de, ds) = differences(&non, &orth, 1.0);
    let d1 = column(&orth, "e_d1")
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    let e_max = column(&orth, "e_d_norm")[1001..]
        .iter()
        .fold(0.0_f64, |m, v| m.max(*v));
    eprintln!(
        "paper case on the path, t ≥ 1 s: max |Δ‖e_d‖| = {de:e} m, max |Δq| = {dq:e} rad, max |Δs| = {ds:e} m; max ‖e_d‖ (orthogonal) = {e_max:e} m; max |d1| = {d1:e} m"
    );
    assert!(d1 < 1e-9, "|d1| = {d1:e} m");
    assert!(e_max < 1e-3, "‖e_d‖ = {e_max:e} m after 1 s");
    assert!(de < 1e-4, "|Δ‖e_d‖| = {de:e} m after 1 s");
}

#[test]
fn the_paper_start_projects_before_the_path_and_the_orthogonal_run_says_so() {
    // p(q0) is 1.4 mm behind r(0): its closest point is at s ≈ −1.4 mm, outside [0, ∞).
    let s = scenario(
        "paper-helix.toml",
        &[(
            "k_k = 50.0",
            "k_k = 50.0\nprojection = \"orthogonal\"".into(),
        )],
    );
    let r = simulate(&s, true, &mut |_| {});
    assert_eq!(
        r.termination.kind,
        TerminationKind::Projection,
        "{}",
        r.termination
    );
    assert_eq!(r.termination.time, 0.0);
    assert!(
        r.termination.detail.contains("outside the path's domain"),
        "{}",
        r.termination
    );
}

#[test]
fn a_guess_beyond_the_centre_of_curvature_is_a_fold() {
    // The continuation at the opposite side of the helix (u = π): d2 ≈ 2a, 1 − κ d2 ≈ −0.98.
    let s = scenario("paper-helix.toml", &on_path_edits("", "orthogonal", &[]));
    let mut sim = s.simulation();
    let mut x = sim.x().to_vec();
    let cl = sim.closed_loop_mut();
    let c = (0.5_f64.powi(2) + 0.05_f64.powi(2)).sqrt();
    x[cl.layout.s()] = std::f64::consts::PI * c;
    cl.control(0.0, &x);
    match cl.projection_failure {
        Some(ProjectionFailure::Fold { margin, .. }) => assert!(margin < 0.0, "{margin}"),
        other => panic!("expected a fold, found {other:?}"),
    }
}

#[test]
fn halfway_between_two_turns_the_orthogonal_start_jumps_a_turn_and_the_paper_one_does_not_care() {
    // The helix (pitch 2πb = 0.314 m) lowered by πb ± 1 mm: p(q0) sits 1 mm above or below the
    // height halfway between the turns through s ≈ 0 and s ≈ 2πc = 3.157 m, where the closest
    // point is not unique. K_k = 2 1/s for the 0.16 m reach; 15 s so that the search window
    // [0, s_d(15 s)] holds both turns.
    let run = |dz: f64, projection: &str| {
        let z = -std::f64::consts::PI * 0.05 + dz;
        simulate(
            &scenario(
                "helix-off-path.toml",
                &[
                    (
                        "origin = [0.0, 0.0, 0.03]",
                        format!("origin = [0.0, 0.0, {z:?}]"),
                    ),
                    (
                        "k_k = 10.0",
                        format!("k_k = 2.0\nprojection = \"{projection}\""),
                    ),
                    ("duration = 10.0", "duration = 15.0".into()),
                ],
            ),
            true,
            &mut |_| {},
        )
    };
    let s0 = |r: &RunResult| column(r, "s")[0];
    let (up, down) = (run(-1e-3, "orthogonal"), run(1e-3, "orthogonal"));
    let jump = s0(&up) - s0(&down);
    eprintln!(
        "orthogonal: s(0) = {:.4} m and {:.4} m for starts 2 mm apart ({}; {})",
        s0(&up),
        s0(&down),
        up.termination,
        down.termination
    );
    assert!(jump > 3.0, "the closest point jumps a turn: {jump} m");
    let (up, down) = (run(-1e-3, "non-orthogonal"), run(1e-3, "non-orthogonal"));
    for r in [&up, &down] {
        assert!(r.termination.is_completed(), "{}", r.termination);
        let e = *column(r, "e_d_norm").last().unwrap();
        assert!(e < 2e-3, "non-orthogonal ‖e_d‖ at the end = {e} m");
    }
    let (_, de, ds) = differences(&up, &down, 0.0);
    eprintln!("non-orthogonal: |Δs| = {ds:e} m, |Δ‖e_d‖| = {de:e} m");
    assert_eq!(ds, 0.0, "s follows the profile in both");
    assert!(de < 3e-3, "|Δ‖e_d‖| = {de} m");
}
