//! `frenet live` end to end (short runs, real time): against the `sim` backend its log, replayed
//! at its logged tick times through the sampled simulator's closed loop (`frenet compare`'s
//! recompute_log), gives the logged path error to 1e-5 m; against `frenet arm-sim --udp` in
//! another process it completes, or stops on a stall of this shared machine that its log shows
//! (`check_stop_in_log`); faults injected by arm-sim trip `stale-state` and `sequence-gap`. The
//! torque-rate guard is raised: after a stall the law's first torque may change faster than
//! 10⁴ N·m/s (docs/realtime.md).

use clap::Parser;
use frenet_cli::Cli;
use frenet_cli::table::Table;

fn frenet(args: &[&str]) -> (anyhow::Result<u8>, String) {
    let cli = Cli::try_parse_from(std::iter::once("frenet").chain(args.iter().copied())).unwrap();
    let mut out = Vec::new();
    let r = frenet_cli::run(cli, &mut out);
    (r, String::from_utf8(out).unwrap())
}

/// The stops a run of a few seconds may meet on this shared machine besides `completed`: a
/// stall of the loop (`missed-deadlines`) or of arm-sim (`stale-state`; `sequence-gap` if its
/// packets were lost), each checked against its log by [`check_stop_in_log`].
const TIMING: [&str; 4] = [
    "completed",
    "missed-deadlines",
    "sequence-gap",
    "stale-state",
];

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

/// `frenet arm-sim --udp 127.0.0.1:PORT --scenario <the scenario> EXTRA…` in its own process,
/// on a free loopback port, given half a second to bind; its stdout piped. Returns the child
/// and `udp://127.0.0.1:PORT` for `frenet live --robot`.
fn spawn_arm_sim(extra: &[&str]) -> (std::process::Child, String) {
    // Bound and released: free now, and the OS does not hand it out again at once.
    let port = std::net::UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let addr = format!("127.0.0.1:{port}");
    let arm = std::process::Command::new(env!("CARGO_BIN_EXE_frenet"))
        .args(["arm-sim", "--udp", &addr, "--scenario", &scenario_file()])
        .args(extra)
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(500));
    (arm, format!("udp://{addr}"))
}

/// Waits for arm-sim to end and returns what it printed; it must have succeeded.
fn arm_sim_output(mut arm: std::process::Child) -> String {
    let status = arm.wait().unwrap();
    let mut out = String::new();
    std::io::Read::read_to_string(&mut arm.stdout.take().unwrap(), &mut out).unwrap();
    assert!(status.success(), "{out}");
    out
}

/// `frenet live` flags of the tests that are not about this shared machine's timing: 1 s, no
/// real-time scheduling, the torque-rate guard raised, and the missed-deadline guards relaxed
/// so that a stall of the loop does not end the run.
const ONE_SECOND_THROUGH_STALLS: &[&str] = &[
    "--duration",
    "1",
    "--realtime",
    "off",
    "--torque-rate",
    "1e6",
    "--set",
    "guards.missed_in_row=1000",
    "--set",
    "guards.missed_in_window=1000",
];

#[test]
fn a_live_log_replayed_at_its_tick_times_gives_its_path_error() {
    let dir = tmp("replay");
    let out = dir.join("live");
    let sc = scenario_file();
    // The replay holds for any tick times, a stall's long steps included: let the law run
    // through the stalls of this shared machine (the UDP test keeps the default guards).
    let out_arg = out.to_str().unwrap().to_string();
    let mut args = vec!["live", &sc, "--robot", "sim"];
    args.extend_from_slice(ONE_SECOND_THROUGH_STALLS);
    args.extend(["--out", &out_arg]);
    let (r, text) = frenet(&args);
    assert!(matches!(r, Ok(0 | 3)), "{r:?} {text}");
    let log = Table::read_csv(&out.join("log.csv")).unwrap();
    let stopping = log.col("stopping");
    let law: Vec<usize> = (0..log.rows()).filter(|&i| stopping[i] == 0.0).collect();
    // Normally 1000 (fewer by the deadlines a stall skipped); a stall of arm's thread longer
    // than 20 ms may trip stale-state earlier.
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
    // Completed, or a stop of the timing or the link that its log shows the cause of.
    let reason = check_stop_in_log(&out, &json);
    assert!(TIMING.contains(&reason.as_str()), "{json}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn live_against_arm_sim_over_udp_in_another_process() {
    let dir = tmp("udp");
    let out = dir.join("live");
    let sc = scenario_file();
    let (arm, url) = spawn_arm_sim(&["--idle", "2"]);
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
    let arm_out = arm_sim_output(arm);
    assert!(matches!(r, Ok(0 | 3)), "{r:?} {text}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("live.json")).unwrap()).unwrap();
    let reason = check_stop_in_log(&out, &json);
    assert!(TIMING.contains(&reason.as_str()), "{json}");
    assert!(json["ticks"].as_u64().unwrap() >= 100);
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

/// One second of `frenet live` over UDP against `frenet arm-sim --stall-at 0.2 --stall-for
/// STALL_FOR` (no state packets for that long from 0.2 s after the hello), with the `--set`
/// overrides `sets` and the loop's own missed-deadline guards relaxed (a stall of this shared
/// machine's loop is not what these tests test). The run must end in a guard stop (exit 3).
/// Returns the scratch dir, the live output dir, what arm-sim printed and live.json.
fn live_through_a_stall(
    name: &str,
    stall_for: &str,
    sets: &[&str],
) -> (
    std::path::PathBuf,
    std::path::PathBuf,
    String,
    serde_json::Value,
) {
    let dir = tmp(name);
    let out = dir.join("live");
    let sc = scenario_file();
    let (arm, url) = spawn_arm_sim(&["--idle", "1", "--stall-at", "0.2", "--stall-for", stall_for]);
    let mut args = vec!["live", &sc, "--robot", &url];
    args.extend_from_slice(ONE_SECOND_THROUGH_STALLS);
    for set in sets {
        args.extend(["--set", set]);
    }
    let out_arg = out.to_str().unwrap().to_string();
    args.extend(["--out", &out_arg]);
    let (r, text) = frenet(&args);
    let arm_out = arm_sim_output(arm);
    assert!(matches!(r, Ok(3)), "{r:?} {text}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("live.json")).unwrap()).unwrap();
    (dir, out, arm_out, json)
}

/// A fault across the process boundary: `frenet arm-sim --stall-at 0.2 --stall-for 0.5` sends
/// no state for 0.5 s from 0.2 s after the hello; `frenet live --set guards.stale_periods=30`
/// trips `stale-state` 30 ticks into the stall, its log has one row per tick up to the trip (and its two closing lines), every command logged is within
/// the torque and rate limits of its live.json, and the arm ends in its hold.
#[test]
fn an_arm_sim_stall_trips_stale_state_over_udp() {
    let (dir, out, arm_out, json) =
        live_through_a_stall("stall", "0.5", &["guards.stale_periods=30"]);
    assert_eq!(json["stop"]["reason"], "stale-state", "{json}");
    assert_eq!(check_stop_in_log(&out, &json), "stale-state");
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
    let text = std::fs::read_to_string(out.join("log.csv")).unwrap();
    let last: Vec<&str> = text.lines().rev().take(3).collect();
    assert_eq!(last[0], "# log rows dropped: 0");
    assert!(last[1].starts_with("# stop: stale-state"), "{}", last[1]);
    // The trip's tick sent nothing: its row is a comment line saying so.
    assert!(
        last[2].starts_with("# no command sent (stale-state; no usable state, the arm's hold): "),
        "{}",
        last[2]
    );
    check_rows_and_limits(&out, &json, trip_tick);
    assert!(arm_out.contains("ended in its hold"), "{arm_out}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The checks of every guard test over UDP on the log and live.json of the run: one row per
/// tick in order (t increasing; the rows written as comment lines included), the stopping flag
/// from `trip_tick` on, every command logged (the law's before the trip, the bounded stop's
/// after) finite and within the torque limit and the torque-rate limit of live.json. A row
/// without a command (u NaN) only before the first state arrived, or at a trip that found no
/// usable state (then the last row).
fn check_rows_and_limits(dir: &std::path::Path, json: &serde_json::Value, trip_tick: usize) {
    let (h, rows) = all_rows(&dir.join("log.csv"));
    let col = |name: &str| h.iter().position(|c| c == name).unwrap();
    let (ti, si, u1) = (col("t"), col("stopping"), col("u1"));
    assert_eq!(
        rows.len() as u64,
        json["ticks"].as_u64().unwrap(),
        "one row per tick"
    );
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r[si] != 0.0, k >= trip_tick, "row {k}: stopping flag");
        assert!(k == 0 || r[ti] > rows[k - 1][ti], "row {k}: t {}", r[ti]);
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
    let first = rows.iter().position(|r| r[u1].is_finite()).unwrap();
    let mut last: Option<&Vec<f64>> = None;
    for (k, r) in rows.iter().enumerate().skip(first) {
        if k == trip_tick && k + 1 == rows.len() && r[u1].is_nan() {
            continue;
        }
        for (i, (l, rt)) in torque.iter().zip(&rate).enumerate() {
            let u = r[u1 + i];
            assert!(
                u.is_finite() && u.abs() <= l * (1.0 + 1e-12),
                "row {k} u{}",
                i + 1
            );
            // The guard's Δt is measured between sends; the logged t's differ from it by the
            // read and the law's time, well under a millisecond.
            if let Some(p) = last {
                let du = (u - p[u1 + i]).abs();
                assert!(
                    du <= rt * (r[ti] - p[ti] + 1e-3),
                    "row {k} u{}: Δu {du}",
                    i + 1
                );
            }
        }
        last = Some(r);
    }
}

/// A sequence gap across the process boundary: `frenet arm-sim --stall-at 0.2 --stall-for 0.05`
/// loses the ~50 state packets it makes in 50 ms from 0.2 s after the hello (their seq still
/// counts); with `guards.stale_periods=200` the silence is not long enough for `stale-state`, so
/// the first packet after it trips `sequence-gap` (~49 lost against `max_seq_gap` 10). The state
/// is fresh: the bounded stop runs on it (u = ĝ − D q̇ within the limits) until the arm is still
/// or `guards.stop_timeout` 0.5 s, then the arm's hold; the log is complete up to the trip and
/// through the stop.
#[test]
fn lost_packets_trip_sequence_gap_over_udp() {
    let (dir, out, arm_out, json) = live_through_a_stall(
        "gap",
        "0.05",
        &["guards.stale_periods=200", "guards.stop_timeout=0.5"],
    );
    assert_eq!(json["stop"]["reason"], "sequence-gap", "{json}");
    assert_eq!(check_stop_in_log(&out, &json), "sequence-gap");
    assert_eq!(json["guards"]["max_seq_gap"], 10, "{json}");
    // The packets lost: those of the 50 ms stall (fewer if arm-sim itself was stalled in it,
    // as it then makes one packet per wake-up; more than 10 unless stalled for 40 ms of the 50).
    let lost = json["stop"]["value"].as_f64().unwrap();
    assert!(
        (10.0..=51.0).contains(&lost) && lost > 10.0,
        "{lost} packets lost"
    );
    assert_eq!(json["stop"]["limit"], 10.0, "{json}");
    // The first packet after the stall: 0.25 s after the hello, plus the link's and loop's delay.
    let t_trip = json["stop"]["t"].as_f64().unwrap();
    assert!((0.2..0.5).contains(&t_trip), "tripped at {t_trip} s");
    let trip_tick = json["stop"]["tick"].as_u64().unwrap() as usize;
    let ticks = json["ticks"].as_u64().unwrap() as usize;
    let stop_ticks = json["stop"]["stop_ticks"].as_u64().unwrap() as usize;
    // The stop ran on fresh states, every tick a command (at most 0.5 s of ticks).
    assert_eq!(ticks, trip_tick + stop_ticks, "{json}");
    assert!((2..=600).contains(&stop_ticks), "{json}");
    let log = Table::read_csv(&out.join("log.csv")).unwrap();
    let text = std::fs::read_to_string(out.join("log.csv")).unwrap();
    // Comment rows: at most those before the first state arrived.
    assert!(!text.contains("# non-finite row") && !text.contains("# no command sent"));
    let no_state = text
        .lines()
        .filter(|l| l.starts_with("# no state yet"))
        .count();
    assert_eq!(
        log.rows() + no_state,
        ticks,
        "one row per tick, the stop's included"
    );
    let last: Vec<&str> = text.lines().rev().take(2).collect();
    assert_eq!(last[0], "# log rows dropped: 0");
    assert!(last[1].starts_with("# stop: sequence-gap"), "{}", last[1]);
    check_rows_and_limits(&out, &json, trip_tick);
    // The trip's row has the packet after the gap: its seq more than 11 past the row before.
    let (_, rows) = all_rows(&out.join("log.csv"));
    let seq = log.names.iter().position(|c| c == "seq").unwrap();
    assert!(rows[trip_tick][seq] - rows[trip_tick - 1][seq] > 11.0);
    // The stop damps the arm: |q̇| at its end no larger than at the trip.
    let q_dot = log.names.iter().position(|c| c == "q_dot1").unwrap();
    let q_dot_max = |k: usize| {
        rows[k][q_dot..q_dot + 7]
            .iter()
            .fold(0.0, |a, v| v.abs().max(a))
    };
    assert!(q_dot_max(ticks - 1) <= q_dot_max(trip_tick) + 1e-3);
    assert!(arm_out.contains("ended in its hold"), "{arm_out}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Every tick's row of a live log, those written as comment lines included (NaN parsed), with
/// the header.
fn all_rows(path: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .filter_map(|l| frenet_rt::log::commented_row(l).or((!l.starts_with('#')).then_some(l)))
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// What the log says of a run that may have met a stall of this shared machine: the missed
/// deadlines of live.json recounted from the log's `late` and `latency` columns (⌊late/T⌋
/// deadlines slept through before each tick, one more when its command went out after its next
/// deadline), and a stop of the loop's timing or the arm's link backed by the rows before it:
/// `missed-deadlines` by N missed in a row or M in the window, `stale-state` by `stale_periods`
/// rows of one seq, `sequence-gap` by a seq jump of more than `max_seq_gap` + 1. Returns the
/// stop's reason.
fn check_stop_in_log(dir: &std::path::Path, json: &serde_json::Value) -> String {
    let (h, rows) = all_rows(&dir.join("log.csv"));
    let col = |name: &str| h.iter().position(|c| c == name).unwrap();
    let (li, ai, qi) = (col("late"), col("latency"), col("seq"));
    let period = json["period"].as_f64().unwrap();
    assert_eq!(json["log_rows_dropped"], 0, "{json}");
    assert_eq!(
        rows.len() as u64,
        json["ticks"].as_u64().unwrap(),
        "one row per tick"
    );
    // The deadlines in order, true where missed, and the index of each row's first one.
    let mut deadlines = Vec::new();
    let mut first = Vec::new();
    for r in &rows {
        let skipped = (r[li] / period).floor().max(0.0);
        first.push(deadlines.len());
        deadlines.extend(std::iter::repeat_n(true, skipped as usize));
        deadlines.push(r[li] - skipped * period + r[ai] > period);
    }
    let missed = deadlines.iter().filter(|m| **m).count() as u64;
    assert_eq!(
        missed,
        json["timing"]["missed_deadlines"].as_u64().unwrap(),
        "the log's late and latency account for every missed deadline"
    );
    let reason = json["stop"]["reason"].as_str().unwrap().to_string();
    let tick = json["stop"]["tick"].as_u64().unwrap() as usize;
    let g = &json["guards"];
    let uint = |v: &serde_json::Value| v.as_u64().unwrap() as usize;
    match reason.as_str() {
        "missed-deadlines" => {
            // Counted at the trip tick's wake-up (its skipped deadlines) or at the end of the
            // tick before it: the deadlines before the trip tick's own.
            let skipped = (rows[tick][li] / period).floor().max(0.0) as usize;
            let seen = &deadlines[..first[tick] + skipped];
            let row = seen.iter().rev().take_while(|m| **m).count();
            let w = uint(&g["missed_window"]);
            let in_window = seen.iter().rev().take(w).filter(|m| **m).count();
            assert!(
                row >= uint(&g["missed_in_row"]) || in_window >= uint(&g["missed_in_window"]),
                "missed-deadlines with {row} in a row and {in_window} in the window before it"
            );
        }
        "stale-state" => {
            let n = uint(&g["stale_periods"]);
            assert!(
                tick >= n && rows[tick - n][qi] == rows[tick][qi],
                "seq {}",
                rows[tick][qi]
            );
        }
        "sequence-gap" => {
            let lost = rows[tick][qi] - rows[tick - 1][qi] - 1.0;
            assert!(lost > g["max_seq_gap"].as_f64().unwrap(), "{lost} lost");
        }
        _ => {}
    }
    reason
}
