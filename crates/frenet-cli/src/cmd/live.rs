//! `frenet live SCENARIO --robot sim|udp://127.0.0.1:PORT` (the scenario's law on an arm in
//! real time, docs/realtime.md) and `frenet arm-sim --udp 127.0.0.1:PORT` (the plant served
//! over the datagram protocol in its own process).

use std::io::Write;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

use anyhow::{Context, bail};
use clap::{Args, ValueEnum};

use frenet_rt::realtime::{RealtimeReport, enter_realtime};
use frenet_rt::sim::{SimFaults, SimRobot};
use frenet_rt::udp::{UdpRobot, loopback, serve};
use frenet_rt::{
    GuardConfig, LiveOutcome, LiveSettings, MonotonicClock, Robot, StopReason, TorqueLimitMode,
    log_columns, run_live,
};
use frenet_sim::{DrivenController, Scenario};

use crate::outdir::StagedDir;

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Realtime {
    /// Refuse to start without SCHED_FIFO, mlockall and CPU pinning (as libfranka does).
    Require,
    /// Ask for them, go on without (said on stdout and in live.json).
    Try,
    /// Ask for nothing.
    Off,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum TorqueMode {
    Clamp,
    Stop,
}

#[derive(Debug, Args)]
pub struct LiveArgs {
    /// Scenario file (TOML): its robot, path, law, duration and control rate.
    pub scenario: PathBuf,
    /// `sim` (the scenario's plant in a thread of this process) or `udp://127.0.0.1:PORT`
    /// (`frenet arm-sim --udp` in another process; loopback only).
    #[arg(long)]
    pub robot: String,
    #[arg(long, value_enum, default_value = "try")]
    pub realtime: Realtime,
    /// Output directory [default: out/live-<scenario name>/].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace an earlier live result at the output directory.
    #[arg(long)]
    pub force: bool,
    /// The run's duration [s] [default: the scenario's].
    #[arg(long, allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Scenario overrides FIELD=VALUE (as `frenet run --set`).
    #[arg(long)]
    pub set: Vec<String>,
    /// Torques above the limit: clamped, or a stop [default: `guards.torque_mode`, else clamp].
    #[arg(long, value_enum)]
    pub torque_limit: Option<TorqueMode>,
    /// The torque-rate limit [N·m/s] on every joint [default: `guards.torque_rate`, else 1e4].
    #[arg(long, allow_negative_numbers = true)]
    pub torque_rate: Option<f64>,
    /// The ‖e_d‖ bound [m] [default: `guards.e_d_max`, else 0.05].
    #[arg(long, allow_negative_numbers = true)]
    pub e_d_max: Option<f64>,
    /// The sim backend's faults on its state packets (for udp: arm-sim's own flags).
    #[command(flatten)]
    pub faults: FaultArgs,
    /// The CPU the loop is pinned to [default: the last one].
    #[arg(long, allow_negative_numbers = true)]
    pub cpu: Option<usize>,
}

/// The faults injected into the arm's state packets (frenet_rt::faults), the same for the
/// `sim` backend of `frenet live` and for `frenet arm-sim`.
#[derive(Debug, Args)]
pub struct FaultArgs {
    /// State packet latency [s].
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    pub latency: f64,
    /// Uniform extra delay in [0, JITTER] [s].
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    pub jitter: f64,
    /// Probability that a state packet is lost.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    pub drop: f64,
    /// Probability that a state packet is late by --late-by.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    pub late: f64,
    /// The extra delay of a late packet [s].
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.005)]
    pub late_by: f64,
    /// Seed of the fault draws.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1)]
    pub seed: u64,
    /// A stall: the state packets made from STALL_AT [s] on the arm's clock (from its start;
    /// arm-sim: from the client's hello) are lost, their seq counted: shorter than
    /// guards.stale_periods ticks it trips sequence-gap (more than guards.max_seq_gap lost) when
    /// they resume, longer it trips stale-state …
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    pub stall_at: f64,
    /// … for this long [s] (0: no stall).
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    pub stall_for: f64,
}

impl FaultArgs {
    /// The faults, refused out of range with the flag's name.
    fn faults(&self) -> anyhow::Result<SimFaults> {
        let f = SimFaults {
            latency: self.latency,
            jitter: self.jitter,
            drop: self.drop,
            late: self.late,
            late_by: self.late_by,
            seed: self.seed,
            stall_at: self.stall_at,
            stall: self.stall_for,
        };
        frenet_rt::faults::validate(&f).map_err(anyhow::Error::msg)?;
        Ok(f)
    }

    fn any(&self) -> bool {
        [
            self.latency,
            self.jitter,
            self.drop,
            self.late,
            self.stall_for,
        ] != [0.0; 5]
    }
}

#[derive(Debug, Args)]
pub struct ArmSimArgs {
    /// Serve on this loopback address (127.0.0.1:PORT).
    #[arg(long)]
    pub udp: String,
    /// The scenario whose plant is served (model, armature, friction, torque limits, q0) and
    /// whose control rate sets the packet period [default: the paper's case].
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// End after this long without a datagram from the client [s].
    #[arg(long, allow_negative_numbers = true, default_value_t = 5.0)]
    pub idle: f64,
    /// The faults on the states it sends (as `frenet live --robot sim`'s).
    #[command(flatten)]
    pub faults: FaultArgs,
}

/// The process's SIGINT flag (one handler per process).
fn interrupt_flag() -> Arc<AtomicBool> {
    static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();
    FLAG.get_or_init(|| {
        let f = Arc::new(AtomicBool::new(false));
        let g = f.clone();
        // Another command may own the handler already (tests run in-process): then Ctrl-C
        // ends the process as usual.
        let _ = ctrlc::set_handler(move || g.store(true, Ordering::SeqCst));
        f
    })
    .clone()
}

pub fn live(args: LiveArgs, out: &mut dyn Write) -> anyhow::Result<u8> {
    let sc = crate::cmd::run::load_scenario(Some(&args.scenario), args.duration, &args.set)?;
    let period = frenet_sim::driven::scenario_period(&sc)
        .map_err(|m| anyhow::anyhow!("{}: {m}", args.scenario.display()))?;
    let faults = args.faults.faults()?;
    if let Some(e) = args.e_d_max
        && !(e.is_finite() && e > 0.0)
    {
        bail!("--e-d-max: expected a positive number of metres, found {e}");
    }
    let cpu = args
        .cpu
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(0, |n| n.get() - 1));
    let mut robot: Box<dyn Robot> = if args.robot == "sim" {
        // The simulated arm's thread on another CPU than the loop's when there is one.
        let arm_cpu = (args.realtime != Realtime::Off).then_some(if cpu == 0 { 1 } else { 0 });
        Box::new(
            SimRobot::start(&sc, period, faults, arm_cpu)
                .context("cannot start the sim backend")?,
        )
    } else if let Some(a) = args.robot.strip_prefix("udp://") {
        let addr = loopback(a).map_err(|m| anyhow::anyhow!("--robot {m}"))?;
        if args.faults.any() {
            bail!(
                "--latency/--jitter/--drop/--late/--stall-for are faults of the sim backend; \
                 give them to frenet arm-sim for udp"
            );
        }
        Box::new(UdpRobot::connect(addr, sc.n()).with_context(|| format!("cannot reach {addr}"))?)
    } else {
        bail!(
            "--robot '{}': expected sim or udp://127.0.0.1:PORT",
            args.robot
        );
    };
    let dir = match &args.out {
        Some(d) => d.clone(),
        None => crate::outdir::default_result_dir(&format!("live-{}", sc.name()))?,
    };
    let staged = StagedDir::create(&dir, args.force, "live.json")?;
    let mut guards = GuardConfig::for_scenario(&sc);
    // The flags are shortcuts for --set guards.…, applied over the scenario's [guards].
    match args.torque_limit {
        Some(TorqueMode::Clamp) => guards.torque_mode = TorqueLimitMode::Clamp,
        Some(TorqueMode::Stop) => guards.torque_mode = TorqueLimitMode::Stop,
        None => {}
    }
    if let Some(e) = args.e_d_max {
        guards.e_d_max = e;
    }
    if let Some(r) = args.torque_rate {
        if r.is_nan() || r <= 0.0 {
            bail!("--torque-rate: expected a positive number of N·m/s, found {r}");
        }
        guards.torque_rate.fill(r);
    }
    let set = LiveSettings {
        period,
        duration: sc.duration(),
        guards,
    };
    let mut ctrl = DrivenController::from_scenario(&sc);
    let cols = log_columns(&ctrl);
    let log_path = staged.path().join("log.csv");
    let file = std::fs::File::create(&log_path)
        .with_context(|| format!("cannot create {}", log_path.display()))?;
    // Two seconds of rows: the writer thread may fall that far behind before log-overflow.
    let capacity = (2.0 / period).ceil() as usize;
    let (mut queue, writer) =
        frenet_rt::log::log_channel(std::io::BufWriter::new(file), &cols, capacity)
            .context("cannot start the log writer")?;
    let stop = interrupt_flag();
    stop.store(false, Ordering::SeqCst);
    let realtime = args.realtime;
    // The loop in its own thread, so that only it gets SCHED_FIFO (threads started after it
    // would inherit the policy).
    let joined =
        std::thread::scope(|s| {
            s.spawn(|| -> Result<(LiveOutcome, Option<RealtimeReport>), String> {
            let rep = match realtime {
                Realtime::Off => None,
                _ => Some(enter_realtime(80, cpu)),
            };
            if let (Realtime::Require, Some(r)) = (realtime, &rep)
                && !r.all_ok()
            {
                return Err(format!(
                    "--realtime require: {} (run as root or with CAP_SYS_NICE and a memlock \
                     limit, or use --realtime try)",
                    r.describe()
                ));
            }
            let mut clock = MonotonicClock::new();
            let o = run_live(robot.as_mut(), &mut clock, &mut ctrl, &set, &mut queue, &stop);
            Ok((o, rep))
        })
        .join()
        });
    drop(robot);
    // The writer ends once the queue is gone.
    drop(queue);
    let (o, rep) = match joined {
        Ok(Ok(v)) => v,
        Ok(Err(m)) => bail!("{m}"),
        Err(_) => bail!("the live loop panicked"),
    };
    let trailer = format!(
        "# stop: {}\n# log rows dropped: {}\n",
        o.trip, o.log_dropped
    );
    writer
        .finish(&trailer)
        .with_context(|| format!("cannot write {}", log_path.display()))?;
    let us = |p: frenet_rt::timing::Percentiles| serde_json::json!({"p50": p.p50, "p99": p.p99, "max": p.max});
    let tm = &o.timing;
    let summary = serde_json::json!({
        "scenario": sc.name(),
        "robot": args.robot,
        "period": period,
        "stop": {
            "reason": o.reason.as_str(),
            "tick": o.trip.tick,
            "t": o.trip.t,
            "joint": o.trip.joint.map(|j| j + 1),
            "value": o.trip.value.is_finite().then_some(o.trip.value),
            "limit": o.trip.limit.is_finite().then_some(o.trip.limit),
            "came_to_rest": o.came_to_rest,
            "stop_ticks": o.stop_ticks,
        },
        "ticks": o.ticks,
        "log_rows_dropped": o.log_dropped,
        "timing": {
            "missed_deadlines": tm.missed,
            "period_jitter": us(tm.period_jitter),
            "wake_late": us(tm.late),
            "tick_latency": us(tm.latency),
        },
        "realtime": rep.as_ref().map_or_else(|| "off".to_string(), RealtimeReport::describe),
        "guards": guard_json(&set.guards),
    });
    let json = staged.path().join("live.json");
    std::fs::write(&json, serde_json::to_string_pretty(&summary)? + "\n")
        .with_context(|| format!("cannot write {}", json.display()))?;
    let final_dir = staged.commit()?;
    let f = |s: f64| format!("{:.1}", s * 1e6);
    writeln!(
        out,
        "frenet live {}: {} ({} ticks at {} Hz, {}then the arm's hold)",
        sc.name(),
        o.trip,
        o.ticks,
        1.0 / period,
        if o.came_to_rest { "came to rest, " } else { "" },
    )?;
    writeln!(
        out,
        "timing [µs]: period jitter p50 {} p99 {} max {}; tick latency p50 {} p99 {} max {}; missed deadlines {}",
        f(tm.period_jitter.p50),
        f(tm.period_jitter.p99),
        f(tm.period_jitter.max),
        f(tm.latency.p50),
        f(tm.latency.p99),
        f(tm.latency.max),
        tm.missed
    )?;
    if let Some(r) = &rep {
        writeln!(out, "realtime: {}", r.describe())?;
    }
    writeln!(out, "wrote {}", final_dir.display())?;
    Ok(if o.reason == StopReason::Completed {
        0
    } else {
        3
    })
}

fn guard_json(g: &GuardConfig) -> serde_json::Value {
    let inf =
        |v: &[f64]| -> Vec<Option<f64>> { v.iter().map(|x| x.is_finite().then_some(*x)).collect() };
    serde_json::json!({
        "torque_limit": inf(&g.torque_limit),
        "torque_mode": match g.torque_mode { TorqueLimitMode::Clamp => "clamp", TorqueLimitMode::Stop => "stop" },
        "torque_rate": inf(&g.torque_rate),
        "q_lower": inf(&g.q_lower),
        "q_upper": inf(&g.q_upper),
        "q_margin": g.q_margin,
        "q_dot_limit": inf(&g.q_dot_limit),
        "e_d_max": g.e_d_max,
        "k_max": g.k_max,
        "missed_in_row": g.missed_in_row,
        "missed_in_window": g.missed_in_window,
        "missed_window": g.missed_window,
        "stale_periods": g.stale_periods,
        "max_seq_gap": g.max_seq_gap,
        "stop_damping": g.stop_damping,
        "still_q_dot": g.still_q_dot,
        "still_time": g.still_time,
        "stop_timeout": g.stop_timeout,
    })
}

pub fn arm_sim(args: ArmSimArgs, out: &mut dyn Write) -> anyhow::Result<u8> {
    let addr = loopback(&args.udp).map_err(|m| anyhow::anyhow!("--udp {m}"))?;
    if !(args.idle.is_finite() && args.idle > 0.0) {
        bail!(
            "--idle: expected a positive number of seconds, found {}",
            args.idle
        );
    }
    let sc = match &args.scenario {
        Some(f) => Scenario::from_file(f)?,
        None => Scenario::paper(),
    };
    let period = frenet_sim::driven::scenario_period(&sc).map_err(anyhow::Error::msg)?;
    let faults = args.faults.faults()?;
    let sock = std::net::UdpSocket::bind(addr).with_context(|| format!("cannot bind {addr}"))?;
    // The arm's own controller runs at high priority on its own CPU where permitted (CPU 0;
    // `frenet live` pins its loop to the last one).
    let rt = enter_realtime(70, 0);
    writeln!(
        out,
        "frenet arm-sim: {} ({} joints) on {addr}, a state every {} s",
        sc.name(),
        sc.n(),
        period
    )?;
    writeln!(out, "realtime: {}", rt.describe())?;
    out.flush()?;
    let rep = serve(
        &sock,
        frenet_rt::plant::PlantSim::from_scenario(&sc),
        period,
        std::time::Duration::from_secs_f64(args.idle),
        faults,
    )
    .context("serving")?;
    writeln!(
        out,
        "frenet arm-sim: done: {} states sent, {} commands, {} refused, {}",
        rep.states_sent,
        rep.commands,
        rep.refused,
        if rep.held {
            "ended in its hold"
        } else {
            "never held"
        }
    )?;
    Ok(0)
}
