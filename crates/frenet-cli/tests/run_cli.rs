//! `frenet run` in-process: what it writes, what it refuses, and that a refusal writes nothing.

use std::path::{Path, PathBuf};

use clap::Parser;
use frenet_cli::{Cli, run};

mod common;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("frenet-run-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn frenet(args: &[&str]) -> (anyhow::Result<u8>, String) {
    let cli = Cli::try_parse_from(std::iter::once("frenet").chain(args.iter().copied())).unwrap();
    let mut out = Vec::new();
    let r = run(cli, &mut out);
    (r, String::from_utf8(out).unwrap())
}

fn repo(p: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(p)
        .display()
        .to_string()
}

#[test]
fn run_writes_every_output_and_refuses_to_overwrite() {
    let dir = scratch("paper");
    let out = dir.join("paper");
    let out_s = out.display().to_string();
    // The main job exactly: no scenario, the whole 30 s paper case, every output.
    let (r, stdout) = frenet(&["run", "--out", &out_s]);
    assert_eq!(r.unwrap(), 0);
    assert!(stdout.contains("completed"), "{stdout}");
    assert!(stdout.contains("max ‖e_d‖ after 1 s"), "{stdout}");
    for f in ["timeseries.csv", "summary.json"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    for stem in [
        "path_3d",
        "e_d",
        "e_d_zoom",
        "e_q_dot_large",
        "e_q_dot_small",
        "u_large",
        "u_small",
        "gain",
    ] {
        let f = out.join(format!("{stem}.svg"));
        assert!(
            std::fs::metadata(&f)
                .map(|m| m.len() > 1000)
                .unwrap_or(false),
            "{}",
            f.display()
        );
        // SVG only by default (`[output] figures`).
        assert!(!out.join(format!("{stem}.png")).exists(), "{stem}.png");
    }
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with("t,s,s_dot,e_d1,e_d2,e_d3,e_d_norm,q1,"),
        "{header}"
    );
    assert!(
        header.contains(",p_x,p_y,p_z,r_x,r_y,r_z,sigma_min,u_applied1,"),
        "{header}"
    );
    assert!(
        header.ends_with(",u_applied7,orient_drift,e_o1,e_o2,e_o3"),
        "{header}"
    );
    assert_eq!(header.split(',').count(), 16 + 7 * 7 + 4);
    assert_eq!(csv.lines().count(), 1 + 30001);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["termination"]["kind"], "completed");
    assert_eq!(summary["scenario"]["name"], "paper-helix");
    assert!(
        summary["metrics"]["e_d_norm"]["after"][1]["max"]
            .as_f64()
            .unwrap()
            < 2e-3
    );
    // One band per ė_q,i (±2λ/K_d) and one for ‖E‖ (λ), from the law's signals.
    let bands = summary["metrics"]["bands"].as_array().unwrap();
    assert_eq!(bands.len(), 8);
    assert_eq!(bands[0]["column"], "e_q_dot1");
    assert_eq!(bands[0]["bound"], 2.0 * 0.1 / 5.0);
    assert_eq!(bands[7]["column"], "E_norm");

    // A second run into the same directory is refused unless --force.
    let (r, _) = frenet(&["run", "--out", &out_s, "--duration", "0.5", "--no-plots"]);
    let msg = format!("{:#}", r.unwrap_err());
    assert!(
        msg.contains("already exists") && msg.contains("--force"),
        "{msg}"
    );
    let (r, _) = frenet(&[
        "run",
        "--out",
        &out_s,
        "--duration",
        "0.5",
        "--no-plots",
        "--force",
        "-q",
    ]);
    assert_eq!(r.unwrap(), 0);
    assert_eq!(
        std::fs::read_to_string(out.join("timeseries.csv"))
            .unwrap()
            .lines()
            .count(),
        1 + 501
    );
    assert!(
        !out.join("e_d.svg").exists(),
        "--force replaces the whole directory"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The error of a short `frenet run --out TARGET --force` that must be refused.
fn refused_forced_run(target: &str) -> String {
    let args = [
        "run",
        "--out",
        target,
        "--duration",
        "0.05",
        "--no-plots",
        "--force",
        "-q",
    ];
    format!("{:#}", frenet(&args).0.unwrap_err())
}

/// `--figures` writes the formats it names (recorded in summary.json as the override of
/// `output.figures`), and a list it cannot take is refused with the scenario's message before
/// anything is written.
#[test]
fn figures_are_written_as_the_files_asked_for() {
    let dir = scratch("formats");
    let files = common::files_with_extension;
    // A half-second paper run into `out` with `--figures flag`.
    let run = |out: &std::path::Path, flag: &str| {
        let out_s = out.display().to_string();
        frenet(&[
            "run",
            "--out",
            &out_s,
            "--duration",
            "0.5",
            "-q",
            "--figures",
            flag,
        ])
        .0
    };
    for (flag, svg, png) in [("png", false, true), ("svg,png", true, true)] {
        let out = dir.join(flag.replace(',', "-"));
        assert_eq!(run(&out, flag).unwrap(), 0);
        assert_eq!(files(&out, "svg") > 0, svg, "{flag}");
        assert_eq!(files(&out, "png") > 0, png, "{flag}");
        // The flag is an override of the scenario, kept in summary.json.
        let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
        let summary: serde_json::Value = serde_json::from_str(&summary).unwrap();
        let list: Vec<&str> = flag.split(',').collect();
        assert_eq!(
            summary["scenario"]["figures"],
            serde_json::json!(list),
            "{flag}"
        );
    }
    let out = dir.join("bad");
    for (flag, expected) in [
        (
            "jpg",
            "--figures: expected svg and/or png (comma-separated), found \"jpg\"",
        ),
        ("svg,svg", "output.figures[1]: \"svg\" is listed twice"),
    ] {
        let r = run(&out, flag);
        let msg = format!("{:#}", r.unwrap_err());
        assert!(msg.contains(expected), "{flag}: {msg}");
        assert!(!out.exists(), "{flag}: nothing written");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--force` replaces an earlier result only: a directory holding anything else, a file, or a
/// path without a name of its own is refused before the run and keeps everything it held.
#[test]
fn force_never_deletes_what_is_not_a_result() {
    let dir = scratch("force");
    let precious = dir.join("sources");
    std::fs::create_dir_all(precious.join("sub")).unwrap();
    std::fs::write(precious.join("sub/keep.txt"), "precious").unwrap();
    let file = dir.join("notes.txt");
    std::fs::write(&file, "notes").unwrap();
    for target in [&precious, &file] {
        let t = target.display().to_string();
        let msg = refused_forced_run(&t);
        assert!(msg.contains(&t), "{msg}");
        assert!(
            msg.contains("not a frenet result") || msg.contains("not a directory"),
            "{msg}"
        );
    }
    assert_eq!(
        std::fs::read_to_string(precious.join("sub/keep.txt")).unwrap(),
        "precious"
    );
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "notes");
    // Only paths inside the scratch directory, so that a regression cannot delete anything else.
    let (up1, up2) = (precious.join("sub/.."), precious.join("sub/x/../.."));
    for target in [up1.display().to_string(), up2.display().to_string()] {
        let target = target.as_str();
        let msg = refused_forced_run(target);
        assert!(
            msg.contains("names a directory of its own"),
            "{target}: {msg}"
        );
    }
    // Nothing was staged beside the refused targets.
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_bad_scenario_writes_nothing() {
    let dir = scratch("bad");
    let text = std::fs::read_to_string(repo("scenarios/paper-helix.toml")).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        text.replace("-1.54, -106.32, -87.16]", "-1.54, -106.32]"),
    )
    .unwrap();
    let out = dir.join("result");
    let (r, _) = frenet(&[
        "run",
        &bad.display().to_string(),
        "--out",
        &out.display().to_string(),
    ]);
    let msg = format!("{:#}", r.unwrap_err());
    assert!(
        msg.contains("bad.toml") && msg.contains("robot.q0_deg"),
        "{msg}"
    );
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(
        left,
        vec![std::ffi::OsString::from("bad.toml")],
        "nothing but the input may remain"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_diverging_run_keeps_its_results_and_exits_with_3() {
    let dir = scratch("rk4");
    let text = std::fs::read_to_string(repo("scenarios/paper-helix.toml")).unwrap();
    let f = dir.join("rk4.toml");
    std::fs::write(
        &f,
        text.replace("integrator = \"semi-implicit\"", "integrator = \"rk4\""),
    )
    .unwrap();
    let out = dir.join("result");
    let (r, stdout) = frenet(&[
        "run",
        &f.display().to_string(),
        "--out",
        &out.display().to_string(),
        "--no-plots",
    ]);
    assert_eq!(r.unwrap(), 3);
    assert!(
        stdout.contains("diverged")
            || stdout.contains("torque-limit")
            || stdout.contains("non-finite"),
        "{stdout}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_ne!(summary["termination"]["kind"], "completed");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn every_shipped_scenario_runs() {
    let dir = scratch("all");
    let mut count = 0;
    for entry in std::fs::read_dir(repo("scenarios")).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|e| e == "toml") {
            let out = dir.join(p.file_stem().unwrap());
            let (r, stdout) = frenet(&[
                "run",
                &p.display().to_string(),
                "--out",
                &out.display().to_string(),
                "--duration",
                "2",
                "--no-plots",
            ]);
            assert_eq!(r.unwrap(), 0, "{}: {stdout}", p.display());
            count += 1;
        }
    }
    assert!(count >= 4);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn set_overrides_go_through_the_scenario_validation() {
    let dir = scratch("set");
    let out = dir.join("pd").display().to_string();
    // Switching the law re-validates the whole section: λ-tracking's fields are refused by name.
    let (r, _) = frenet(&[
        "run",
        "--set",
        "controller.dynamic.type=pd-gravity",
        "--out",
        &out,
        "-q",
    ]);
    let msg = format!("{:#}", r.unwrap_err());
    assert!(
        msg.contains("controller.dynamic.k0: not used by `type = \"pd-gravity\"`")
            || msg.contains("controller.dynamic.lambda: not used by"),
        "{msg}"
    );
    assert!(!dir.join("pd").exists(), "a refusal writes nothing");
    // A whole table in one value, then a later override of one of its fields.
    let (r, _) = frenet(&[
        "run",
        "--set",
        "controller.dynamic={type=\"pd-gravity\", k_p=100.0, k_d=20.0}",
        "--set",
        "controller.dynamic.k_d=25",
        "--duration",
        "0.2",
        "--no-plots",
        "-q",
        "--out",
        &out,
    ]);
    assert_eq!(r.unwrap(), 0);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("pd/summary.json")).unwrap())
            .unwrap();
    let dy = &summary["scenario"]["dynamic"];
    assert_eq!(dy["type"], "pd-gravity");
    assert_eq!(dy["k_d"][6], 25.0);
    assert_eq!(summary["scenario"]["duration"], 0.2);
    // A bad value is blamed on the override that set it.
    let (r, _) = frenet(&["run", "--set", "controller.kinematic.k_k=0", "-q"]);
    let msg = format!("{:#}", r.unwrap_err());
    assert!(
        msg.contains("controller.kinematic.k_k")
            && msg.contains("(set by --set controller.kinematic.k_k=0)"),
        "{msg}"
    );
    let (r, _) = frenet(&["run", "--set", "simulation.duration", "-q"]);
    assert!(format!("{:#}", r.unwrap_err()).contains("FIELD=VALUE"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The paper's column is shown beside a scenario that declares `reproduces = "paper-section-5"`
/// and beside no other (a UR5 on its own helix was shown "paper (section 5)").
#[test]
fn the_paper_column_only_for_a_reproduction_of_the_paper() {
    let dir = scratch("paper-column");
    let text = std::fs::read_to_string(repo("scenarios/paper-helix.toml")).unwrap();
    let line = "reproduces = \"paper-section-5\"";
    assert!(text.contains(line));
    let own = dir.join("own-helix.toml");
    std::fs::write(
        &own,
        text.replacen(line, "", 1).replacen("paper-helix", "own", 1),
    )
    .unwrap();
    let paper_cells = [
        "paper (section 5)",
        "slight initial deviation",
        "0.1–1 mm (experiment)",
        "smaller in simulation",
        "0.126 (docs/reference.md)",
    ];
    // The paper's case with another law is not the paper's case either.
    let pd = "controller.dynamic={type=\"pd-gravity\", k_p=100.0, k_d=20.0}";
    for (name, scenario, set, reproduces) in [
        ("paper", repo("scenarios/paper-helix.toml"), None, true),
        ("own", own.display().to_string(), None, false),
        ("pd", repo("scenarios/paper-helix.toml"), Some(pd), false),
    ] {
        let out = dir.join(name);
        let out_s = out.display().to_string();
        let mut args = vec![
            "run",
            &scenario,
            "--out",
            &out_s,
            "--duration",
            "1.5",
            "--no-plots",
        ];
        if let Some(set) = set {
            args.extend(["--set", set]);
        }
        let (r, stdout) = frenet(&args);
        assert_eq!(r.unwrap(), 0);
        assert!(stdout.contains("max ‖e_d‖ after 1 s"), "{stdout}");
        for cell in paper_cells {
            assert_eq!(stdout.contains(cell), reproduces, "{cell:?} in:\n{stdout}");
        }
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        // The declaration is recorded as written.
        let expected = if name != "own" {
            serde_json::json!("paper-section-5")
        } else {
            serde_json::Value::Null
        };
        assert_eq!(summary["scenario"]["reproduces"], expected);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_run_without_figures_writes_the_csv_a_run_with_figures_writes() {
    // Without figures the rows live only in the CSV stream's blocks (docs/outputs.md); with
    // them in the recorder too. The files are the same, for a run that completes (several
    // blocks and a partial one) and for one that a joint-speed guard stops in its first block.
    let dir = scratch("file-only");
    let stop = "simulation.limits.max_q_dot=0.3";
    for (tag, extra) in [("complete", None), ("early", Some(stop))] {
        let mut csvs = Vec::new();
        for plots in [true, false] {
            let out = dir.join(format!("{tag}-{plots}"));
            let out_s = out.display().to_string();
            let mut args = vec!["run", "--out", &out_s, "--duration", "3", "-q"];
            if !plots {
                args.push("--no-plots");
            }
            if let Some(set) = extra {
                args.extend(["--set", set]);
            }
            let (r, _) = frenet(&args);
            assert_eq!(r.unwrap(), if extra.is_some() { 3 } else { 0 }, "{tag}");
            assert_eq!(out.join("e_d.svg").exists(), plots, "{tag}");
            csvs.push(std::fs::read(out.join("timeseries.csv")).unwrap());
        }
        let rows = csvs[0].iter().filter(|&&b| b == b'\n').count() - 1;
        if extra.is_some() {
            assert!((2..3001).contains(&rows), "{tag}: {rows} rows");
        } else {
            assert_eq!(rows, 3001, "{tag}");
        }
        assert!(csvs[0] == csvs[1], "{tag}: the CSVs differ");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
