//! `frenet path info` and `frenet path sample`, run in-process on the example path files.

use std::path::PathBuf;

use clap::Parser;

fn example(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/paths")
        .join(name)
}

fn run(args: &[&str]) -> anyhow::Result<(u8, String)> {
    let cli =
        frenet_cli::Cli::try_parse_from(std::iter::once("frenet").chain(args.iter().copied()))?;
    let frenet_cli::Command::Path(cmd) = cli.command else {
        panic!("not a path command");
    };
    let mut out = Vec::new();
    let code = frenet_cli::cmd::path::run(cmd, &mut out)?;
    Ok((code, String::from_utf8(out)?))
}

const KAPPA: f64 = 0.5 / 0.2525;
const TAU: f64 = 0.05 / 0.2525;

#[test]
fn info_prints_ranges_and_verdict() {
    let f = example("helix.toml");
    let (code, text) = run(&["path", "info", f.to_str().unwrap()]).unwrap();
    assert_eq!(code, 0);
    assert!(text.contains("type:       helix"), "{text}");
    assert!(text.contains("length:     endless"), "{text}");
    assert!(
        text.contains("kappa min:  1.9801980198 1/m at s = "),
        "{text}"
    );
    assert!(text.contains("tau max:    0.1980198020 1/m"), "{text}");
    assert!(text.contains("verdict:    ok"), "{text}");
}

#[test]
fn info_json_is_one_object() {
    for (name, periodic) in [
        ("helix.toml", true),
        ("formula-helix.toml", false),
        ("spline-helix.toml", false),
    ] {
        let f = example(name);
        let (code, text) = run(&["path", "info", f.to_str().unwrap(), "--json"]).unwrap();
        assert_eq!(code, 0);
        let v: serde_json::Value = serde_json::from_str(text.trim()).unwrap();
        assert_eq!(v["periodic"], periodic, "{name}");
        let k = v["kappa_min"]["value"].as_f64().unwrap();
        let t = v["tau_max"]["value"].as_f64().unwrap();
        if name.starts_with("spline") {
            // The natural end conditions (r‴ = r⁗ = 0) bend κ and τ near the two ends, which is
            // where the extremes are; κ stays within 1 %.
            assert!((k / KAPPA - 1.0).abs() < 1e-2, "{name}: κ {k}");
            assert!(t > TAU, "{name}: τ {t}");
        } else {
            assert!(
                (k - KAPPA).abs() < 1e-9 && (t - TAU).abs() < 1e-9,
                "{name}: κ {k}, τ {t}"
            );
        }
        assert!(v["verdict"].as_str().unwrap().starts_with("ok"));
        if !periodic {
            // Two turns of the helix, 4πc; the spline's points are 316 steps of 0.02 m along it.
            let len = v["length"].as_f64().unwrap();
            let want = if name.starts_with("spline") {
                316.0 * 0.02
            } else {
                4.0 * std::f64::consts::PI * 0.2525f64.sqrt()
            };
            assert!((len - want).abs() < 1e-6, "{name}: {len}");
        }
    }
}

/// Parses CSV rows into numbers after checking the header.
fn rows(csv: &str) -> Vec<Vec<f64>> {
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "s,r_x,r_y,r_z,T_x,T_y,T_z,N_x,N_y,N_z,B_x,B_y,B_z,kappa,tau"
    );
    lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect()
}

#[test]
fn sample_writes_the_helix_frame() {
    let f = example("formula-helix.toml");
    let (code, csv) = run(&["path", "sample", f.to_str().unwrap(), "--ds", "0.01"]).unwrap();
    assert_eq!(code, 0);
    let rows = rows(&csv);
    let len = 4.0 * std::f64::consts::PI * 0.2525f64.sqrt();
    assert_eq!(
        rows.len(),
        (len / 0.01).floor() as usize + 2,
        "every 0.01 m plus the end"
    );
    let c = 0.2525f64.sqrt();
    for r in &rows {
        assert_eq!(r.len(), 15);
        let phi = r[0] / c;
        // eq. (19) and its frame, written out here.
        let want = [
            0.5 * phi.cos(),
            0.5 * phi.sin(),
            0.05 * phi,
            -0.5 * phi.sin() / c,
            0.5 * phi.cos() / c,
            0.05 / c,
            -phi.cos(),
            -phi.sin(),
            0.0,
            0.05 * phi.sin() / c,
            -0.05 * phi.cos() / c,
            0.5 / c,
            KAPPA,
            TAU,
        ];
        for k in 0..14 {
            assert!(
                (r[k + 1] - want[k]).abs() < 1e-9,
                "column {k} at s = {}",
                r[0]
            );
        }
    }
    assert!((rows.last().unwrap()[0] - len).abs() < 1e-9);
}

#[test]
fn sample_to_file_is_atomic_and_matches_stdout() {
    let f = example("helix.toml");
    let dir = std::env::temp_dir().join(format!("frenet-path-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let target = dir.join("helix.csv");
    let args = [
        "path",
        "sample",
        f.to_str().unwrap(),
        "--ds",
        "0.05",
        "--s-end",
        "7.5",
    ];
    let (_, stdout) = run(&args).unwrap();
    let mut with_out = args.to_vec();
    with_out.extend(["--out", target.to_str().unwrap()]);
    let (code, printed) = run(&with_out).unwrap();
    assert_eq!(code, 0);
    assert!(printed.is_empty());
    let written = std::fs::read_to_string(&target).unwrap();
    assert_eq!(written, stdout);
    assert_eq!(rows(&written).len(), 151);
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(leftovers.len(), 1, "{leftovers:?}");
    // An existing file is kept unless --force, a directory always.
    let e = run(&with_out).unwrap_err().to_string();
    assert!(e.contains("already exists") && e.contains("--force"), "{e}");
    std::fs::write(&target, "mine").unwrap();
    assert!(run(&with_out).is_err());
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "mine");
    let mut forced = with_out.clone();
    forced.push("--force");
    run(&forced).unwrap();
    assert_eq!(std::fs::read_to_string(&target).unwrap(), stdout);
    let d = dir.display().to_string();
    let mut into_dir = args.to_vec();
    into_dir.extend(["--out", &d, "--force"]);
    let e = run(&into_dir).unwrap_err().to_string();
    assert!(e.contains("is a directory"), "{e}");
    // Endless curves default to 10 m.
    let (_, csv) = run(&["path", "sample", f.to_str().unwrap(), "--ds", "0.5"]).unwrap();
    assert_eq!(rows(&csv).last().unwrap()[0], 10.0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_input_is_an_error_naming_what_is_wrong() {
    let f = example("formula-helix.toml");
    let e = run(&["path", "sample", f.to_str().unwrap(), "--ds", "0"])
        .unwrap_err()
        .to_string();
    assert!(e.contains("--ds"), "{e}");
    let e = run(&["path", "sample", f.to_str().unwrap(), "--s-end", "100"])
        .unwrap_err()
        .to_string();
    assert!(e.contains("--s-end"), "{e}");
    let dir = std::env::temp_dir().join(format!("frenet-path-cli-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "[path]\ntype = \"helix\"\na = 0.5\nb = 0\n").unwrap();
    let e = run(&["path", "info", bad.to_str().unwrap()])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("bad.toml: path.b: expected a positive number"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
