//! `frenet bench` in-process on a shortened paper case: the JSON keys, and that the controller
//! tick and the closed-loop step allocate nothing. No timing is asserted (only that figures are
//! finite and ordered), since timings depend on the machine and its load.

use clap::Parser;
use frenet_cli::{Cli, run};
use serde_json::Value;

// The same counting allocator as the `frenet` binary, so allocations are counted here too.
#[global_allocator]
static ALLOC: frenet_alloc_count::CountingAlloc = frenet_alloc_count::CountingAlloc;

fn frenet(args: &[&str]) -> (anyhow::Result<u8>, String) {
    let cli = Cli::try_parse_from(std::iter::once("frenet").chain(args.iter().copied())).unwrap();
    let mut out = Vec::new();
    let r = run(cli, &mut out);
    (r, String::from_utf8(out).unwrap())
}

fn num(v: &Value, path: &[&str]) -> f64 {
    let mut x = v;
    for k in path {
        x = x
            .get(k)
            .unwrap_or_else(|| panic!("missing key {}", path.join(".")));
    }
    x.as_f64()
        .unwrap_or_else(|| panic!("{} is not a number: {x}", path.join(".")))
}

#[test]
fn bench_json_has_the_documented_keys_and_no_allocation_per_call() {
    let (r, stdout) = frenet(&[
        "bench",
        "--json",
        "--runs",
        "1",
        "--duration",
        "0.5",
        "--calls",
        "2000",
    ]);
    assert_eq!(r.unwrap(), 0);
    let v: Value = serde_json::from_str(&stdout).expect("valid JSON");
    assert_eq!(v["schema"], "frenet-bench/1");
    for k in ["frenet_version", "build"] {
        assert!(v[k].is_string(), "{k}");
    }
    assert!(v["machine"]["cpu"].is_string());
    assert!(num(&v, &["machine", "logical_cores"]) >= 1.0);
    assert!(v["machine"]["os"].is_string());
    assert!(v["machine"]["arch"].is_string());
    assert!(v["machine"].get("loadavg").is_some());
    assert_eq!(v["scenario"]["name"], "paper-helix");
    assert_eq!(num(&v, &["scenario", "joints"]), 7.0);
    assert_eq!(num(&v, &["scenario", "duration_s"]), 0.5);
    assert_eq!(v["scenario"]["integrator"], "semi-implicit");
    assert_eq!(v["scenario"]["control"], "continuous");
    assert_eq!(num(&v, &["scenario", "step_s"]), 0.001);
    assert_eq!(num(&v, &["method", "calls"]), 2000.0);
    assert_eq!(num(&v, &["method", "batch"]), 64.0);
    assert!(num(&v, &["method", "timer_overhead_ns"]) >= 0.0);
    assert_eq!(v["method"]["allocations_counted"], true);
    assert!(
        num(&v, &["method", "step_restarts"]) >= 1.0,
        "0.5 s is 500 steps"
    );
    for kernel in ["tick", "step"] {
        for k in ["median_ns", "mean_ns", "p99_ns", "max_ns", "min_ns"] {
            let x = num(&v, &[kernel, k]);
            assert!(x.is_finite() && x >= 0.0, "{kernel}.{k} = {x}");
        }
        assert!(num(&v, &[kernel, "min_ns"]) <= num(&v, &[kernel, "p99_ns"]));
        assert!(num(&v, &[kernel, "p99_ns"]) <= num(&v, &[kernel, "max_ns"]));
        // The property the issue asks for: nothing on the per-tick path allocates.
        assert_eq!(num(&v, &[kernel, "allocations"]), 0.0, "{kernel}");
        assert_eq!(num(&v, &[kernel, "allocations_per_call"]), 0.0, "{kernel}");
    }
    assert_eq!(num(&v, &["run", "runs"]), 1.0);
    let w = &["run", "wall_time_s"];
    let (med, min, max) = (
        num(&v, &[w[0], w[1], "median"]),
        num(&v, &[w[0], w[1], "min"]),
        num(&v, &[w[0], w[1], "max"]),
    );
    assert!(min <= med && med <= max && min > 0.0);
    assert_eq!(num(&v, &["run", "simulated_s"]), 0.5);
    assert!(num(&v, &["run", "real_time_factor"]) > 0.0);
    assert_eq!(v["run"]["termination"], "completed");
    assert_eq!(num(&v, &["run", "steps"]), 500.0);
    for k in [
        "fk_jacobian_ns",
        "rnea_ns",
        "crba_ns",
        "aba_ns",
        "coriolis_ns",
    ] {
        assert!(num(&v, &["kernels", k]) > 0.0, "kernels.{k}");
    }
}

#[test]
fn bench_text_names_the_kernels_and_the_machine() {
    let (r, stdout) = frenet(&[
        "bench",
        "--runs",
        "1",
        "--duration",
        "0.2",
        "--calls",
        "300",
    ]);
    assert_eq!(r.unwrap(), 0);
    for s in [
        "controller tick",
        "closed-loop step (semi-implicit)",
        "machine",
        "real time",
    ] {
        assert!(stdout.contains(s), "{s}: {stdout}");
    }
}

#[test]
fn bench_refuses_bad_arguments_with_a_clear_message() {
    let (r, _) = frenet(&["bench", "--runs", "0"]);
    assert!(r.unwrap_err().to_string().contains("--runs"));
    let (r, _) = frenet(&["bench", "--calls", "0"]);
    assert!(r.unwrap_err().to_string().contains("--calls"));
    let (r, _) = frenet(&["bench", "--duration=-1"]);
    assert!(r.unwrap_err().to_string().contains("--duration"));
    let (r, _) = frenet(&["bench", "/nonexistent/scenario.toml"]);
    assert!(r.unwrap_err().to_string().contains("scenario.toml"));
}

/// `frenet bench` steps the loop `frenet run` executes: stepping a scenario's simulation with the
/// bench's step to the end of its duration gives bit for bit the final (t, x) of the run, for
/// the semi-implicit paper case and for the sampled experiment-like one (sensors, delay line).
#[test]
fn the_bench_steps_the_same_loop_as_the_run() {
    use frenet_cli::cmd::{bench::bench_step, run::load_scenario};
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let experiment = root.join("scenarios/paper-experiment-like.toml");
    for (file, duration) in [(None, 0.8), (Some(experiment.as_path()), 0.8)] {
        let scenario = load_scenario(file, Some(duration), &[]).unwrap();
        let name = format!("{file:?}");
        let mut ran = scenario.simulation();
        let result = ran.run(false, &mut |_| {});
        assert_eq!(
            result.termination.kind,
            frenet_sim::TerminationKind::Completed,
            "{name}"
        );
        let mut stepped = scenario.simulation();
        let period = stepped.period().expect("a fixed-step scenario");
        let steps = (duration / period).round() as usize;
        let mut restarts = 0;
        for _ in 0..steps {
            bench_step(&mut stepped, &mut restarts);
        }
        assert_eq!(
            restarts, 0,
            "{name}: the bench restarted within the duration"
        );
        assert!(steps > 100, "{name}: {steps} steps");
        assert_eq!(stepped.t().to_bits(), ran.t().to_bits(), "{name}: t");
        assert_eq!(stepped.x().len(), ran.x().len());
        for (i, (a, b)) in stepped.x().iter().zip(ran.x()).enumerate() {
            assert_eq!(a.to_bits(), b.to_bits(), "{name}: x[{i}] {a} against {b}");
        }
        // Not a trivial agreement: the state moved away from x(0).
        stepped.restart();
        assert!(
            stepped.x().iter().zip(ran.x()).any(|(a, b)| a != b),
            "{name}"
        );
    }
}
