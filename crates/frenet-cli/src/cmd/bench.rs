//! `frenet bench [SCENARIO] [--json] [--runs N]`: what the controller tick, one closed-loop step
//! and a whole run cost on this machine (docs/bench.md describes the method and the JSON keys).
//!
//! Method. Every kernel is timed through the public calls a user makes (`ClosedLoop::control`,
//! `Simulation::step` — the very step `frenet run` takes, sampled branch included — and
//! `simulate`), on the states of the
//! scenario's own trajectory, never on one frozen state:
//! - median: `Instant` around batches of [`BATCH`] consecutive calls, the median of the batch
//!   means (so the ≈20 ns cost of reading the clock is spread over the batch);
//! - p99, max: `Instant` around every single call (these include one clock read, reported as
//!   `timer_overhead_ns`, which is not subtracted);
//! - allocations: the calling thread's allocation counter (crate `frenet-alloc-count`) read
//!   before and after every single call, outside the timed region.

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::bail;
use frenet_sim::scenario::{ControlMode, IntegratorKind};
use frenet_sim::timing::{batched_median_ns, median};
use frenet_sim::{Scenario, Simulation, simulate};
use serde::Serialize;

use super::run::load_scenario;

/// Calls per timed batch (the median).
pub const BATCH: usize = 64;
/// At most this many distinct trajectory states are kept for the tick (then they repeat).
const MAX_STATES: usize = 8192;
/// The schema name in the JSON output; bumped when a key changes meaning.
pub const SCHEMA: &str = "frenet-bench/1";

/// Arguments of `frenet bench`.
#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Scenario file (TOML, see docs/scenario.md). Without it, the paper's case study.
    pub scenario: Option<PathBuf>,
    /// Print one JSON object (keys in docs/bench.md).
    #[arg(long)]
    pub json: bool,
    /// Number of whole-run repetitions (wall time median/min/max).
    #[arg(long, default_value_t = 5, allow_negative_numbers = true)]
    pub runs: usize,
    /// Override `simulation.duration` [s] (e.g. a shortened run).
    #[arg(long, allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Override a scenario field: `--set dotted.field=VALUE`, as `frenet run --set`.
    #[arg(long = "set", value_name = "FIELD=VALUE")]
    pub set: Vec<String>,
    /// Timed calls of the tick and of the step (each, per pass).
    #[arg(long, default_value_t = 20_000, allow_negative_numbers = true)]
    pub calls: usize,
}

/// The whole report (`--json` prints exactly this).
#[derive(Debug, Serialize)]
pub struct BenchReport {
    pub schema: &'static str,
    pub frenet_version: &'static str,
    /// "release" or "debug" (a debug build's figures mean little).
    pub build: &'static str,
    pub machine: Machine,
    pub scenario: ScenarioInfo,
    pub method: Method,
    /// The controller tick alone: `ClosedLoop::control`.
    pub tick: KernelStats,
    /// One full closed-loop step of the scenario's integrator (controller + advance).
    pub step: KernelStats,
    /// Whole integrations without output.
    pub run: RunStats,
    /// The robot kernels alone on the scenario's model, at 64 random states cycling.
    pub kernels: Kernels,
}

/// Medians [ns] of the robot kernels (batched, as `tick.median_ns`).
#[derive(Debug, Serialize)]
pub struct Kernels {
    /// `position_and_jacobian`: FK + p + the 6×n frame Jacobian of the tip.
    pub fk_jacobian_ns: f64,
    /// `rnea`: τ = M q̈ + C q̇ + g.
    pub rnea_ns: f64,
    /// `crba`: M(q), both triangles.
    pub crba_ns: f64,
    /// `aba`: the articulated-body algorithm, O(n) (like Pinocchio's `aba`).
    pub aba_ns: f64,
    /// `forward_dynamics`: q̈ = M⁻¹(τ − C q̇ − g) by the fastest method here (M and C q̇ + g in
    /// one pass, Cholesky; what the simulator calls).
    pub forward_dynamics_ns: f64,
    /// `coriolis_matrix`: C(q, q̇).
    pub coriolis_ns: f64,
}

#[derive(Debug, Serialize)]
pub struct Machine {
    pub cpu: String,
    pub logical_cores: usize,
    pub os: String,
    pub arch: &'static str,
    /// /proc/loadavg (1, 5, 15 min) when the bench started; null where unavailable.
    pub loadavg: Option<[f64; 3]>,
}

#[derive(Debug, Serialize)]
pub struct ScenarioInfo {
    pub name: String,
    pub joints: usize,
    /// Simulated duration of one whole run [s].
    pub duration_s: f64,
    /// "continuous" or "sampled".
    pub control: &'static str,
    /// "semi-implicit", "rk4", "radau5" or (sampled control) "rk4-substeps".
    pub integrator: &'static str,
    /// Fixed step or control period [s]; null for radau5 (adaptive).
    pub step_s: Option<f64>,
}

#[derive(Debug, Serialize)]
pub struct Method {
    /// Timed calls per kernel and pass.
    pub calls: usize,
    /// Calls per batch for the median.
    pub batch: usize,
    /// Median cost of one `Instant::now()` pair [ns], included in p99/max, not subtracted.
    pub timer_overhead_ns: f64,
    /// Whether the counting allocator is installed (false: allocation counts are null).
    pub allocations_counted: bool,
    /// Times the step's trajectory restarted from x(0) (end of duration or a failed step).
    pub step_restarts: u64,
}

#[derive(Debug, Serialize)]
pub struct KernelStats {
    /// Median over batches of the per-call mean [ns].
    pub median_ns: f64,
    /// Mean over all batched calls [ns].
    pub mean_ns: f64,
    /// 99th percentile of single-call times [ns].
    pub p99_ns: f64,
    /// Largest single-call time [ns].
    pub max_ns: f64,
    /// Smallest single-call time [ns].
    pub min_ns: f64,
    /// Allocations over all single calls; null when not counted.
    pub allocations: Option<u64>,
    /// `allocations` / calls; null when not counted.
    pub allocations_per_call: Option<f64>,
}

#[derive(Debug, Serialize)]
pub struct RunStats {
    pub runs: usize,
    pub wall_time_s: MedMinMax,
    /// Simulated time reached by the run [s] (the duration unless it terminated early).
    pub simulated_s: f64,
    /// simulated_s / median wall time.
    pub real_time_factor: f64,
    /// Termination kind of the (last) run, e.g. "completed".
    pub termination: &'static str,
    /// Fixed steps or control periods of one run (0 for radau5).
    pub steps: u64,
}

#[derive(Debug, Serialize)]
pub struct MedMinMax {
    pub median: f64,
    pub min: f64,
    pub max: f64,
}

pub fn run(args: BenchArgs, out: &mut dyn Write) -> anyhow::Result<u8> {
    if args.runs == 0 {
        bail!("--runs: expected at least 1 run, found 0");
    }
    if args.calls == 0 || args.calls > 100_000_000 {
        bail!(
            "--calls: expected 1 to 100000000 calls, found {}",
            args.calls
        );
    }
    let scenario = load_scenario(args.scenario.as_deref(), args.duration, &args.set)?;
    let report = measure(&scenario, args.runs, args.calls);
    if args.json {
        writeln!(out, "{}", serde_json::to_string_pretty(&report)?)?;
    } else {
        print_text(out, &report)?;
    }
    Ok(0)
}

/// The step `frenet bench` times: one [`Simulation::step`], the code `frenet run` steps with;
/// restarts from x(0) at the end of the duration or after a failed step, counting restarts.
pub fn bench_step(sim: &mut Simulation, restarts: &mut u64) {
    if sim.t() >= sim.settings().duration - 1e-12 {
        *restarts += 1;
        sim.restart();
    }
    if sim.step().is_err() || !sim.x().iter().all(|v| v.is_finite()) {
        *restarts += 1;
        sim.restart();
    }
}

/// Runs every measurement of `frenet bench` on a validated scenario.
pub fn measure(scenario: &Scenario, runs: usize, calls: usize) -> BenchReport {
    let counted = frenet_alloc_count::is_installed();
    let timer_overhead_ns = timer_overhead();
    let machine = machine();

    // The same simulation `frenet run` executes, stepped by the same code.
    let mut sim = scenario.simulation();

    // The tick on the trajectory's states: collect them first (untimed).
    let n_states = calls.min(MAX_STATES);
    let dim = sim.x().len();
    let mut ts = Vec::with_capacity(n_states);
    let mut xs = Vec::with_capacity(n_states * dim);
    let mut step_restarts = 0_u64;
    for _ in 0..n_states {
        ts.push(sim.t());
        xs.extend_from_slice(sim.x());
        bench_step(&mut sim, &mut step_restarts);
    }
    let state = |k: usize| {
        let k = k % n_states;
        (ts[k], &xs[k * dim..(k + 1) * dim])
    };
    let tick = time_kernel(calls, counted, |k| {
        let (t, x) = state(k);
        let cl = sim.closed_loop_mut();
        cl.control(t, x);
        std::hint::black_box(cl.out.u[0]);
    });

    // The step along its own trajectory, from x(0) for each pass.
    let step = time_kernel(calls, counted, |k| {
        // time_kernel runs its warm-up, batched and single passes with k restarting from 0.
        if k == 0 {
            sim.restart();
        }
        bench_step(&mut sim, &mut step_restarts);
        std::hint::black_box(sim.x()[0]);
    });

    let mut walls = Vec::with_capacity(runs);
    let mut last = None;
    for _ in 0..runs {
        let r = simulate(scenario, false, &mut |_| {});
        walls.push(r.stats.wall_time);
        last = Some(r);
    }
    let last = last.expect("runs ≥ 1 is checked by the caller");
    let wall = med_min_max(&mut walls);
    let simulated_s = last.termination.time;

    let kernels = kernels(&sim.closed_loop().model, calls);
    let (control, integrator, step_s) = describe(scenario);
    BenchReport {
        schema: SCHEMA,
        frenet_version: env!("CARGO_PKG_VERSION"),
        build: if cfg!(debug_assertions) {
            "debug"
        } else {
            "release"
        },
        machine,
        scenario: ScenarioInfo {
            name: scenario.name().to_string(),
            joints: scenario.n(),
            duration_s: scenario.duration(),
            control,
            integrator,
            step_s,
        },
        method: Method {
            calls,
            batch: BATCH.min(calls),
            timer_overhead_ns,
            allocations_counted: counted,
            step_restarts,
        },
        tick,
        step,
        run: RunStats {
            runs,
            real_time_factor: simulated_s / wall.median.max(1e-12),
            wall_time_s: wall,
            simulated_s,
            termination: last.termination.kind.as_str(),
            steps: last.stats.steps,
        },
        kernels,
    }
}

/// The robot kernels on `model` at 64 random (q, q̇, q̈/τ) cycling, medians of batches.
fn kernels(model: &frenet_robot::Model, calls: usize) -> Kernels {
    let n = model.nq();
    let tip = model.tip();
    let mut data = model.new_data();
    let inputs = frenet_robot::testing::random_states(n, 64, 7);
    let inp = |k: usize| &inputs[k % inputs.len()];
    let d = &mut data;
    let fk_jacobian_ns = batched_median(calls, |k| {
        std::hint::black_box(frenet_robot::position_and_jacobian(
            model,
            d,
            &inp(k)[0],
            tip,
        ));
    });
    let rnea_ns = batched_median(calls, |k| {
        let [q, v, a] = inp(k);
        frenet_robot::rnea(model, d, q, v, a);
        std::hint::black_box(d.tau[0]);
    });
    let crba_ns = batched_median(calls, |k| {
        frenet_robot::crba(model, d, &inp(k)[0]);
        std::hint::black_box(d.m[(0, 0)]);
    });
    let aba_ns = batched_median(calls, |k| {
        let [q, v, tau] = inp(k);
        frenet_robot::aba(model, d, q, v, tau);
        std::hint::black_box(d.q_ddot[0]);
    });
    let forward_dynamics_ns = batched_median(calls, |k| {
        let [q, v, tau] = inp(k);
        frenet_robot::forward_dynamics(model, d, q, v, tau);
        std::hint::black_box(d.q_ddot[0]);
    });
    let coriolis_ns = batched_median(calls, |k| {
        let [q, v, _] = inp(k);
        frenet_robot::coriolis_matrix(model, d, q, v);
        std::hint::black_box(d.c[(0, 0)]);
    });
    Kernels {
        fk_jacobian_ns,
        rnea_ns,
        crba_ns,
        aba_ns,
        forward_dynamics_ns,
        coriolis_ns,
    }
}

/// Warm-up, then the median over batches of [`BATCH`] calls of the per-call mean [ns].
fn batched_median(calls: usize, f: impl FnMut(usize)) -> f64 {
    let batch = BATCH.min(calls);
    batched_median_ns((calls / batch.max(1)).max(1), batch, calls.min(2000), f)
}

fn describe(s: &Scenario) -> (&'static str, &'static str, Option<f64>) {
    match (s.control(), s.integrator()) {
        (ControlMode::Sampled { rate, .. }, _) => ("sampled", "rk4-substeps", Some(1.0 / rate)),
        (ControlMode::Continuous, IntegratorKind::SemiImplicit { step }) => {
            ("continuous", "semi-implicit", Some(step))
        }
        (ControlMode::Continuous, IntegratorKind::Rk4 { step }) => {
            ("continuous", "rk4", Some(step))
        }
        (ControlMode::Continuous, IntegratorKind::Radau5 { .. }) => ("continuous", "radau5", None),
    }
}

/// Times `f(k)` for k = 0..calls: a warm-up pass, a batched pass (median, mean) and a
/// single-call pass (p99, max, min, allocations). `f` sees k restart from 0 at every pass.
fn time_kernel(calls: usize, counted: bool, mut f: impl FnMut(usize)) -> KernelStats {
    let warm = calls.min(2000);
    for k in 0..warm {
        f(k);
    }
    let batch = BATCH.min(calls);
    let n_batches = calls / batch;
    let mut means = Vec::with_capacity(n_batches);
    let start_all = Instant::now();
    let mut k = 0;
    for _ in 0..n_batches {
        let t0 = Instant::now();
        for _ in 0..batch {
            f(k);
            k += 1;
        }
        means.push(t0.elapsed().as_nanos() as f64 / batch as f64);
    }
    let mean_ns = start_all.elapsed().as_nanos() as f64 / (n_batches * batch) as f64;

    let mut single = Vec::with_capacity(calls);
    let mut allocations = 0_u64;
    for k in 0..calls {
        let a0 = frenet_alloc_count::thread_allocations();
        let t0 = Instant::now();
        f(k);
        let dt = t0.elapsed();
        let a1 = frenet_alloc_count::thread_allocations();
        single.push(dt.as_nanos() as f64);
        allocations += a1 - a0;
    }
    single.sort_by(f64::total_cmp);
    let p99_index = ((single.len() as f64 * 0.99).ceil() as usize).clamp(1, single.len()) - 1;
    KernelStats {
        median_ns: median(&mut means),
        mean_ns,
        p99_ns: single[p99_index],
        max_ns: *single.last().expect("calls ≥ 1"),
        min_ns: single[0],
        allocations: counted.then_some(allocations),
        allocations_per_call: counted.then_some(allocations as f64 / calls as f64),
    }
}

fn timer_overhead() -> f64 {
    let mut v: Vec<f64> = (0..1001)
        .map(|_| {
            let t0 = Instant::now();
            t0.elapsed().as_nanos() as f64
        })
        .collect();
    median(&mut v)
}

fn med_min_max(v: &mut [f64]) -> MedMinMax {
    let median = median(v);
    MedMinMax {
        median,
        min: v.first().copied().unwrap_or(f64::NAN),
        max: v.last().copied().unwrap_or(f64::NAN),
    }
}

/// CPU model, logical cores, OS and load of this machine (best effort, never fails).
pub fn machine() -> Machine {
    let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let cpu = cpuinfo
        .lines()
        .find_map(|l| {
            let (k, v) = l.split_once(':')?;
            matches!(k.trim(), "model name" | "Hardware" | "Processor")
                .then(|| v.trim().to_string())
        })
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "unknown".into());
    let logical_cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let os = match std::fs::read_to_string("/proc/sys/kernel/osrelease") {
        Ok(r) => format!("{} {}", std::env::consts::OS, r.trim()),
        Err(_) => std::env::consts::OS.to_string(),
    };
    let loadavg = std::fs::read_to_string("/proc/loadavg").ok().and_then(|s| {
        let v: Vec<f64> = s
            .split_whitespace()
            .take(3)
            .filter_map(|x| x.parse().ok())
            .collect();
        (v.len() == 3).then(|| [v[0], v[1], v[2]])
    });
    Machine {
        cpu,
        logical_cores,
        os,
        arch: std::env::consts::ARCH,
        loadavg,
    }
}

/// A duration in ns shown as ns below 10 µs, µs below 1 ms, else ms.
fn ns(v: f64) -> String {
    if !v.is_finite() {
        "-".into()
    } else if v < 10_000.0 {
        format!("{v:.0} ns")
    } else if v < 1_000_000.0 {
        format!("{:.1} µs", v / 1e3)
    } else {
        format!("{:.1} ms", v / 1e6)
    }
}

fn print_text(out: &mut dyn Write, r: &BenchReport) -> anyhow::Result<()> {
    let s = &r.scenario;
    let step = s
        .step_s
        .map_or(String::new(), |h| format!(", h = {} ms", h * 1e3));
    writeln!(
        out,
        "scenario  {} ({} joints, {} s, {} {}{step})",
        s.name, s.joints, s.duration_s, s.control, s.integrator
    )?;
    let m = &r.machine;
    let load = m.loadavg.map_or("unknown".to_string(), |l| {
        format!("{:.2} {:.2} {:.2}", l[0], l[1], l[2])
    });
    writeln!(
        out,
        "machine   {}, {} logical cores, {} {}, load {load}",
        m.cpu, m.logical_cores, m.os, m.arch
    )?;
    if r.build == "debug" {
        writeln!(
            out,
            "build     debug: these figures mean little, use `cargo run --release`"
        )?;
    }
    writeln!(out)?;
    writeln!(
        out,
        "{:<34} {:>10} {:>10} {:>10} {:>12}",
        "per call", "median", "p99", "max", "allocations"
    )?;
    let allocs = |k: &KernelStats| {
        k.allocations_per_call
            .map_or("not counted".to_string(), |a| format!("{a}"))
    };
    for (name, k) in [
        ("controller tick", &r.tick),
        (&*format!("closed-loop step ({})", s.integrator), &r.step),
    ] {
        writeln!(
            out,
            "{name:<34} {:>10} {:>10} {:>10} {:>12}",
            ns(k.median_ns),
            ns(k.p99_ns),
            ns(k.max_ns),
            allocs(k)
        )?;
    }
    let k = &r.kernels;
    writeln!(
        out,
        "robot kernels (median): FK + J {}, RNEA {}, CRBA {}, ABA {}, forward dynamics {}, Coriolis {}",
        ns(k.fk_jacobian_ns),
        ns(k.rnea_ns),
        ns(k.crba_ns),
        ns(k.aba_ns),
        ns(k.forward_dynamics_ns),
        ns(k.coriolis_ns)
    )?;
    writeln!(out)?;
    let w = &r.run.wall_time_s;
    writeln!(
        out,
        "whole run, no output ({} runs): median {:.4} s (min {:.4}, max {:.4}) for {} s simulated, {}× real time ({})",
        r.run.runs,
        w.median,
        w.min,
        w.max,
        r.run.simulated_s,
        crate::numfmt::significant(r.run.real_time_factor, 3),
        r.run.termination
    )?;
    writeln!(out)?;
    writeln!(
        out,
        "method: {} calls per kernel on the scenario's trajectory; median of batches of {} calls; \
         p99/max per call, including the timer (≈{:.0} ns); allocations per call from a counting allocator",
        r.method.calls, r.method.batch, r.method.timer_overhead_ns
    )?;
    Ok(())
}
