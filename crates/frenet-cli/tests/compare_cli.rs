//! `frenet compare`: a log made from a run's own t and q reproduces its e_d; logs at another
//! rate are resampled; mismatches are refused with a clear message.

use std::path::{Path, PathBuf};

use clap::Parser;
use frenet_cli::{Cli, run};

fn scratch(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("frenet-compare-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn frenet(args: &[String]) -> anyhow::Result<u8> {
    let cli =
        Cli::try_parse_from(std::iter::once("frenet".to_string()).chain(args.iter().cloned()))
            .unwrap();
    let mut out = Vec::new();
    run(cli, &mut out)
}

fn s(p: &Path) -> String {
    p.display().to_string()
}

fn paper() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-helix.toml")
}

/// Runs the paper case for 1.2 s into dir/run and writes a log with t, q1..q7 of every
/// `stride`-th row (no q̇, no s: they must be recomputed).
fn run_and_log(dir: &Path, stride: usize, extra_cols: &str) -> (PathBuf, PathBuf) {
    let run_dir = dir.join("run");
    assert_eq!(
        frenet(&[
            "run".into(),
            s(&paper()),
            "--out".into(),
            s(&run_dir),
            "--duration".into(),
            "1.2".into(),
            "--no-plots".into(),
            "-q".into()
        ])
        .unwrap(),
        0
    );
    let csv = std::fs::read_to_string(run_dir.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let keep: Vec<usize> = std::iter::once("t")
        .chain(["q1", "q2", "q3", "q4", "q5", "q6", "q7"])
        .chain(extra_cols.split(',').filter(|c| !c.is_empty()))
        .map(|c| header.iter().position(|h| *h == c).unwrap())
        .collect();
    let mut log = keep
        .iter()
        .map(|&j| header[j])
        .collect::<Vec<_>>()
        .join(",")
        + "\n";
    for (i, line) in lines.enumerate() {
        if i % stride == 0 {
            let f: Vec<&str> = line.split(',').collect();
            log += &(keep.iter().map(|&j| f[j]).collect::<Vec<_>>().join(",") + "\n");
        }
    }
    let log_file = dir.join("robot-log.csv");
    std::fs::write(&log_file, log).unwrap();
    (run_dir, log_file)
}

fn diff_max(json: &serde_json::Value, signal: &str) -> f64 {
    let sig = json["signals"]
        .as_array()
        .unwrap()
        .iter()
        .find(|x| x["name"] == signal)
        .unwrap_or_else(|| panic!("{signal}"));
    sig["diff"][0]["max_abs"].as_f64().unwrap()
}

#[test]
fn a_log_of_a_runs_t_and_q_reproduces_its_e_d() {
    let dir = scratch("same");
    let (run_dir, log) = run_and_log(&dir, 1, "");
    let out = dir.join("cmp");
    let code = frenet(&[
        "compare".into(),
        s(&run_dir),
        s(&log),
        "--scenario".into(),
        s(&paper()),
        "--out".into(),
        s(&out),
        "--no-plots".into(),
    ])
    .unwrap();
    assert_eq!(code, 0);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("compare.json")).unwrap()).unwrap();
    assert_eq!(json["grid"]["dt"].as_f64().unwrap(), 1e-3);
    for sig in ["e_d1", "e_d2", "e_d3", "e_d_norm"] {
        let d = diff_max(&json, sig);
        assert!(d <= 1e-9, "{sig}: {d:e}");
    }
    // The run's own e_d is not zero, so the comparison is not vacuous.
    let sig = json["signals"]
        .as_array()
        .unwrap()
        .iter()
        .find(|x| x["name"] == "e_d_norm")
        .unwrap();
    assert!(sig["a"][0]["max_abs"].as_f64().unwrap() > 1e-3);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_2ms_log_against_a_1ms_run_is_resampled_and_compared_with_figures() {
    let dir = scratch("resample");
    let (run_dir, log) = run_and_log(
        &dir,
        2,
        "q_dot1,q_dot2,q_dot3,q_dot4,q_dot5,q_dot6,q_dot7,u1,u2,u3,u4,u5,u6,u7",
    );
    let out = dir.join("cmp");
    let code = frenet(&[
        "compare".into(),
        s(&log),
        s(&run_dir),
        "--scenario".into(),
        s(&paper()),
        "--out".into(),
        s(&out),
        "--labels".into(),
        "experiment,simulation".into(),
        "--figures".into(),
        "svg,png".into(),
    ])
    .unwrap();
    assert_eq!(code, 0);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("compare.json")).unwrap()).unwrap();
    assert_eq!(json["grid"]["dt"].as_f64().unwrap(), 2e-3);
    assert_eq!(json["grid"]["samples"].as_u64().unwrap(), 601);
    assert!(diff_max(&json, "e_d_norm") <= 1e-9);
    // With q̇ in the log the velocity errors are recomputed exactly too; u is compared as logged.
    assert!(
        diff_max(&json, "e_q_dot1") <= 1e-9,
        "{}",
        diff_max(&json, "e_q_dot1")
    );
    assert_eq!(diff_max(&json, "u7"), 0.0);
    for f in ["e_d.png", "e_q_dot_large.svg", "u_small.png", "path_3d.png"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn mismatches_are_refused_with_a_clear_message() {
    let dir = scratch("refuse");
    let (run_dir, log) = run_and_log(&dir, 1, "");
    let refuse = |args: Vec<String>, needles: &[&str]| {
        let msg = format!("{:#}", frenet(&args).unwrap_err());
        for n in needles {
            assert!(msg.contains(n), "{msg:?} should contain {n:?}");
        }
    };
    let out = s(&dir.join("never"));
    // A log without its scenario.
    refuse(
        vec![
            "compare".into(),
            s(&run_dir),
            s(&log),
            "--out".into(),
            out.clone(),
        ],
        &["--scenario"],
    );
    // An input that does not exist is named as such.
    let missing = s(&dir.join("no-such-run"));
    refuse(
        vec![
            "compare".into(),
            s(&run_dir),
            missing.clone(),
            "--out".into(),
            out.clone(),
        ],
        &[&missing, "no such run directory or log file"],
    );
    // A run directory whose time column goes back, or whose CSV holds no joint columns.
    let csv = std::fs::read_to_string(run_dir.join("timeseries.csv")).unwrap();
    for (name, text, needle) in [
        (
            "back",
            csv.replacen("\n0.008,", "\n0.1,", 1),
            "time must increase strictly",
        ),
        ("garbage", "garbage\n1\n2\n".to_string(), "no column 't'"),
        (
            "no-joints",
            "t,x\n0,1\n1,2\n".to_string(),
            "no joint columns",
        ),
    ] {
        assert_ne!(text, csv, "test bug: {name} left the CSV as it was");
        let bad = dir.join(name);
        std::fs::create_dir_all(&bad).unwrap();
        std::fs::copy(run_dir.join("summary.json"), bad.join("summary.json")).unwrap();
        std::fs::write(bad.join("timeseries.csv"), text).unwrap();
        refuse(
            vec![
                "compare".into(),
                s(&run_dir),
                s(&bad),
                "--out".into(),
                out.clone(),
            ],
            &[name, needle],
        );
    }
    // Joint counts.
    let text = std::fs::read_to_string(&log).unwrap();
    let six: String = text
        .lines()
        .map(|l| l.rsplit_once(',').unwrap().0.to_string() + "\n")
        .collect();
    let six_file = dir.join("six.csv");
    std::fs::write(&six_file, six).unwrap();
    refuse(
        vec![
            "compare".into(),
            s(&run_dir),
            s(&six_file),
            "--scenario".into(),
            s(&paper()),
            "--out".into(),
            out.clone(),
        ],
        &["joint counts differ", "q1..q6", "7 joints"],
    );
    // Units.
    let deg_file = dir.join("deg.csv");
    std::fs::write(&deg_file, text.replacen("q1,", "q1_deg,", 1)).unwrap();
    refuse(
        vec![
            "compare".into(),
            s(&run_dir),
            s(&deg_file),
            "--scenario".into(),
            s(&paper()),
            "--out".into(),
            out.clone(),
        ],
        &["q1_deg", "units"],
    );
    // Time ranges: a log shifted by 10 s does not overlap.
    let shifted: String = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 0 {
                return l.to_string() + "\n";
            }
            let (t, rest) = l.split_once(',').unwrap();
            format!("{},{rest}\n", t.parse::<f64>().unwrap() + 10.0)
        })
        .collect();
    let shifted_file = dir.join("shifted.csv");
    std::fs::write(&shifted_file, shifted).unwrap();
    refuse(
        vec![
            "compare".into(),
            s(&run_dir),
            s(&shifted_file),
            "--scenario".into(),
            s(&paper()),
            "--out".into(),
            out.clone(),
        ],
        &["do not overlap"],
    );
    // Robots.
    let vision = dir.join("vision.toml");
    std::fs::write(
        &vision,
        std::fs::read_to_string(paper())
            .unwrap()
            .replace("\"kinova-gen3\"", "\"kinova-gen3-vision\""),
    )
    .unwrap();
    refuse(
        vec![
            "compare".into(),
            s(&run_dir),
            s(&log),
            "--scenario".into(),
            s(&vision),
            "--out".into(),
            out.clone(),
        ],
        &["robots differ", "kinova-gen3-vision"],
    );
    // A malformed log names the line and column.
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, text.replacen("\n0,", "\nzero,", 1)).unwrap();
    refuse(
        vec![
            "compare".into(),
            s(&run_dir),
            s(&bad),
            "--scenario".into(),
            s(&paper()),
            "--out".into(),
            out.clone(),
        ],
        &["line 2", "column 't'"],
    );
    assert!(!dir.join("never").exists(), "a refusal writes nothing");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// "Same robot" is decided by the URDF file, not its path as text: `arm.urdf`,
/// `sub/../arm.urdf` and a copy of it are the same robot; a URDF with another mass is not.
#[test]
fn the_same_urdf_by_another_path_is_the_same_robot() {
    let dir = scratch("urdf-paths");
    let urdf = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/kinova_gen3.urdf"),
    )
    .unwrap();
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    std::fs::create_dir_all(dir.join("copy")).unwrap();
    std::fs::write(dir.join("arm.urdf"), &urdf).unwrap();
    std::fs::write(dir.join("copy/arm.urdf"), &urdf).unwrap();
    let heavier = urdf.replacen("<mass value=\"1.3773\"/>", "<mass value=\"1.5\"/>", 1);
    assert_ne!(heavier, urdf);
    std::fs::write(dir.join("heavier.urdf"), heavier).unwrap();
    let paper = std::fs::read_to_string(paper()).unwrap();
    let model = "model = \"kinova-gen3\"";
    assert!(paper.contains(model));
    let run_with = |name: &str, urdf_path: &str| {
        let f = dir.join(format!("{name}.toml"));
        let robot = format!("urdf = \"{urdf_path}\"\ntip = \"end_effector_link\"");
        std::fs::write(&f, paper.replacen(model, &robot, 1)).unwrap();
        let out = dir.join(name);
        let args = [
            "run",
            &s(&f),
            "--out",
            &s(&out),
            "--duration",
            "1.2",
            "--no-plots",
            "-q",
        ];
        assert_eq!(frenet(&args.map(String::from)).unwrap(), 0, "{name}");
        out
    };
    let a = run_with("a", "arm.urdf");
    let b = run_with("b", "sub/../arm.urdf");
    let c = run_with("c", "copy/arm.urdf");
    let d = run_with("d", "heavier.urdf");
    let compare = |x: &Path, y: &Path, out: &str| {
        let args = [
            "compare",
            &s(x),
            &s(y),
            "--out",
            &s(&dir.join(out)),
            "--no-plots",
        ];
        frenet(&args.map(String::from))
    };
    assert_eq!(compare(&a, &b, "ab").unwrap(), 0);
    assert_eq!(compare(&a, &c, "ac").unwrap(), 0);
    let msg = format!("{:#}", compare(&a, &d, "ad").unwrap_err());
    assert!(
        msg.contains("robots differ") && msg.contains("heavier.urdf"),
        "{msg}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Like `frenet` but returns what the command printed.
fn frenet_printed(args: &[String]) -> anyhow::Result<String> {
    let cli =
        Cli::try_parse_from(std::iter::once("frenet".to_string()).chain(args.iter().cloned()))
            .unwrap();
    let mut out = Vec::new();
    run(cli, &mut out)?;
    Ok(String::from_utf8(out).unwrap())
}

/// Runs the paper case for 1.5 s into dir/<name> with the joint-space law `law` (a TOML
/// inline table, or None for the paper's λ-tracking).
fn run_law(dir: &Path, name: &str, law: Option<&str>) -> PathBuf {
    let out = dir.join(name);
    let mut args: Vec<String> = vec![
        "run".into(),
        s(&paper()),
        "--out".into(),
        s(&out),
        "--duration".into(),
        "1.5".into(),
        "--no-plots".into(),
        "-q".into(),
    ];
    if let Some(law) = law {
        args.extend(["--set".into(), format!("controller.dynamic={law}")]);
    }
    assert_eq!(frenet(&args).unwrap(), 0);
    out
}

fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// A column of a timeseries.csv, read here without the CLI's table code.
fn csv_column(run_dir: &Path, name: &str) -> Vec<f64> {
    let csv = std::fs::read_to_string(run_dir.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    let j = lines
        .next()
        .unwrap()
        .split(',')
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"));
    lines
        .map(|l| l.split(',').nth(j).unwrap().parse().unwrap())
        .collect()
}

fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-12 * b.abs().max(1e-300),
        "{what}: {a:e} vs {b:e}"
    );
}

#[test]
fn three_laws_one_row_each_matching_their_own_summaries() {
    let dir = scratch("three");
    let runs = [
        run_law(&dir, "lt", None),
        run_law(
            &dir,
            "pd",
            Some(r#"{type="pd-gravity", k_p=100.0, k_d=20.0}"#),
        ),
        run_law(
            &dir,
            "ct",
            Some(r#"{type="computed-torque", k_p=100.0, k_d=20.0}"#),
        ),
    ];
    let labels = ["lambda", "pd", "ct"];
    let out = dir.join("cmp");
    let mut args: Vec<String> = vec!["compare".into()];
    args.extend(runs.iter().map(|r| s(r)));
    args.extend([
        "--labels".into(),
        labels.join(","),
        "--out".into(),
        s(&out),
        "--no-plots".into(),
    ]);
    let printed = frenet_printed(&args).unwrap();
    let json = read_json(&out.join("compare.json"));
    let inputs = json["inputs"].as_array().unwrap();
    assert_eq!(inputs.len(), 3);
    // The two-input fields stay: a and b are the first two inputs.
    assert_eq!(json["a"]["label"], "lambda");
    assert_eq!(json["b"]["label"], "pd");
    for (k, (run_dir, label)) in runs.iter().zip(labels).enumerate() {
        let own = read_json(&run_dir.join("summary.json"));
        let m = &own["metrics"];
        let row = &inputs[k]["summary"];
        assert_eq!(inputs[k]["label"], label);
        let peak = m["e_d_norm"]["peak"].as_f64().unwrap();
        close(row["peak_e_d_norm"].as_f64().unwrap(), peak, "peak");
        close(
            row["peak_time"].as_f64().unwrap(),
            m["e_d_norm"]["peak_time"].as_f64().unwrap(),
            "peak time",
        );
        let after = m["e_d_norm"]["after"]
            .as_array()
            .unwrap()
            .iter()
            .find(|w| w["from"] == 1.0)
            .unwrap();
        let mine = &row["e_d_norm_after_1s"];
        close(
            mine["max_abs"].as_f64().unwrap(),
            after["max"].as_f64().unwrap(),
            "max after 1 s",
        );
        close(
            mine["rms"].as_f64().unwrap(),
            after["rms"].as_f64().unwrap(),
            "RMS after 1 s",
        );
        for (i, r) in m["torque"].as_array().unwrap().iter().enumerate() {
            let want = r["min"]
                .as_f64()
                .unwrap()
                .abs()
                .max(r["max"].as_f64().unwrap().abs());
            close(row["u_max_abs"][i].as_f64().unwrap(), want, "max |u_i|");
        }
        close(
            row["u_squared_integral"].as_f64().unwrap(),
            m["u_squared_integral"].as_f64().unwrap(),
            "∫‖u‖² dt",
        );
        assert_eq!(row["termination"], own["termination"]["kind"]);
        // Only λ-tracking claims bands on ė_q.
        let bands = m["bands"].as_array().unwrap();
        let claimed: Vec<&serde_json::Value> = bands
            .iter()
            .filter(|b| b["column"].as_str().unwrap().starts_with("e_q_dot"))
            .collect();
        assert_eq!(claimed.is_empty(), k > 0, "{label}");
        if claimed.is_empty() {
            assert!(row["e_q_dot_bands"].is_null());
        } else {
            for (i, b) in claimed.iter().enumerate() {
                assert_eq!(row["e_q_dot_bands"][i]["last_exceeded"], b["last_exceeded"]);
                assert_eq!(row["e_q_dot_bands"][i]["bound"], b["bound"]);
            }
        }
        // The printed row: its label, the peak in mm, the termination; "—" for no band.
        let line = printed
            .lines()
            .find(|l| l.starts_with(&format!("{} {label} ", ["A", "B", "C"][k])))
            .unwrap_or_else(|| panic!("no row for {label} in\n{printed}"));
        assert!(line.contains(&format!("{:.4}", peak * 1e3)), "{line}");
        assert!(
            line.contains(&format!("{:.4}", after["max"].as_f64().unwrap() * 1e3)),
            "{line}"
        );
        assert!(
            line.ends_with(own["termination"]["kind"].as_str().unwrap()),
            "{line}"
        );
        assert_eq!(line.contains('—'), k > 0, "{line}");
    }
    // Differences against the first input, from the CSVs directly (same 1 ms grid).
    let signals = json["signals"].as_array().unwrap();
    for name in ["e_d_norm", "e_q_dot2", "u1"] {
        let sig = signals.iter().find(|x| x["name"] == name).unwrap();
        let first = csv_column(&runs[0], name);
        for k in 1..3 {
            let x = csv_column(&runs[k], name);
            let d: Vec<f64> = x.iter().zip(&first).map(|(p, q)| p - q).collect();
            let max = d.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let rms = (d.iter().map(|v| v * v).sum::<f64>() / d.len() as f64).sqrt();
            assert!(max > 0.0, "{name}: the laws differ");
            close(
                sig["vs_first"][k][0]["max_abs"].as_f64().unwrap(),
                max,
                name,
            );
            close(sig["vs_first"][k][0]["rms"].as_f64().unwrap(), rms, name);
        }
        assert!(sig["vs_first"][0].is_null());
        // The two-input field diff (A − B) is the second input's difference.
        assert_eq!(sig["diff"], sig["vs_first"][1]);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_label_count_other_than_the_input_count_is_refused() {
    let dir = scratch("labels");
    let a = run_law(&dir, "a", None);
    let b = run_law(
        &dir,
        "b",
        Some(r#"{type="pd-gravity", k_p=100.0, k_d=20.0}"#),
    );
    let out = dir.join("never");
    let msg = format!(
        "{:#}",
        frenet(&[
            "compare".into(),
            s(&a),
            s(&b),
            s(&a),
            "--labels".into(),
            "x,y".into(),
            "--out".into(),
            s(&out),
        ])
        .unwrap_err()
    );
    assert!(
        msg.contains("--labels: expected 3 labels, one per input, found 2"),
        "{msg}"
    );
    assert!(!out.exists(), "nothing is written when refused");
    // Without λ-tracking there is no K nor ‖E‖: the gain figure is left out, not drawn empty.
    let out = dir.join("cmp");
    frenet(&["compare".into(), s(&b), s(&b), "--out".into(), s(&out)]).unwrap();
    assert!(out.join("e_d.svg").is_file());
    assert!(!out.join("e_d.png").exists(), "SVG only by default");
    assert!(!out.join("gain.svg").exists());
    let json = read_json(&out.join("compare.json"));
    // Equal labels are told apart.
    assert_ne!(json["a"]["label"], json["b"]["label"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_logs_row_is_computed_from_its_samples_and_matches_the_run_it_came_from() {
    let dir = scratch("log-row");
    let q_dot = "q_dot1,q_dot2,q_dot3,q_dot4,q_dot5,q_dot6,q_dot7";
    let (run_dir, log) = run_and_log(&dir, 1, &format!("{q_dot},u1,u2,u3,u4,u5,u6,u7"));
    // The same log without torques.
    let (_, bare) = run_and_log(&dir.join("bare"), 1, q_dot);
    let out = dir.join("cmp");
    let printed = frenet_printed(&[
        "compare".into(),
        s(&run_dir),
        s(&log),
        s(&bare),
        "--scenario".into(),
        s(&paper()),
        "--labels".into(),
        "run,log,bare".into(),
        "--out".into(),
        s(&out),
    ])
    .unwrap();
    let json = read_json(&out.join("compare.json"));
    let own = read_json(&run_dir.join("summary.json"));
    let m = &own["metrics"];
    let row = &json["inputs"][1]["summary"];
    assert_eq!(row["termination"], "log");
    // The band exits of the log's recomputed ė_q are the run's own.
    for b in m["bands"].as_array().unwrap() {
        let column = b["column"].as_str().unwrap();
        if let Some(i) = column.strip_prefix("e_q_dot") {
            let i: usize = i.parse().unwrap();
            assert_eq!(
                row["e_q_dot_bands"][i - 1]["last_exceeded"],
                b["last_exceeded"],
                "{column}"
            );
        }
    }
    // Trapezoidal rule on the 1 ms samples against the run's left rectangles on its steps:
    // they differ by about (‖u(0)‖² + ‖u(T)‖²)·dt/2.
    let run_int = m["u_squared_integral"].as_f64().unwrap();
    let log_int = row["u_squared_integral"].as_f64().unwrap();
    assert!(
        (log_int - run_int).abs() < 1e-3 * run_int,
        "{log_int} vs {run_int}"
    );
    // Without torques: no max |u| and no ∫‖u‖², shown as —; the u figures still drawn.
    let bare_row = &json["inputs"][2]["summary"];
    assert!(bare_row["u_max_abs"].is_null() && bare_row["u_squared_integral"].is_null());
    let line = printed.lines().find(|l| l.starts_with("C bare ")).unwrap();
    // Cells are separated by at least two spaces; a joint list holds single spaces.
    let cells: Vec<&str> = line
        .split("  ")
        .map(str::trim)
        .filter(|c| !c.is_empty())
        .collect();
    assert_eq!(cells.len(), 9, "{cells:?}");
    assert_eq!(&cells[6..], ["—", "—", "log"], "{line}");
    assert!(out.join("u_large.svg").is_file());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Times that are finite and increasing but sampled below 1 ns, or so unevenly that the common
/// grid would be far larger than the inputs, are refused (they overflowed the sample count in a
/// debug build and asked for petabytes in a release build: found while writing the fuzz target).
#[test]
fn time_grids_below_a_nanosecond_or_too_large_are_refused() {
    let dir = scratch("grid");
    let q = "0,1.5,0,1.9,0,-1.9,-1.5";
    let out = dir.join("never");
    for (name, times, needle) in [
        (
            "tiny",
            vec!["0", "1e-300"],
            "median sample period is 1e-300 s",
        ),
        (
            "long",
            vec!["0", "1e-9", "2e-9", "3e-9", "1e6"],
            "more than the 5e6 a run may record",
        ),
        (
            "gappy",
            vec!["0", "0.001", "0.002", "0.003", "0.004", "10"],
            "more than 100 times the 6 rows",
        ),
    ] {
        let log = dir.join(format!("{name}.csv"));
        let rows: String = times.iter().map(|t| format!("{t},{q}\n")).collect();
        std::fs::write(&log, format!("t,q1,q2,q3,q4,q5,q6,q7\n{rows}")).unwrap();
        let args: Vec<String> = vec![
            "compare".into(),
            s(&log),
            s(&log),
            "--scenario".into(),
            s(&paper()),
            "--out".into(),
            s(&out),
            "--no-plots".into(),
        ];
        let msg = format!("{:#}", frenet(&args).unwrap_err());
        assert!(
            msg.contains(needle) && msg.contains(&format!("{name}.csv")),
            "{msg}"
        );
        assert!(!out.exists(), "a refused compare wrote {}", out.display());
    }
}

#[test]
fn a_log_of_only_t_and_q_leaves_the_runs_torques_and_k_drawn_and_says_what_it_lacks() {
    let dir = scratch("tq-only");
    let (run_dir, log) = run_and_log(&dir, 1, "");
    let out = dir.join("cmp");
    let code = frenet(&[
        "compare".into(),
        s(&run_dir),
        s(&log),
        "--scenario".into(),
        s(&paper()),
        "--out".into(),
        s(&out),
        "--labels".into(),
        "sim,robot".into(),
    ])
    .unwrap();
    assert_eq!(code, 0);
    // The run's torques and K are drawn (its legend entry present); the log's absence is named
    // in every panel title; no panel is left without a series (each has the run's legend entry).
    for (stem, panels) in [("u_large", 4), ("u_small", 3), ("gain", 2)] {
        let svg = std::fs::read_to_string(out.join(format!("{stem}.svg"))).unwrap();
        assert_eq!(
            svg.matches("(not in: robot)").count(),
            panels,
            "{stem}: every panel says the log lacks it"
        );
        // The SVG writes each text on a line of its own.
        let legend = |label: &str| {
            let tail = format!("({label})");
            svg.lines()
                .filter(|l| l.trim() == label || l.trim().ends_with(&tail))
                .count()
        };
        assert!(
            legend("sim") >= panels,
            "{stem}: the run's series is in every panel's legend"
        );
        assert_eq!(legend("robot"), 0, "{stem}: the log is not in the legend");
    }
    // ė_q and e_d are recomputed from the log's q: both inputs drawn, nothing said missing.
    let svg = std::fs::read_to_string(out.join("e_q_dot_large.svg")).unwrap();
    assert!(!svg.contains("not in:"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// An input that ended before 1 s has no statistics after 1 s: the table says "—" and the
/// JSON null (not a max of 0 and an RMS of NaN), and the common grid that ends before 1 s gets
/// no "t ≥ 1 s" difference table.
#[test]
fn an_input_that_ended_early_has_no_statistics_after_it_ended() {
    let dir = scratch("ended-early");
    for (name, duration) in [("long", "1.5"), ("short", "0.6")] {
        assert_eq!(
            frenet(&[
                "run".into(),
                s(&paper()),
                "--duration".into(),
                duration.into(),
                "--no-plots".into(),
                "-q".into(),
                "--out".into(),
                s(&dir.join(name)),
            ])
            .unwrap(),
            0
        );
    }
    let cmp = dir.join("cmp");
    let printed = frenet_printed(&[
        "compare".into(),
        s(&dir.join("long")),
        s(&dir.join("short")),
        "--overlap-only".into(),
        "--no-plots".into(),
        "--out".into(),
        s(&cmp),
    ])
    .unwrap();
    let short_row = printed
        .lines()
        .find(|l| l.starts_with("B ") && !l.starts_with("B = "))
        .expect("a table row for B");
    assert!(short_row.contains('—'), "{short_row}");
    assert!(!short_row.contains("NaN"), "{short_row}");
    assert!(printed.contains("t ≥ 1 s: no common sample"), "{printed}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(cmp.join("compare.json")).unwrap()).unwrap();
    let after = &json["inputs"][1]["summary"]["e_d_norm_after_1s"];
    assert!(
        after["max_abs"].is_null() && after["rms"].is_null(),
        "{after}"
    );
    assert_eq!(after["samples"], 0);
    let long_after = &json["inputs"][0]["summary"]["e_d_norm_after_1s"];
    assert!(long_after["max_abs"].as_f64().unwrap() > 0.0);
    std::fs::remove_dir_all(&dir).unwrap();
}
