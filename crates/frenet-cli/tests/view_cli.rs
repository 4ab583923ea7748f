//! `frenet view` and `frenet run --view` in-process: the page is written where docs/view.md
//! says, holds the run's frames, and bad input is refused with the file or the flag named.

use std::path::PathBuf;

use clap::Parser;
use frenet_cli::{Cli, run};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("frenet-view-cli-{}-{name}", std::process::id()));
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

/// The JSON block of a page.
fn page_data(file: &std::path::Path) -> serde_json::Value {
    let html = std::fs::read_to_string(file).unwrap();
    let tag = r#"<script type="application/json" id="frenet-data">"#;
    let body = &html[html.find(tag).unwrap() + tag.len()..];
    serde_json::from_str(&body[..body.find("</script>").unwrap()]).unwrap()
}

#[test]
fn run_view_and_view_write_the_page() {
    let dir = scratch("pages");
    let a = dir.join("a");
    let a_s = a.display().to_string();
    let (r, _) = frenet(&[
        "run",
        "-q",
        "--no-plots",
        "--view",
        "--duration",
        "0.5",
        "--out",
        &a_s,
    ]);
    assert_eq!(r.unwrap(), 0);
    let d = page_data(&a.join("view.html"));
    let run0 = &d["runs"][0];
    assert_eq!(run0["label"], "paper-helix");
    assert_eq!(run0["t"].as_array().unwrap().len(), 26);
    // The path was built again from summary.json: T, N, B per frame and the curve.
    assert_eq!(run0["sf"].as_array().unwrap().len(), 26 * 9);
    assert!(run0["curve"].is_array());
    assert_eq!(run0["model"]["bodies"].as_array().unwrap().len(), 7);

    // `frenet view DIR` refuses the existing page, replaces it with --force.
    let e = frenet(&["view", &a_s]).0.unwrap_err().to_string();
    assert!(e.contains("view.html") && e.contains("--force"), "{e}");
    let (r, stdout) = frenet(&["view", &a_s, "--force", "--frame-step", "0.1"]);
    assert_eq!(r.unwrap(), 0);
    assert!(stdout.contains("view.html"), "{stdout}");
    assert_eq!(
        page_data(&a.join("view.html"))["runs"][0]["t"]
            .as_array()
            .unwrap()
            .len(),
        6
    );

    // Two runs overlaid, labelled.
    let b = dir.join("b");
    let b_s = b.display().to_string();
    let (r, _) = frenet(&[
        "run",
        "-q",
        "--no-plots",
        "--duration",
        "0.3",
        "--out",
        &b_s,
    ]);
    assert_eq!(r.unwrap(), 0);
    let two = dir.join("two.html");
    let two_s = two.display().to_string();
    let (r, _) = frenet(&[
        "view",
        &a_s,
        &b_s,
        "--labels",
        "long,short",
        "--out",
        &two_s,
    ]);
    assert_eq!(r.unwrap(), 0);
    let d = page_data(&two);
    assert_eq!(d["runs"][1]["label"], "short");
    assert_ne!(d["runs"][0]["color"], d["runs"][1]["color"]);

    // A robot log (t and q only) beside the run: p recomputed from q with the scenario's model
    // is the run's recorded p.
    let csv = std::fs::read_to_string(b.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let keep: Vec<usize> = (0..8)
        .map(|i| {
            head.iter()
                .position(|h| {
                    *h == if i == 0 {
                        "t".to_string()
                    } else {
                        format!("q{i}")
                    }
                })
                .unwrap()
        })
        .collect();
    let mut log = String::from("t,q1,q2,q3,q4,q5,q6,q7\n");
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        log += &(keep.iter().map(|&j| f[j]).collect::<Vec<_>>().join(",") + "\n");
    }
    let log_file = dir.join("robot.csv");
    std::fs::write(&log_file, log).unwrap();
    let log_s = log_file.display().to_string();
    let e = frenet(&["view", &log_s]).0.unwrap_err().to_string();
    assert!(e.contains("--scenario"), "{e}");
    let paper = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/paper-helix.toml"
    );
    let mixed = dir.join("mixed.html");
    let mixed_s = mixed.display().to_string();
    let (r, _) = frenet(&["view", &b_s, &log_s, "--scenario", paper, "--out", &mixed_s]);
    assert_eq!(r.unwrap(), 0);
    let d = page_data(&mixed);
    assert_eq!(d["runs"][1]["label"], "robot");
    assert_eq!(d["runs"][0]["rows"], d["runs"][1]["rows"]);
    let (p0, p1) = (
        d["runs"][0]["p"].as_array().unwrap(),
        d["runs"][1]["p"].as_array().unwrap(),
    );
    assert_eq!(p0.len(), p1.len());
    for (a, b) in p0.iter().zip(p1) {
        assert!((a.as_f64().unwrap() - b.as_f64().unwrap()).abs() <= 2e-8);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_input_is_refused() {
    let dir = scratch("bad");
    let d = dir.display().to_string();
    let e = frenet(&["view", &d]).0.unwrap_err().to_string();
    assert!(e.contains("not a run directory"), "{e}");
    let e = frenet(&["view", &d, "--frame-step", "0"])
        .0
        .unwrap_err()
        .to_string();
    assert!(e.contains("--frame-step"), "{e}");
    let e = frenet(&["view", &d, &d, "--labels", "one"])
        .0
        .unwrap_err()
        .to_string();
    assert!(e.contains("--labels"), "{e}");
    // A summary.json naming no robot.
    std::fs::write(dir.join("timeseries.csv"), "t,q1\n0,0\n0.1,0\n").unwrap();
    std::fs::write(dir.join("summary.json"), r#"{"scenario": {}}"#).unwrap();
    let e = frenet(&["view", &d]).0.unwrap_err().to_string();
    assert!(
        e.contains("summary.json") && e.contains("scenario.robot"),
        "{e}"
    );
    // Columns that do not fit the model.
    std::fs::write(
        dir.join("summary.json"),
        r#"{"scenario": {"robot": "kinova-gen3"}}"#,
    )
    .unwrap();
    let e = format!("{:#}", frenet(&["view", &d]).0.unwrap_err());
    assert!(e.contains("'q2'"), "{e}");
    assert!(!dir.join("view.html").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
