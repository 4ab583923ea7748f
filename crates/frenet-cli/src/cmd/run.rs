//! `frenet run [SCENARIO] [--out DIR]`: simulate a scenario and write its results.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use frenet_report::{FigureFormats, LineStyle};
use frenet_sim::csv_stream::CsvStream;
use frenet_sim::output::{Summary, TimeseriesFormat, write_timeseries};
use frenet_sim::{Override, RunResult, Scenario, simulate, simulate_streaming};

use crate::figures::{self, RunSeries};
use crate::outdir::StagedDir;

/// Arguments of `frenet run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Scenario file (TOML, see docs/scenario.md). Without it, the paper's case study on the
    /// built-in Kinova Gen3 (scenarios/paper-helix.toml).
    pub scenario: Option<PathBuf>,
    /// Output directory [default: out/<scenario name>/].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace an existing result directory.
    #[arg(long)]
    pub force: bool,
    /// Override `simulation.duration` [s] (e.g. a shortened run); the same as
    /// `--set simulation.duration=D`.
    #[arg(long, allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Override a scenario field before validation: `--set dotted.field=VALUE` (TOML value;
    /// a bare word is a string), repeatable, applied in order (docs/scenario.md).
    #[arg(long = "set", value_name = "FIELD=VALUE")]
    pub set: Vec<String>,
    /// Do not write plots (CSV and summary only).
    #[arg(long)]
    pub no_plots: bool,
    /// The files each figure is written as: `svg`, `png` or `svg,png`; the same as
    /// `--set output.figures=[…]` [default: the scenario's, else svg].
    #[arg(long, value_delimiter = ',', num_args = 1.., value_name = "FORMATS")]
    pub figures: Vec<String>,
    /// No progress bar and no table on stdout.
    #[arg(long, short)]
    pub quiet: bool,
    /// Also write the 3D replay view.html beside the figures (as `frenet view DIR`, docs/view.md).
    #[arg(long)]
    pub view: bool,
}

/// Loads the scenario named by the arguments (or the built-in paper case), applying the
/// overrides of `--set` (in order) and then `--duration`, through the scenario's validation.
pub fn load_scenario(
    file: Option<&Path>,
    duration: Option<f64>,
    set: &[String],
) -> anyhow::Result<Scenario> {
    let mut overrides = set
        .iter()
        .map(|s| Override::parse(s).map_err(|m| anyhow::anyhow!("--set {m}")))
        .collect::<anyhow::Result<Vec<Override>>>()?;
    if let Some(d) = duration {
        if !(d.is_finite() && d > 0.0) {
            bail!("--duration: expected a positive number of seconds, found {d}");
        }
        let mut o = Override::parse(&format!("simulation.duration={d:?}"))
            .map_err(|m| anyhow::anyhow!("--duration: {m}"))?;
        o.source = format!("--duration {d}");
        overrides.push(o);
    }
    let scenario = match file {
        Some(f) => Scenario::from_file_with(f, &overrides)?,
        None => Scenario::paper_with(&overrides)?,
    };
    scenario
        .warnings()
        .iter()
        .for_each(|w| eprintln!("warning: {w}"));
    Ok(scenario)
}

pub fn run(args: RunArgs, out: &mut dyn Write) -> anyhow::Result<u8> {
    let mut set = args.set.clone();
    if !args.figures.is_empty() {
        crate::figures::formats_of_flag(&args.figures)?;
        let list: Vec<String> = args.figures.iter().map(|f| format!("{f:?}")).collect();
        set.push(format!("output.figures=[{}]", list.join(",")));
    }
    let load = || load_scenario(args.scenario.as_deref(), args.duration, &set);
    let scenario = if args.quiet {
        load()
    } else {
        crate::path_progress::with_path_progress(load)
    }?;
    let dir = match &args.out {
        Some(d) => d.clone(),
        None => crate::outdir::default_result_dir(scenario.name())?,
    };
    // Refuse before running anything.
    let staged = StagedDir::create(&dir, args.force, "summary.json")?;

    let show_progress = !args.quiet && std::io::stderr().is_terminal();
    let bar = show_progress.then(|| {
        let bar = indicatif::ProgressBar::new((scenario.duration() * 1000.0).round() as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} simulating [{bar:40}] {msg} ({elapsed})",
            )
            .expect("static template")
            .progress_chars("=> "),
        );
        bar
    });
    let mut progress = |t: f64| {
        if let Some(b) = &bar {
            b.set_position((t * 1000.0).round() as u64);
            b.set_message(format!("t = {t:.2} s / {} s", scenario.duration()));
        }
    };
    // A CSV is written while the run goes on, by a thread on the other core (issue 17);
    // without figures nothing else reads the rows, so they are kept only until written.
    let plots = !args.no_plots && scenario.plots();
    let mut csv = match scenario.output_format() {
        TimeseriesFormat::Csv => {
            let path = staged.path().join(TimeseriesFormat::Csv.file_name());
            Some(if plots {
                CsvStream::create(&path)?
            } else {
                CsvStream::create_file_only(&path)?
            })
        }
        TimeseriesFormat::Parquet => None,
    };
    let result = match &mut csv {
        Some(csv) => simulate_streaming(&scenario, csv, &mut progress),
        None => simulate(&scenario, true, &mut progress),
    };
    if let Some(b) = bar {
        b.finish_and_clear();
    }

    write_results(staged.path(), &scenario, &result, plots, csv)?;
    if args.view {
        let run = crate::cmd::view::load_run(staged.path())?;
        let page = staged.path().join("view.html");
        crate::cmd::view::write_page(&page, &[run], &frenet_view::ViewOptions::default(), false)?;
    }
    let final_dir = staged.commit()?;
    if !args.quiet {
        print_table(out, &scenario, &result, &final_dir)?;
    } else if !result.termination.is_completed() {
        // Quiet, but how the run ended is not news to be kept quiet.
        eprintln!(
            "frenet run: ended early: {}; results in {}",
            result.termination,
            final_dir.display()
        );
    }
    Ok(if result.termination.is_completed() {
        0
    } else {
        3
    })
}

/// Writes the time series (timeseries.csv or .parquet), summary.json and the figures into `dir`.
/// `csv`: the timeseries.csv the run has been writing, to be completed (else it is written
/// here, in the scenario's format).
// Its own symbol, for tools/bench-output.sh's split of the instructions under callgrind.
#[inline(never)]
pub fn write_results(
    dir: &Path,
    scenario: &Scenario,
    result: &RunResult,
    plots: bool,
    csv: Option<CsvStream>,
) -> anyhow::Result<()> {
    let series = || match csv {
        Some(csv) => csv.finish(&result.recorder),
        None => write_timeseries(dir, &result.recorder, scenario.output_format()),
    };
    if !plots {
        // From outside rayon's pool the CSV is formatted on every worker.
        series()?;
        return write_summary_and_figures(dir, scenario, result, plots);
    }
    // The time series and the figures are independent: written side by side on rayon's
    // workers, the CSV streamed on one while the figures are drawn on the others.
    let (series, rest) = rayon::join(series, || {
        write_summary_and_figures(dir, scenario, result, plots)
    });
    series?;
    rest
}

fn write_summary_and_figures(
    dir: &Path,
    scenario: &Scenario,
    result: &RunResult,
    plots: bool,
) -> anyhow::Result<()> {
    let summary = dir.join("summary.json");
    let text = serde_json::to_string_pretty(&Summary::new(scenario, result))
        .context("cannot serialize the summary")?;
    std::fs::write(&summary, text + "\n")
        .with_context(|| format!("cannot write {}", summary.display()))?;
    if plots && result.recorder.rows() > 1 {
        // The bands the law claims (±2λ/K_d on ė_q, λ on ‖E‖), from the controller's signals.
        let m = &result.metrics;
        let band_of = |column: &str| m.bands.iter().find(|b| b.column == column).map(|b| b.bound);
        let bound = |i: usize| band_of(&format!("e_q_dot{}", i + 1)).unwrap_or(f64::NAN);
        let lambda = band_of("E_norm").unwrap_or(f64::NAN);
        let columns = crate::columns::RecordedColumns::new(&result.recorder);
        let runs = [RunSeries {
            label: scenario.name(),
            rec: &columns,
            style: LineStyle::Solid,
            color: 0,
            ended_early: (!result.termination.is_completed())
                .then(|| (result.termination.time, result.termination.kind.as_str())),
        }];
        let joints = crate::joint_groups::JointAxes::of_model(scenario.model().joints());
        let formats = FigureFormats::from_names(scenario.figures().iter().map(String::as_str))
            .context("[output] figures: validated by the scenario")?;
        let signals = scenario.controller().signals();
        let law = figures::LawFigures {
            bound: &bound,
            lambda,
            signals: &signals,
        };
        figures::write_all(dir, &runs, &joints, &law, 1.0, formats)?;
    }
    Ok(())
}

fn print_table(out: &mut dyn Write, s: &Scenario, r: &RunResult, dir: &Path) -> anyhow::Result<()> {
    let m = &r.metrics;
    let after1 = m.e_d_norm.after.iter().find(|w| w.from == 1.0);
    // The paper's figures only beside a run that reproduces its case (`reproduces` in the file)
    // with its law (not after `--set controller.dynamic.type=pid`).
    let reproduces_paper = s.reproduces() == Some(frenet_sim::reproduces::PAPER_SECTION_5)
        && matches!(
            s.dynamic(),
            frenet_sim::scenario::DynamicLaw::LambdaTracking { .. }
        );
    let paper = |text: &'static str| if reproduces_paper { text } else { "" };
    writeln!(
        out,
        "scenario     {} ({} s, {} joints)",
        s.name(),
        s.duration(),
        s.n()
    )?;
    writeln!(out, "termination  {}", r.termination)?;
    writeln!(
        out,
        "wall time    {:.3} s for the integration ({}× real time)",
        r.stats.wall_time,
        crate::numfmt::significant(r.stats.real_time_factor, 3)
    )?;
    writeln!(out)?;
    writeln!(
        out,
        "{:<44} {:>16} {:>28}",
        "quantity",
        "this run",
        paper("paper (section 5)")
    )?;
    writeln!(
        out,
        "{:<44} {:>13.4} mm {:>28}",
        "peak ‖e_d‖ (at t = {:.3} s)".replace("{:.3}", &format!("{:.3}", m.e_d_norm.peak_time)),
        m.e_d_norm.peak * 1e3,
        paper("slight initial deviation")
    )?;
    // A window without samples (a run that ended before it) is shown as "—".
    let mm = |v: Option<f64>| v.map_or_else(|| "—".to_string(), |v| format!("{:.4}", v * 1e3));
    if let Some(w) = after1 {
        writeln!(
            out,
            "{:<44} {:>13} mm {:>28}",
            "max ‖e_d‖ after 1 s",
            mm(w.max),
            paper("0.1–1 mm (experiment)")
        )?;
        writeln!(
            out,
            "{:<44} {:>13} mm {:>28}",
            "RMS ‖e_d‖ after 1 s",
            mm(w.rms),
            paper("smaller in simulation")
        )?;
    }
    let bands: Vec<&frenet_sim::metrics::BandMetrics> = m.bands_of("e_q_dot").collect();
    if let Some(first) = bands.first() {
        let within: Vec<String> = bands
            .iter()
            .enumerate()
            .map(|(i, v)| match v.last_exceeded {
                None => format!("{}:never", i + 1),
                Some(t) => format!("{}:{t:.2}s", i + 1),
            })
            .collect();
        writeln!(
            out,
            "{:<44} {:>16} {:>28}",
            "|ė_q,i| ≤ 2λ/K_d,i from (last exceeded)",
            "",
            format!("ball of radius {:.3} rad/s", first.bound)
        )?;
        writeln!(out, "  {}", within.join("  "))?;
    }
    if let (Some(k), frenet_sim::scenario::DynamicLaw::LambdaTracking { k0, .. }) =
        (m.signal("K"), &s.dynamic())
    {
        writeln!(
            out,
            "{:<44} {:>16.4} {:>28}",
            "K at the end",
            k.end,
            format!("K(0) = {k0}")
        )?;
    }
    // The tool's orientation relative to the path frame (docs/orientation.md).
    let o = &m.orientation;
    let deg = |v: f64| format!("{:.4}°", v.to_degrees());
    writeln!(
        out,
        "{:<44} {:>16} {:>28}",
        "max orientation drift ∠(R̃(0)ᵀR̃)",
        deg(o.drift_max),
        ""
    )?;
    if let Some(e) = o.error_max_after_1s {
        writeln!(
            out,
            "{:<44} {:>16} {:>28}",
            "max orientation error ∠(R̃R_0ᵀ) after 1 s",
            deg(e),
            ""
        )?;
    }
    if let Some(e) = o.axis_angle_max_after_1s {
        writeln!(
            out,
            "{:<44} {:>16} {:>28}",
            "max tool-axis angle after 1 s",
            deg(e),
            ""
        )?;
    }
    writeln!(
        out,
        "{:<44} {:>11.4} m/rad {:>28}",
        "min σ(L)",
        m.sigma_min,
        paper("≈ 0.126 (docs/reference.md)")
    )?;
    writeln!(out)?;
    writeln!(out, "results in {}", dir.display())?;
    Ok(())
}
