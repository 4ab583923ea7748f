//! The figure set of `frenet run`: the applied torque drawn where it differs from the commanded
//! (torque limits and an actuator model), and only there; an early termination marked on every
//! time axis, and only then.

use clap::Parser;
use frenet_cli::{Cli, run};

fn frenet_run(scenario: &str, out: &std::path::Path, set: &[&str]) -> i32 {
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(scenario);
    let args = [
        "frenet",
        "run",
        &file.display().to_string(),
        "--out",
        &out.display().to_string(),
        "--duration",
        "0.3",
        "-q",
    ];
    let sets = set.iter().flat_map(|s| ["--set", s]);
    let cli = Cli::try_parse_from(args.into_iter().chain(sets)).unwrap();
    run(cli, &mut Vec::new()).unwrap() as i32
}

#[test]
fn applied_torque_is_drawn_only_where_it_differs_from_the_commanded() {
    let dir = std::env::temp_dir().join(format!("frenet-figures-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(
        frenet_run("paper-experiment-like.toml", &dir.join("exp"), &[]),
        0
    );
    assert_eq!(frenet_run("paper-helix.toml", &dir.join("ideal"), &[]), 0);
    let svg = |run: &str| std::fs::read_to_string(dir.join(run).join("u_large.svg")).unwrap();
    // The figure's title and each panel's, saying what the samples show: the scenario's
    // one-period (1 ms) delay, no saturation, so the same curve 1 ms later (not drawn).
    assert_eq!(svg("exp").matches("applied").count(), 5);
    assert_eq!(
        svg("exp")
            .matches("applied = commanded delayed 1 ms (not drawn)")
            .count(),
        4
    );
    assert_eq!(svg("ideal").matches("applied").count(), 0);
    // Clamped torques (K_d = 50 under the continuous limits: u1 saturates for 4 ms): the
    // applied torque is drawn, in joint 1's panel only.
    let limited = ["plant.torque_limit=continuous", "controller.dynamic.k_d=50"];
    assert_eq!(
        frenet_run("paper-helix.toml", &dir.join("clamped"), &limited),
        0
    );
    let clamped = svg("clamped");
    assert_eq!(clamped.matches("applied (limited)").count(), 1);
    assert!(!clamped.contains("(not drawn)"));
    for f in ["q_large.svg", "q_small.svg", "progress.svg"] {
        assert!(dir.join("ideal").join(f).is_file(), "{f}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The time-series figures of a run directory (all but the 3D path), as SVG text.
fn time_series_svgs(dir: &std::path::Path) -> Vec<(String, String)> {
    let mut v: Vec<(String, String)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "svg"))
        .filter(|p| !p.ends_with("path_3d.svg"))
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p.file_name().unwrap().to_string_lossy().into_owned(), text)
        })
        .collect();
    v.sort();
    v
}

#[test]
fn an_early_termination_is_marked_on_every_time_axis_and_only_then() {
    let dir = std::env::temp_dir().join(format!("frenet-figures-end-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    // |q̇2| passes 0.5 rad/s at t = 0.027 s on the paper case: `diverged` (exit code 3).
    let code = frenet_run(
        "paper-helix.toml",
        &dir.join("early"),
        &["simulation.limits.max_q_dot=0.5"],
    );
    assert_eq!(code, 3);
    let summary = std::fs::read_to_string(dir.join("early/summary.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&summary).unwrap();
    assert_eq!(json["termination"]["kind"], "diverged");
    let label = format!(
        "ended early: diverged at t = {:.3} s",
        json["termination"]["time"].as_f64().unwrap()
    );
    let early = time_series_svgs(&dir.join("early"));
    assert!(early.len() >= 8, "{}", early.len());
    for (name, svg) in &early {
        // One label per panel, as many as the panels' x axis names.
        let panels = svg.matches("t [s]").count();
        assert!(panels >= 1, "{name}");
        assert_eq!(
            svg.matches(label.as_str()).count(),
            panels,
            "{name}: {label}"
        );
    }
    // The same run with its limit not reached: no marker anywhere.
    assert_eq!(frenet_run("paper-helix.toml", &dir.join("whole"), &[]), 0);
    for (name, svg) in time_series_svgs(&dir.join("whole")) {
        assert!(!svg.contains("ended early"), "{name}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A law's own signals get figures of their own (PID's ∫e_q, computed torque's q̈_ref), per
/// joint group, titled from the signal's description; the paper's law keeps the paper's set.
#[test]
fn each_law_s_own_signals_are_drawn_and_no_others() {
    let dir = std::env::temp_dir().join(format!("frenet-signal-figures-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let stems = |run: &str| -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir.join(run))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter_map(|f| f.strip_suffix(".svg").map(str::to_string))
            .collect();
        v.sort();
        v
    };
    for law in ["pid", "computed-torque", "lambda-tracking"] {
        let scenario = format!("shootout/{law}.toml");
        assert_eq!(frenet_run(&scenario, &dir.join(law), &[]), 0, "{law}");
    }
    let (pid, ct, paper) = (
        stems("pid"),
        stems("computed-torque"),
        stems("lambda-tracking"),
    );
    let own = |v: &[String], name: &str| v.iter().filter(|s| s.starts_with(name)).count();
    assert_eq!(own(&pid, "e_q_int_"), 2, "{pid:?}");
    assert_eq!(own(&ct, "q_ddot_ref_"), 2, "{ct:?}");
    // The stage's q̇_ref and e_q are in the CSV only; K and ‖E‖ only for λ-tracking (gain).
    for v in [&pid, &ct, &paper] {
        assert_eq!(own(v, "q_dot_ref"), 0, "{v:?}");
        assert_eq!(own(v, "e_q_large") + own(v, "e_q_small"), 0, "{v:?}");
    }
    assert!(paper.contains(&"gain".to_string()) && !pid.contains(&"gain".to_string()));
    let mut expected_paper = pid.clone();
    expected_paper.retain(|s| !s.starts_with("e_q_int_"));
    expected_paper.push("gain".into());
    expected_paper.sort();
    assert_eq!(paper, expected_paper, "λ-tracking: the fixed set plus gain");
    let svg = std::fs::read_to_string(dir.join("pid/e_q_int_large.svg")).unwrap();
    assert!(svg.contains("∫e_q dt (e_q_int), large joints"), "the title");
    assert!(svg.contains("[rad·s]"), "the unit");
    let panels = svg
        .lines()
        .filter(|l| l.trim_start().starts_with("joint "))
        .count();
    assert_eq!(panels, 4, "joints 1–4");
    std::fs::remove_dir_all(&dir).unwrap();
}
