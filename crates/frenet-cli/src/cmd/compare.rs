//! `frenet compare A B [C …]`: N ≥ 2 runs (or recorded robot logs) on a common time grid,
//! overlaid (the first solid, as the paper's experiment), one summary row per input, and max/RMS
//! of each signal and of its difference to the first input.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use frenet_report::LineStyle;
use frenet_sim::Scenario;
use frenet_sim::metrics::WINDOWS;
use serde::Serialize;

use crate::figures::{self, RunSeries};
use crate::outdir::StagedDir;
use crate::table::Table;

/// Arguments of `frenet compare`.
#[derive(Debug, clap::Args)]
pub struct CompareArgs {
    /// The inputs, two or more: run directories (with timeseries.csv or .parquet, and
    /// summary.json) or recorded log CSVs. The first is drawn solid (the paper's "experiment") and is the
    /// reference of the differences; the second dashed (the paper's "simulation"), the others
    /// in their own colours and dashes.
    #[arg(required = true, num_args = 2..)]
    pub inputs: Vec<PathBuf>,
    /// The scenario a recorded log came from: needed to recompute s, e_d and ė_q from q.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Output directory [default: out/compare-<A>-vs-<B>[-vs-<C>…]/].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Labels of the inputs in figures and tables, comma-separated, one per input [default: the
    /// run names, the log file stems].
    #[arg(long, value_delimiter = ',', num_args = 1..)]
    pub labels: Vec<String>,
    /// Replace an existing output directory.
    #[arg(long)]
    pub force: bool,
    /// Accept inputs whose time ranges overlap on less than 90 % of either.
    #[arg(long)]
    pub overlap_only: bool,
    /// Do not write figures.
    #[arg(long)]
    pub no_plots: bool,
    /// The files each figure is written as: `svg`, `png` or `svg,png`.
    #[arg(long, value_delimiter = ',', num_args = 1.., value_name = "FORMATS", default_value = "svg")]
    pub figures: Vec<String>,
}

/// One loaded input.
struct Input {
    label: String,
    source: String,
    robot: Option<String>,
    table: Table,
    /// 2λ/K_d,i and λ, when known.
    bounds: Option<(Vec<f64>, f64)>,
    /// Per joint, the band the law claims on ė_q,i and the last time |ė_q,i| was outside it
    /// (None: never); None when the law claims no band.
    e_q_dot_bands: Option<Vec<(f64, Option<f64>)>>,
    /// ∫‖u‖² dt [N²·m²·s] (summary.json for a run; from the series for a log with torques).
    u_squared_integral: Option<f64>,
    /// How the run ended (summary.json `termination.kind`), "log" for a robot log.
    termination: String,
    /// The time a run ended before its duration (summary.json `termination.time`, the kind
    /// not `completed`), marked on the figures' time axes.
    ended_at: Option<f64>,
}

/// The column `t` of an input: present, at least 2 rows, strictly increasing.
fn check_time<'t>(shown: &str, table: &'t Table) -> anyhow::Result<&'t [f64]> {
    let Some(t) = table.get("t") else {
        bail!("{shown}: no column 't' (time [s])")
    };
    if table.rows() < 2 {
        bail!("{shown}: expected at least 2 rows, found {}", table.rows());
    }
    if let Some(i) = t.windows(2).position(|w| w[1] <= w[0]) {
        bail!(
            "{shown}: column 't': time must increase strictly, but line {} has t = {} after {}",
            i + 3,
            t[i + 1],
            t[i]
        );
    }
    Ok(t)
}

fn load_run_dir(dir: &Path) -> anyhow::Result<Input> {
    // The time series in either format of `[output] format`.
    let csv = dir.join("timeseries.csv");
    let parquet = dir.join("timeseries.parquet");
    let summary = dir.join("summary.json");
    let series = [&csv, &parquet].into_iter().find(|f| f.is_file());
    let Some(series) = series.filter(|_| summary.is_file()) else {
        bail!(
            "{}: not a run directory (expected timeseries.csv or timeseries.parquet, and summary.json in it)",
            dir.display()
        );
    };
    let table = if series == &csv {
        Table::read_csv(&csv)?
    } else {
        Table::read_parquet(&parquet)?
    };
    let shown = series.display().to_string();
    check_time(&shown, &table)?;
    if table.joints() == 0 {
        bail!("{shown}: no joint columns q1, q2, … (not a time series written by frenet run)");
    }
    let text = std::fs::read_to_string(&summary)
        .with_context(|| format!("cannot read {}", summary.display()))?;
    let json: serde_json::Value = serde_json::from_str(&text)
        .with_context(|| format!("{}: not valid JSON", summary.display()))?;
    let sc = &json["scenario"];
    // The bands the run's law claimed (metrics.bands: ±2λ/K_d on e_q_dot_i, λ on E_norm).
    let band = |column: &str| -> Option<f64> {
        json["metrics"]["bands"]
            .as_array()?
            .iter()
            .find(|b| b["column"] == column)?["bound"]
            .as_f64()
    };
    let joints = (1..)
        .take_while(|i| table.get(&format!("q{i}")).is_some())
        .count();
    let lambda = band("E_norm");
    let k_d: Option<Vec<f64>> = (1..=joints).map(|i| band(&format!("e_q_dot{i}"))).collect();
    let e_q_dot_bands: Option<Vec<(f64, Option<f64>)>> = (1..=joints)
        .map(|i| {
            let b = json["metrics"]["bands"]
                .as_array()?
                .iter()
                .find(|b| b["column"] == format!("e_q_dot{i}").as_str())?;
            Some((b["bound"].as_f64()?, b["last_exceeded"].as_f64()))
        })
        .collect();
    Ok(Input {
        e_q_dot_bands,
        u_squared_integral: json["metrics"]["u_squared_integral"].as_f64(),
        termination: json["termination"]["kind"]
            .as_str()
            .unwrap_or("unknown")
            .to_string(),
        ended_at: json["termination"]["time"]
            .as_f64()
            .filter(|_| json["termination"]["kind"] != "completed"),
        label: sc["name"].as_str().unwrap_or("run").to_string(),
        source: dir.display().to_string(),
        robot: sc["robot"].as_str().map(str::to_string),
        bounds: match (k_d, lambda) {
            (Some(v), Some(l)) if !v.is_empty() => Some((v, l)),
            _ => None,
        },
        table,
    })
}

/// Recomputes s, e_d, q̇_ref, ė_q, p, r, σ_min of a robot log from its t and q (and q̇, s if
/// present) with the scenario's model, path and kinematic law.
fn load_log(file: &Path, scenario: Option<&Scenario>) -> anyhow::Result<Input> {
    let shown = file.display().to_string();
    let Some(scenario) = scenario else {
        bail!(
            "{shown} is a recorded log: pass --scenario FILE (the scenario it came from) so that s, e_d and ė_q can be recomputed from q"
        );
    };
    let log = Table::read_csv(file)?;
    let r = recompute_log(&log, &shown, scenario)?;
    Ok(Input {
        e_q_dot_bands: r.e_q_dot_bands,
        u_squared_integral: r.u_squared_integral,
        termination: "log".into(),
        ended_at: None,
        label: file
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "log".into()),
        source: shown,
        robot: Some(scenario.robot().to_string()),
        bounds: r.bounds,
        table: r.table,
    })
}

/// A robot log recomputed with its scenario ([`recompute_log`]).
pub struct RecomputedLog {
    /// The run's columns that a log can give.
    pub table: Table,
    /// 2λ/K_d,i per joint and λ, when the law has them.
    pub bounds: Option<(Vec<f64>, f64)>,
    /// Per joint: the band 2λ/K_d,i and the last time ė_q,i was outside it.
    pub e_q_dot_bands: Option<Vec<(f64, Option<f64>)>>,
    /// ∫‖u‖² dt, when the log has the torques.
    pub u_squared_integral: Option<f64>,
}

/// The columns of a run recomputed from a robot log's t and q (and q̇, s if present) with
/// `scenario`; `shown` names the log in messages.
pub fn recompute_log(
    log: &Table,
    shown: &str,
    scenario: &Scenario,
) -> anyhow::Result<RecomputedLog> {
    for name in &log.names {
        if name.ends_with("_deg") || name.ends_with("_ms") || name.ends_with("_mm") {
            bail!(
                "{shown}: column '{name}': units: a log holds SI units and radians in columns named t, q1.., q_dot1.., u1.. (convert it)"
            );
        }
    }
    let n = scenario.n();
    let t = check_time(shown, log)?;
    let found = log.joints();
    if found != n {
        bail!(
            "{shown}: joint counts differ: the log has q1..q{found}, the scenario's robot {} has {n} joints",
            scenario.robot()
        );
    }
    let q_cols: Vec<&[f64]> = (1..=n)
        .map(|i| log.get(&format!("q{i}")).unwrap())
        .collect();
    let q_dot_cols: Option<Vec<&[f64]>> = (1..=n).map(|i| log.get(&format!("q_dot{i}"))).collect();
    let rows = log.rows();
    // The scenario's own closed loop evaluated at the log's states: the same tick code a run
    // executes.
    let mut sim = scenario.simulation();
    let cl = sim.closed_loop_mut();
    let layout = cl.layout;
    let s_start = cl.path.domain().s_start;
    let signals = cl.controller.signals();
    // Under the orthogonal projection s(0) is the closest point to the log's first p, and each
    // row continues from the previous row's projection.
    let q_first: Vec<f64> = q_cols.iter().map(|c| c[0]).collect();
    let mut x = cl.initial_state(&q_first, scenario.q_dot0(), scenario.duration());
    let orthogonal = cl.projection == frenet_control::Projection::Orthogonal;
    let names = frenet_sim::recorder::columns(n, &signals, cl.axis_goal().is_some());
    // What a log cannot give: the law's integrated states (e_q, K, ‖E‖ of λ-tracking), the
    // applied torque; u comes from the log when it has it.
    let mut drop: Vec<bool> = vec![false; names.len()];
    let mut k = frenet_sim::recorder::signals_start(n);
    for sig in &signals {
        for _ in 0..sig.width(n) {
            drop[k] = sig.stateful;
            k += 1;
        }
    }
    for (d, name) in drop.iter_mut().zip(&names) {
        *d |= name.starts_with("u_applied");
    }
    let u_from_log: Vec<Option<&[f64]>> = (1..=n).map(|i| log.get(&format!("u{i}"))).collect();
    let mut cols: Vec<Vec<f64>> = vec![Vec::with_capacity(rows); names.len()];
    for r in 0..rows {
        let tr = t[r];
        let s = match log.get("s") {
            Some(s) => s[r],
            None if orthogonal => {
                if r == 0 {
                    x[layout.s()]
                } else {
                    cl.s
                }
            }
            None => s_start + cl.path.profile().s_at(tr),
        };
        for i in 0..n {
            x[layout.q().start + i] = q_cols[i][r];
            x[layout.q_dot().start + i] = match &q_dot_cols {
                Some(c) => c[i][r],
                None => {
                    // Differences of q on the log's own grid (central inside, one-sided at the ends).
                    let (a, b) = (r.saturating_sub(1), (r + 1).min(rows - 1));
                    (q_cols[i][b] - q_cols[i][a]) / (t[b] - t[a])
                }
            };
        }
        x[layout.s()] = s;
        cl.control(tr, &x);
        if let Some(f) = cl.projection_failure {
            bail!("{shown}: at t = {tr} s: {f}");
        }
        let mut k = 0;
        frenet_sim::recorder::row_into(tr, &x, cl, |v| {
            cols[k].push(v);
            k += 1;
        });
    }
    let mut out = Table::default();
    for ((name, mut c), dropped) in names.into_iter().zip(cols).zip(drop) {
        if dropped {
            continue;
        }
        if let Some(i) = name
            .strip_prefix('u')
            .and_then(|j| j.parse::<usize>().ok())
            .filter(|&j| (1..=n).contains(&j))
        {
            match u_from_log[i - 1] {
                Some(u) => c.copy_from_slice(u),
                None => continue, // no torques in the log
            }
        }
        out.push(name, c);
    }
    let band = |column: &str| -> Option<f64> {
        signals.iter().find_map(|sig| {
            let b = sig.bound.as_ref()?;
            sig.columns(n)
                .iter()
                .position(|c| c == column)
                .map(|k| b[k])
        })
    };
    let k_d = (1..=n)
        .map(|i| band(&format!("e_q_dot{i}")))
        .collect::<Option<Vec<f64>>>();
    // The band times and ∫‖u‖² dt from the log's own samples, as summary.json has them for a run.
    let e_q_dot_bands = k_d.as_ref().map(|v| {
        v.iter()
            .enumerate()
            .map(|(i, &bound)| {
                let e = out.col(&format!("e_q_dot{}", i + 1));
                let last = t.iter().zip(&e).rev().find(|(_, x)| x.abs() > bound);
                (bound, last.map(|(&t, _)| t))
            })
            .collect()
    });
    let u: Option<Vec<Vec<f64>>> = (1..=n)
        .map(|i| out.get(&format!("u{i}")).map(<[f64]>::to_vec))
        .collect();
    let u_squared_integral = u.map(|u| u_squared_integral(t, &u));
    let bounds = match (k_d, band("E_norm")) {
        (Some(v), Some(l)) => Some((v, l)),
        _ => None,
    };
    Ok(RecomputedLog {
        table: out,
        bounds,
        e_q_dot_bands,
        u_squared_integral,
    })
}

/// Whether two recorded robots (a built-in name or a URDF path, as summary.json and the
/// scenario give them) are the same: the same text, or URDF files that are the same file
/// (`arm.urdf` and `sub/../arm.urdf`) or hold the same text (a copy). A path that cannot be
/// read here (a run made elsewhere) is compared as text only.
fn same_robot(a: &str, b: &str) -> bool {
    if a == b {
        return true;
    }
    let (pa, pb) = (Path::new(a), Path::new(b));
    if !(pa.is_file() && pb.is_file()) {
        return false;
    }
    if let (Ok(ca), Ok(cb)) = (pa.canonicalize(), pb.canonicalize())
        && ca == cb
    {
        return true;
    }
    matches!((std::fs::read(pa), std::fs::read(pb)), (Ok(x), Ok(y)) if x == y)
}

/// ∫‖u‖² dt by the trapezoidal rule on the samples' own times (a log's grid may vary).
fn u_squared_integral(t: &[f64], u: &[Vec<f64>]) -> f64 {
    let sq = |k: usize| u.iter().map(|c| c[k] * c[k]).sum::<f64>();
    (1..t.len())
        .map(|k| 0.5 * (sq(k - 1) + sq(k)) * (t[k] - t[k - 1]))
        .sum()
}

fn median_dt(t: &[f64]) -> f64 {
    let mut d: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    d.sort_by(f64::total_cmp);
    d[d.len() / 2]
}

/// How many times more samples than the longest input has the common grid may have: more means
/// times far from evenly spaced (the grid follows the median sample period).
const MAX_GRID_PER_ROW: f64 = 100.0;

/// The common time grid on [t0, t1] of inputs with the times `times` (each strictly
/// increasing, at least 2 samples): the coarsest of their median sample periods, snapped to
/// whole nanoseconds so that a grid of k·dt reproduces the recorded times exactly. Returns the
/// grid and its period. Refuses a period below 1 ns and a grid larger than a run may record
/// ([`frenet_sim::scenario::MAX_SAMPLES`]) or [`MAX_GRID_PER_ROW`] times the longest input, so
/// that a few rows cannot ask for gigabytes.
pub fn common_grid(times: &[Vec<f64>], t0: f64, t1: f64) -> anyhow::Result<(Vec<f64>, f64)> {
    let median = times.iter().map(|t| median_dt(t)).fold(0.0, f64::max);
    let dt = (median * 1e9).round() / 1e9;
    if !(dt > 0.0 && dt.is_finite()) {
        bail!(
            "column 't': the median sample period is {median:e} s, expected a finite period of at least 1 ns"
        );
    }
    let samples = (t1 - t0) / dt + 1e-6;
    let what = format!(
        "[{t0:e}, {t1:e}] s every {dt:e} s (the median sample period) gives {samples:.3e} samples"
    );
    let max = frenet_sim::scenario::MAX_SAMPLES;
    if samples.is_nan() || samples >= max {
        bail!("column 't': {what}, more than the {max:e} a run may record");
    }
    let rows = times.iter().map(Vec::len).max().unwrap_or(0);
    if samples > MAX_GRID_PER_ROW * rows as f64 {
        bail!(
            "column 't': {what}, more than {MAX_GRID_PER_ROW} times the {rows} rows of the longest input: its times are far from evenly spaced"
        );
    }
    let samples = samples.floor() as usize + 1;
    Ok(((0..samples).map(|k| t0 + k as f64 * dt).collect(), dt))
}

/// Linear interpolation of (t, y) at `grid` (t increasing, grid inside [t0, t_end]).
fn resample(t: &[f64], y: &[f64], grid: &[f64]) -> Vec<f64> {
    let mut j = 0;
    grid.iter()
        .map(|&g| {
            while j + 2 < t.len() && t[j + 1] <= g {
                j += 1;
            }
            let (t0, t1) = (t[j], t[j + 1]);
            let w = ((g - t0) / (t1 - t0)).clamp(0.0, 1.0);
            if w == 0.0 {
                y[j]
            } else if w == 1.0 {
                y[j + 1]
            } else {
                y[j] + w * (y[j + 1] - y[j])
            }
        })
        .collect()
}

/// Max |x| and RMS of x over t ≥ from; both null when no sample lies there (an input that
/// ended before `from`).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Stat {
    pub from: f64,
    pub samples: usize,
    pub max_abs: Option<f64>,
    pub rms: Option<f64>,
}

impl Stat {
    /// "max" or "RMS" as a table cell: `fmt` of the value scaled by `scale`, "—" for an empty
    /// window.
    fn cell(&self, max: bool, scale: f64, fmt: impl Fn(f64) -> String) -> String {
        match if max { self.max_abs } else { self.rms } {
            Some(v) => fmt(v * scale),
            None => "—".into(),
        }
    }
}

fn stats(t: &[f64], x: &[f64]) -> Vec<Stat> {
    std::iter::once(0.0)
        .chain(WINDOWS)
        .map(|from| {
            let (mut m, mut sq, mut k) = (0.0_f64, 0.0, 0);
            for (&ti, &xi) in t.iter().zip(x) {
                if ti >= from {
                    m = m.max(xi.abs());
                    sq += xi * xi;
                    k += 1;
                }
            }
            Stat {
                from,
                samples: k,
                max_abs: (k > 0).then_some(m),
                rms: (k > 0).then(|| (sq / k as f64).sqrt()),
            }
        })
        .collect()
}
#[derive(Serialize)]
struct SignalStats {
    name: String,
    /// The first two inputs and their difference a − b (what compare.json held when compare
    /// took two inputs); left out when either lacks the signal.
    #[serde(skip_serializing_if = "Option::is_none")]
    a: Option<Vec<Stat>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    b: Option<Vec<Stat>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    diff: Option<Vec<Stat>>,
    /// Per input, in order; null where the input lacks the signal.
    inputs: Vec<Option<Vec<Stat>>>,
    /// Per input, its difference to the first input (X − first); null for the first and where
    /// either lacks the signal.
    vs_first: Vec<Option<Vec<Stat>>>,
}

#[derive(Serialize)]
struct CompareJson<'a> {
    a: InputJson<'a>,
    b: InputJson<'a>,
    inputs: Vec<InputJson<'a>>,
    grid: Grid,
    signals: Vec<SignalStats>,
}

#[derive(Clone, Serialize)]
struct InputJson<'a> {
    label: &'a str,
    source: &'a str,
    robot: Option<&'a str>,
    /// "solid", "dashed", … and the palette colour in the figures.
    style: &'static str,
    color: &'static str,
    summary: &'a Row,
}

/// One input's row of the printed table, from its own samples (not the common grid).
#[derive(Serialize)]
struct Row {
    /// Peak ‖e_d‖ [m] and the first time it is reached [s].
    peak_e_d_norm: f64,
    peak_time: f64,
    /// Max and RMS of ‖e_d‖ over t ≥ 1 s [m].
    e_d_norm_after_1s: Stat,
    /// Per joint: the band on ė_q,i [rad/s] and the last time |ė_q,i| exceeded it [s] (null:
    /// never); null when the input's law claims no band.
    e_q_dot_bands: Option<Vec<BandJson>>,
    /// Max |u_i| per joint [N·m]; null without torques (a log without u columns).
    u_max_abs: Option<Vec<f64>>,
    /// ∫‖u‖² dt [N²·m²·s].
    u_squared_integral: Option<f64>,
    termination: String,
}

#[derive(Serialize)]
struct BandJson {
    bound: f64,
    last_exceeded: Option<f64>,
}

/// From the start of ‖e_d‖'s window "t ≥ 1 s" in `stats`.
const AFTER_1S: usize = 2;

fn row(inp: &Input, n: usize) -> Row {
    let t = inp.table.col("t");
    let e = inp.table.col("e_d_norm");
    let (mut peak, mut peak_time) = (f64::NEG_INFINITY, f64::NAN);
    for (&ti, &ei) in t.iter().zip(&e) {
        if ei > peak {
            (peak, peak_time) = (ei, ti);
        }
    }
    let u_max_abs: Option<Vec<f64>> = (1..=n)
        .map(|i| {
            let u = inp.table.get(&format!("u{i}"))?;
            Some(u.iter().fold(0.0_f64, |m, x| m.max(x.abs())))
        })
        .collect();
    Row {
        peak_e_d_norm: peak,
        peak_time,
        e_d_norm_after_1s: stats(&t, &e)[AFTER_1S],
        e_q_dot_bands: inp.e_q_dot_bands.as_ref().map(|v| {
            v.iter()
                .map(|&(bound, last_exceeded)| BandJson {
                    bound,
                    last_exceeded,
                })
                .collect()
        }),
        u_max_abs,
        u_squared_integral: inp.u_squared_integral,
        termination: inp.termination.clone(),
    }
}

#[derive(Serialize)]
struct Grid {
    t0: f64,
    t1: f64,
    dt: f64,
    samples: usize,
}

/// A, B, C, … for the k-th input.
fn letter(k: usize) -> String {
    if k < 26 {
        char::from(b'A' + k as u8).to_string()
    } else {
        format!("#{}", k + 1)
    }
}

fn style_name(style: LineStyle) -> &'static str {
    match style {
        LineStyle::Solid => "solid",
        LineStyle::Dashed => "dashed",
        LineStyle::LongDashed => "long-dashed",
        LineStyle::Dotted => "dotted",
    }
}

/// The Okabe–Ito names of frenet_report's palette.
fn color_name(k: usize) -> &'static str {
    [
        "blue",
        "vermillion",
        "bluish green",
        "reddish purple",
        "orange",
        "sky blue",
        "black",
        "yellow",
    ][k % 8]
}

/// Rows of cells as aligned text: the first column left, the others right.
fn aligned(rows: &[Vec<String>]) -> String {
    let cols = rows.iter().map(Vec::len).max().unwrap_or(0);
    let width: Vec<usize> = (0..cols)
        .map(|c| {
            rows.iter()
                .filter_map(|r| r.get(c))
                .map(|s| s.chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    let mut text = String::new();
    for r in rows {
        for (c, cell) in r.iter().enumerate() {
            let pad = " ".repeat(width[c] - cell.chars().count());
            if c == 0 {
                text += &format!("{cell}{pad}");
            } else {
                text += &format!("  {pad}{cell}");
            }
        }
        text += "\n";
    }
    text
}

pub fn run(args: CompareArgs, out: &mut dyn Write) -> anyhow::Result<u8> {
    let count = args.inputs.len();
    if count < 2 {
        bail!("expected at least two inputs (run directories or logs), found {count}");
    }
    // Refused before anything is read.
    let formats = figures::formats_of_flag(&args.figures)?;
    if !args.labels.is_empty() {
        if args.labels.len() != count {
            bail!(
                "--labels: expected {count} labels, one per input, found {} ({:?})",
                args.labels.len(),
                args.labels
            );
        }
        if args.labels.iter().any(|l| l.trim().is_empty()) {
            bail!(
                "--labels: expected {count} non-empty labels, found {:?}",
                args.labels
            );
        }
    }
    let scenario = args
        .scenario
        .as_deref()
        .map(Scenario::from_file)
        .transpose()?;
    let load = |p: &Path| {
        if p.is_dir() {
            load_run_dir(p)
        } else if p.exists() {
            load_log(p, scenario.as_ref())
        } else {
            bail!("{}: no such run directory or log file", p.display())
        }
    };
    let mut inputs: Vec<Input> = args
        .inputs
        .iter()
        .map(|p| load(p))
        .collect::<anyhow::Result<_>>()?;
    for (inp, label) in inputs.iter_mut().zip(&args.labels) {
        inp.label = label.clone();
    }
    // Equal labels are told apart by the input's letter.
    for k in 1..count {
        if inputs[..k].iter().any(|e| e.label == inputs[k].label) {
            inputs[k].label = format!("{} ({})", inputs[k].label, letter(k));
        }
    }
    // Refusals: robots, joint counts, time ranges.
    if let Some(s) = &scenario {
        for inp in &inputs {
            if let Some(r) = &inp.robot
                && !same_robot(r, s.robot())
            {
                bail!(
                    "{}: robots differ: it ran on '{r}', the scenario is for '{}'",
                    inp.source,
                    s.robot()
                );
            }
        }
    }
    let a = &inputs[0];
    let a_robot = a.robot.clone();
    for b in &inputs[1..] {
        if let (Some(ra), Some(rb)) = (&a.robot, &b.robot)
            && !same_robot(ra, rb)
        {
            bail!(
                "robots differ: {} ran on '{ra}', {} on '{rb}'",
                a.source,
                b.source
            );
        }
    }
    let n = a.table.joints();
    for b in &inputs[1..] {
        if n != b.table.joints() {
            bail!(
                "joint counts differ: {} has {n} joints, {} has {}",
                a.source,
                b.source,
                b.table.joints()
            );
        }
    }
    let times: Vec<Vec<f64>> = inputs.iter().map(|i| i.table.col("t")).collect();
    if times.iter().any(|t| t.len() < 2) {
        bail!("each input needs at least 2 samples");
    }
    let t0 = times.iter().map(|t| t[0]).fold(f64::NEG_INFINITY, f64::max);
    let t1 = times
        .iter()
        .map(|t| t[t.len() - 1])
        .fold(f64::INFINITY, f64::min);
    let range = |t: &[f64]| format!("[{:.3}, {:.3}] s", t[0], t[t.len() - 1]);
    let ranges = || {
        inputs
            .iter()
            .zip(&times)
            .map(|(i, t)| format!("{} covers {}", i.source, range(t)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if t1 <= t0 {
        bail!("time ranges do not overlap: {}", ranges());
    }
    let span = |t: &[f64]| t[t.len() - 1] - t[0];
    if !args.overlap_only && times.iter().any(|t| (t1 - t0) < 0.9 * span(t)) {
        bail!(
            "time ranges differ: {}; the overlap [{t0:.3}, {t1:.3}] s is under 90 % of one of them (pass --overlap-only to compare on it)",
            ranges()
        );
    }
    let (grid, dt) = common_grid(&times, t0, t1).with_context(|| {
        let sources: Vec<&str> = inputs.iter().map(|i| i.source.as_str()).collect();
        format!("comparing {}", sources.join(", "))
    })?;
    let samples = grid.len();
    // Every input keeps its own columns (K and ‖E‖ only where its law has them).
    let resampled: Vec<Table> = inputs
        .iter()
        .zip(&times)
        .map(|(inp, t)| {
            let mut tab = Table::default();
            for name in &inp.table.names {
                let y = inp.table.get(name).unwrap();
                tab.push(
                    name.clone(),
                    if name == "t" {
                        grid.clone()
                    } else {
                        resample(t, y, &grid)
                    },
                );
            }
            tab
        })
        .collect();

    let mut names: Vec<String> = ["e_d_norm", "e_d1", "e_d2", "e_d3"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    for prefix in ["e_q_dot", "u", "q"] {
        names.extend((1..=n).map(|i| format!("{prefix}{i}")));
    }
    let mut signals = Vec::new();
    for name in &names {
        let cols: Vec<Option<&[f64]>> = resampled.iter().map(|r| r.get(name)).collect();
        // The first input is the reference: a signal it lacks, or that no other input has, is
        // not compared.
        let Some(first) = cols[0] else { continue };
        if cols[1..].iter().all(Option::is_none) {
            continue;
        }
        let per_input: Vec<Option<Vec<Stat>>> =
            cols.iter().map(|c| c.map(|x| stats(&grid, x))).collect();
        let vs_first: Vec<Option<Vec<Stat>>> = cols
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let x = c.filter(|_| k > 0)?;
                let d: Vec<f64> = x.iter().zip(first).map(|(p, q)| p - q).collect();
                Some(stats(&grid, &d))
            })
            .collect();
        // a − b = −(b − a): the same max |·| and RMS.
        let diff = cols[1].map(|b| {
            let d: Vec<f64> = first.iter().zip(b).map(|(p, q)| p - q).collect();
            stats(&grid, &d)
        });
        signals.push(SignalStats {
            name: name.clone(),
            a: per_input[0].clone(),
            b: per_input[1].clone(),
            diff,
            inputs: per_input,
            vs_first,
        });
    }

    let dir = match &args.out {
        Some(d) => d.clone(),
        None => {
            let labels: Vec<&str> = inputs.iter().map(|i| i.label.as_str()).collect();
            crate::outdir::default_result_dir(&format!("compare-{}", labels.join("-vs-")))?
        }
    };
    let staged = StagedDir::create(&dir, args.force, "compare.json")?;
    let rows: Vec<Row> = inputs.iter().map(|i| row(i, n)).collect();
    let styles: Vec<(LineStyle, usize)> = (0..count).map(frenet_report::overlay_style).collect();
    let input_json: Vec<InputJson> = inputs
        .iter()
        .zip(&rows)
        .zip(&styles)
        .map(|((i, r), &(style, color))| InputJson {
            label: &i.label,
            source: &i.source,
            robot: i.robot.as_deref(),
            style: style_name(style),
            color: color_name(color),
            summary: r,
        })
        .collect();
    let json = CompareJson {
        a: input_json[0].clone(),
        b: input_json[1].clone(),
        inputs: input_json,
        grid: Grid {
            t0,
            t1,
            dt,
            samples,
        },
        signals,
    };
    let path = staged.path().join("compare.json");
    std::fs::write(&path, serde_json::to_string_pretty(&json)? + "\n")
        .with_context(|| format!("cannot write {}", path.display()))?;
    if !args.no_plots {
        // The bands drawn are those of the first input whose law claims them.
        let bounds = inputs.iter().find_map(|i| i.bounds.clone());
        let (bound_v, lambda) = bounds.unwrap_or((vec![f64::NAN; n], f64::NAN));
        let bound = |i: usize| bound_v[i];
        let runs: Vec<RunSeries> = inputs
            .iter()
            .zip(&resampled)
            .zip(&styles)
            .map(|((i, rec), &(style, color))| RunSeries {
                label: &i.label,
                rec,
                style,
                color,
                ended_early: i.ended_at.map(|t| (t, i.termination.as_str())),
            })
            .collect();
        // Joint groups from the scenario's model, else from A's built-in robot; a URDF run
        // compared without --scenario is grouped as a model without effort limits.
        let model = match &scenario {
            Some(s) => Some(s.model().clone()),
            None => a_robot
                .as_deref()
                .and_then(|r| frenet_robot::Model::builtin(r).ok()),
        };
        let joints = match &model {
            Some(m) if m.joints().len() == n => {
                crate::joint_groups::JointAxes::of_model(m.joints())
            }
            _ => crate::joint_groups::JointAxes::unrated(n),
        };
        // A law's own signals only with --scenario (whose law replays the logs); runs of
        // different laws share only the fixed figures.
        let signals = scenario
            .as_ref()
            .map(|s| s.controller().signals())
            .unwrap_or_default();
        let law = figures::LawFigures {
            bound: &bound,
            lambda,
            signals: &signals,
        };
        figures::write_all(staged.path(), &runs, &joints, &law, 1.0, formats)?;
    }
    let final_dir = staged.commit()?;

    for (k, i) in json.inputs.iter().enumerate() {
        writeln!(
            out,
            "{} = {} ({}), {}, {}",
            letter(k),
            i.label,
            i.source,
            i.style,
            i.color
        )?;
    }
    writeln!(
        out,
        "common grid: t in [{t0:.3}, {t1:.3}] s every {dt} s ({samples} samples)"
    )?;
    writeln!(out)?;
    write!(out, "{}", summary_table(&inputs, &rows, n))?;
    for w in [0_usize, AFTER_1S] {
        let from = if w == 0 { 0.0 } else { WINDOWS[w - 1] };
        if t1 < from {
            writeln!(out)?;
            writeln!(
                out,
                "t ≥ {from} s: no common sample (the common grid ends at {t1:.3} s)"
            )?;
            continue;
        }
        let mut header = vec![format!("t ≥ {from} s")];
        for k in 0..count {
            header.push(format!("{} max", letter(k)));
            header.push(format!("{} RMS", letter(k)));
        }
        for k in 1..count {
            header.push(format!("|A−{}| max", letter(k)));
            header.push(format!("RMS(A−{})", letter(k)));
        }
        let mut table = vec![header];
        for s in &json.signals {
            if s.name.starts_with('q') && !s.name.starts_with("q_dot") {
                continue;
            }
            let cell = |st: &Option<Vec<Stat>>, max: bool| match st {
                Some(v) => v[w].cell(max, 1.0, |x| format!("{x:.4e}")),
                None => "—".into(),
            };
            let mut r = vec![s.name.clone()];
            for st in &s.inputs {
                r.push(cell(st, true));
                r.push(cell(st, false));
            }
            for st in &s.vs_first[1..] {
                r.push(cell(st, true));
                r.push(cell(st, false));
            }
            table.push(r);
        }
        writeln!(out)?;
        write!(out, "{}", aligned(&table))?;
    }
    writeln!(out)?;
    writeln!(out, "results in {}", final_dir.display())?;
    Ok(0)
}

/// The table of one row per input: peak ‖e_d‖, ‖e_d‖ after 1 s, the ė_q bands, the torques,
/// the termination.
fn summary_table(inputs: &[Input], rows: &[Row], n: usize) -> String {
    let mut table = vec![vec![
        "input".to_string(),
        "peak ‖e_d‖ [mm]".into(),
        "at t [s]".into(),
        "max ‖e_d‖ t≥1 s [mm]".into(),
        "RMS ‖e_d‖ t≥1 s [mm]".into(),
        format!("ė_q,i last out of band [s], i = 1..{n}"),
        format!("max |u_i| [N·m], i = 1..{n}"),
        "∫‖u‖² dt [N²m²s]".into(),
        "termination".into(),
    ]];
    for (k, (inp, r)) in inputs.iter().zip(rows).enumerate() {
        let bands = match &r.e_q_dot_bands {
            Some(v) => v
                .iter()
                .map(|b| match b.last_exceeded {
                    Some(t) => format!("{t:.3}"),
                    None => "never".into(),
                })
                .collect::<Vec<_>>()
                .join(" "),
            None => "—".into(),
        };
        let u_max = match &r.u_max_abs {
            Some(v) => v
                .iter()
                .map(|u| format!("{u:.2}"))
                .collect::<Vec<_>>()
                .join(" "),
            None => "—".into(),
        };
        table.push(vec![
            format!("{} {}", letter(k), inp.label),
            format!("{:.4}", r.peak_e_d_norm * 1e3),
            format!("{:.3}", r.peak_time),
            r.e_d_norm_after_1s.cell(true, 1e3, |x| format!("{x:.4}")),
            r.e_d_norm_after_1s.cell(false, 1e3, |x| format!("{x:.4}")),
            bands,
            u_max,
            r.u_squared_integral
                .map_or_else(|| "—".into(), |v| format!("{v:.1}")),
            r.termination.clone(),
        ]);
    }
    aligned(&table)
}
