//! `frenet live` end to end (short runs, real time): against the `sim` backend its log, replayed
//! at its logged tick times through the sampled simulator's closed loop (`frenet compare`'s
//! recompute_log), gives the logged path error to 1e-5 m; against `frenet arm-sim --udp` in
//! another process it completes. The torque-rate guard is raised: after a stall of this shared
//! machine the law's first torque may change faster than 10⁴ N·m/s (docs/realtime.md).

use clap::Parser;
use frenet_cli::Cli;
use frenet_cli::table::Table;

fn frenet(args: &[&str]) -> (anyhow::Result<u8>, String) {
    let cli = Cli::try_parse_from(std::iter::once("frenet").chain(args.iter().copied())).unwrap();
    let mut out = Vec::new();
    let r = frenet_cli::run(cli, &mut out);
    (r, String::from_utf8(out).unwrap())
}

fn scenario_file() -> String {
    format!(
        "{}/../../scenarios/paper-experiment-like.toml",
        env!("CARGO_MANIFEST_DIR")
    )
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("frenet-live-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn a_live_log_replayed_at_its_tick_times_gives_its_path_error() {
    let dir = tmp("replay");
    let out = dir.join("live");
    let sc = scenario_file();
    let (r, text) = frenet(&[
        "live",
        &sc,
        "--robot",
        "sim",
        "--duration",
        "1",
        "--realtime",
        "off",
        "--torque-rate",
        "1e6",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(matches!(r, Ok(0 | 3)), "{r:?} {text}");
    let log = Table::read_csv(&out.join("log.csv")).unwrap();
    let stopping = log.col("stopping");
    let law: Vec<usize> = (0..log.rows()).filter(|&i| stopping[i] == 0.0).collect();
    // Normally 1000; a stall of this shared machine may trip a timing guard earlier.
    assert!(law.len() > 200, "{} law ticks", law.len());
    // The log's t, q, q̇ only: s comes from the profile at the logged tick times.
    let mut replay = Table::default();
    for name in log.names.iter().filter(|n| *n == "t" || n.starts_with('q')) {
        let c = log.col(name);
        replay.push(name.clone(), law.iter().map(|&i| c[i]).collect());
    }
    let scenario = frenet_sim::Scenario::from_file(std::path::Path::new(&sc)).unwrap();
    let rec = frenet_cli::cmd::compare::recompute_log(&replay, "log.csv", &scenario).unwrap();
    let e = rec.table.col("e_d_norm");
    let (e1, e2, e3) = (log.col("e_d1"), log.col("e_d2"), log.col("e_d3"));
    let mut worst = 0.0_f64;
    for (k, &i) in law.iter().enumerate() {
        let logged = (e1[i] * e1[i] + e2[i] * e2[i] + e3[i] * e3[i]).sqrt();
        worst = worst.max((e[k] - logged).abs());
    }
    assert!(worst < 1e-5, "replayed ‖e_d‖ differs by {worst} m");
    // A real path error, not zeros on both sides.
    assert!(e.iter().cloned().fold(0.0, f64::max) > 1e-3);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("live.json")).unwrap()).unwrap();
    let timing = [
        "completed",
        "missed-deadlines",
        "sequence-gap",
        "stale-state",
    ];
    assert!(
        timing.contains(&json["stop"]["reason"].as_str().unwrap()),
        "{json}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn live_against_arm_sim_over_udp_in_another_process() {
    let dir = tmp("udp");
    let out = dir.join("live");
    let sc = scenario_file();
    let port = std::net::UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let addr = format!("127.0.0.1:{port}");
    let mut arm = std::process::Command::new(env!("CARGO_BIN_EXE_frenet"))
        .args(["arm-sim", "--udp", &addr, "--scenario", &sc, "--idle", "2"])
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(500));
    let url = format!("udp://{addr}");
    let (r, text) = frenet(&[
        "live",
        &sc,
        "--robot",
        &url,
        "--duration",
        "0.5",
        "--realtime",
        "off",
        "--torque-rate",
        "1e6",
        "--out",
        out.to_str().unwrap(),
    ]);
    let status = arm.wait().unwrap();
    assert!(status.success());
    assert!(matches!(r, Ok(0 | 3)), "{r:?} {text}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("live.json")).unwrap()).unwrap();
    let timing = [
        "completed",
        "missed-deadlines",
        "sequence-gap",
        "stale-state",
    ];
    assert!(
        timing.contains(&json["stop"]["reason"].as_str().unwrap()),
        "{json}"
    );
    assert!(json["ticks"].as_u64().unwrap() >= 100);
    let mut arm_out = String::new();
    std::io::Read::read_to_string(&mut arm.stdout.take().unwrap(), &mut arm_out).unwrap();
    assert!(arm_out.contains("ended in its hold"), "{arm_out}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn refusals() {
    let sc = scenario_file();
    let (r, _) = frenet(&["live", &sc, "--robot", "udp://10.0.0.1:9000"]);
    assert!(format!("{:#}", r.unwrap_err()).contains("loopback"));
    let (r, _) = frenet(&["live", &sc, "--robot", "serial"]);
    assert!(format!("{:#}", r.unwrap_err()).contains("expected sim or udp://"));
    let (r, _) = frenet(&["live", &sc, "--robot", "udp://127.0.0.1:9", "--drop", "0.1"]);
    assert!(format!("{:#}", r.unwrap_err()).contains("sim backend"));
    let (r, _) = frenet(&["live", &sc, "--robot", "sim", "--stall-for", "-1"]);
    assert!(format!("{:#}", r.unwrap_err()).contains("--stall-for: expected a number in [0, 60]"));
    let (r, _) = frenet(&["arm-sim", "--udp", "127.0.0.1:9", "--drop", "1.5"]);
    assert!(
        format!("{:#}", r.unwrap_err()).contains("--drop: expected a number in [0, 1], found 1.5")
    );
    let (r, _) = frenet(&["arm-sim", "--udp", "0.0.0.0:9000"]);
    assert!(format!("{:#}", r.unwrap_err()).contains("loopback"));
}

/// A fault across the process boundary: `frenet arm-sim --stall-at 0.2 --stall-for 0.5` sends
/// no state for 0.5 s from 0.2 s after the hello; `frenet live --set guards.stale_periods=30`
/// trips `stale-state` 30 ticks into the stall, its log has one row per tick up to the trip (and its two closing lines), every command logged is within
/// the torque and rate limits of its live.json, and the arm ends in its hold.
#[test]
fn an_arm_sim_stall_trips_stale_state_over_udp() {
    let dir = tmp("stall");
    let out = dir.join("live");
    let sc = scenario_file();
    let port = std::net::UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let addr = format!("127.0.0.1:{port}");
    let mut arm = std::process::Command::new(env!("CARGO_BIN_EXE_frenet"))
        .args(["arm-sim", "--udp", &addr, "--scenario", &sc, "--idle", "1"])
        .args(["--stall-at", "0.2", "--stall-for", "0.5"])
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(500));
    let url = format!("udp://{addr}");
    let (r, text) = frenet(&[
        "live",
        &sc,
        "--robot",
        &url,
        "--duration",
        "1",
        "--realtime",
        "off",
        "--torque-rate",
        "1e6",
        "--set",
        "guards.stale_periods=30",
        "--out",
        out.to_str().unwrap(),
    ]);
    let status = arm.wait().unwrap();
    assert!(status.success());
    assert!(matches!(r, Ok(3)), "{r:?} {text}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("live.json")).unwrap()).unwrap();
    assert_eq!(json["stop"]["reason"], "stale-state", "{json}");
    // The scenario's [guards] limit, set with --set, is the one the loop enforced.
    assert_eq!(json["guards"]["stale_periods"], 30, "{json}");
    assert_eq!(json["stop"]["value"], 30.0, "{json}");
    // The stall starts 0.2 s after the hello (sent just before the loop's t = 0); 30 ticks on.
    let t_trip = json["stop"]["t"].as_f64().unwrap();
    assert!((0.15..0.45).contains(&t_trip), "tripped at {t_trip} s");
    let trip_tick = json["stop"]["tick"].as_u64().unwrap() as usize;
    // Without a usable state the trip's tick sends nothing (a comment line in the log) and the
    // arm goes to its hold at once: one row per law tick before it, then nothing.
    assert_eq!(json["stop"]["stop_ticks"], 1, "{json}");
    assert_eq!(json["ticks"].as_u64().unwrap() as usize, trip_tick + 1);
    let log = Table::read_csv(&out.join("log.csv")).unwrap();
    assert_eq!(log.rows(), trip_tick, "one row per tick up to the trip");
    let text = std::fs::read_to_string(out.join("log.csv")).unwrap();
    let last: Vec<&str> = text.lines().rev().take(3).collect();
    assert_eq!(last[0], "# log rows dropped: 0");
    assert!(last[1].starts_with("# stop: stale-state"), "{}", last[1]);
    assert!(last[2].starts_with("# non-finite row: "), "{}", last[2]);
    let (t, stopping) = (log.col("t"), log.col("stopping"));
    for k in 0..log.rows() {
        assert_eq!(stopping[k] != 0.0, k >= trip_tick, "row {k}: stopping flag");
        assert!(k == 0 || t[k] > t[k - 1], "row {k}: t {}", t[k]);
    }
    let lim = |name: &str| -> Vec<f64> {
        json["guards"][name]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap_or(f64::INFINITY))
            .collect()
    };
    let (torque, rate) = (lim("torque_limit"), lim("torque_rate"));
    for (i, (l, r)) in torque.iter().zip(&rate).enumerate() {
        let u = log.col(&format!("u{}", i + 1));
        for k in 0..log.rows() {
            assert!(
                u[k].is_finite() && u[k].abs() <= l * (1.0 + 1e-12),
                "row {k} u{}",
                i + 1
            );
            // The guard's Δt is measured between sends; the logged t's differ from it by the
            // read and the law's time, well under a millisecond.
            assert!(k == 0 || (u[k] - u[k - 1]).abs() <= r * (t[k] - t[k - 1] + 1e-3));
        }
    }
    let mut arm_out = String::new();
    std::io::Read::read_to_string(&mut arm.stdout.take().unwrap(), &mut arm_out).unwrap();
    assert!(arm_out.contains("ended in its hold"), "{arm_out}");
    std::fs::remove_dir_all(&dir).unwrap();
}
