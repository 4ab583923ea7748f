//! `frenet view RUN [RUN2 …]`: the 3D replay of runs as one self-contained `view.html`
//! (docs/view.md; the page is built by frenet-view).

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use frenet_robot::Model;
use frenet_view::{ViewOptions, ViewRun};

use crate::table::Table;

/// Arguments of `frenet view`.
#[derive(Debug, clap::Args)]
pub struct ViewArgs {
    /// Run directories (with timeseries.csv and summary.json) or recorded robot logs (CSV with
    /// t, q1..qn; needs --scenario), overlaid in the compare colours, the first drawn opaque.
    #[arg(required = true, num_args = 1..)]
    pub runs: Vec<PathBuf>,
    /// The scenario a recorded log came from (its robot and path; p, r, s, e_d and ė_q are
    /// recomputed from q as `frenet compare` does).
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// The page to write [default: RUN/view.html for one run, out/view-<A>-vs-<B>…/view.html
    /// for several].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace an existing page.
    #[arg(long)]
    pub force: bool,
    /// Labels of the runs, comma-separated, one per run [default: the scenario names].
    #[arg(long, value_delimiter = ',', num_args = 1..)]
    pub labels: Vec<String>,
    /// Simulated time between displayed frames [s].
    #[arg(long, allow_negative_numbers = true, default_value_t = ViewOptions::default().frame_step)]
    pub frame_step: f64,
    /// At most this many frames per run (a longer run gets a larger step).
    #[arg(long, allow_negative_numbers = true, default_value_t = ViewOptions::default().max_frames)]
    pub max_frames: usize,
}

/// A run directory loaded for the replay.
pub struct LoadedRun {
    pub label: String,
    pub table: Table,
    pub model: Model,
    pub urdf: Option<String>,
    pub path: Option<std::sync::Arc<frenet_path::Path>>,
    pub bands: Vec<(String, f64)>,
}

/// Loads a recorded robot log with the scenario it came from: the columns of a run recomputed
/// from its t and q (`frenet compare`'s replay through the scenario's own loop).
pub fn load_log(file: &Path, scenario: Option<&frenet_sim::Scenario>) -> anyhow::Result<LoadedRun> {
    let shown = file.display().to_string();
    let Some(scenario) = scenario else {
        bail!(
            "{shown} is a recorded log: pass --scenario FILE (the scenario it came from) so that its robot and path are known"
        );
    };
    let log = Table::read_csv(file)?;
    let r = crate::cmd::compare::recompute_log(&log, &shown, scenario)?;
    let mut bands = Vec::new();
    if let Some((k_d, lambda)) = &r.bounds {
        bands.extend(
            k_d.iter()
                .enumerate()
                .map(|(i, b)| (format!("e_q_dot{}", i + 1), *b)),
        );
        bands.push(("E_norm".to_string(), *lambda));
    }
    let urdf = match Model::builtin_urdf(scenario.robot()) {
        Some(t) => Some(t.to_string()),
        None => std::fs::read_to_string(scenario.robot()).ok(),
    };
    Ok(LoadedRun {
        label: file
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "log".into()),
        table: r.table,
        model: scenario.model().clone(),
        urdf,
        path: Some(scenario.built_path().clone()),
        bands,
    })
}

/// The model a summary names: a built-in robot, else the URDF file it was loaded from.
fn load_model(
    summary: &Path,
    robot: &str,
    tip: Option<&str>,
) -> anyhow::Result<(Model, Option<String>)> {
    if frenet_robot::BUILTIN_ROBOTS.contains(&robot) {
        let model = Model::builtin(robot)
            .with_context(|| format!("{}: scenario.robot '{robot}'", summary.display()))?;
        return Ok((model, Model::builtin_urdf(robot).map(str::to_string)));
    }
    let file = Path::new(robot);
    let text = std::fs::read_to_string(file).with_context(|| {
        format!(
            "{}: scenario.robot: cannot read the URDF '{robot}' the run was made with",
            summary.display()
        )
    })?;
    let model = Model::from_urdf_str(&text, tip)
        .with_context(|| format!("{}: scenario.robot '{robot}'", summary.display()))?;
    Ok((model, Some(text)))
}

/// Loads a run directory: its columns, its model, its path and the bands its law claimed.
pub fn load_run(dir: &Path) -> anyhow::Result<LoadedRun> {
    let csv = dir.join("timeseries.csv");
    let summary = dir.join("summary.json");
    if !csv.is_file() || !summary.is_file() {
        bail!(
            "{}: not a run directory (expected timeseries.csv and summary.json in it)",
            dir.display()
        );
    }
    let table = Table::read_csv(&csv)?;
    let text = std::fs::read_to_string(&summary)
        .with_context(|| format!("cannot read {}", summary.display()))?;
    let json: serde_json::Value = serde_json::from_str(&text)
        .with_context(|| format!("{}: not valid JSON", summary.display()))?;
    let sc = &json["scenario"];
    let Some(robot) = sc["robot"].as_str() else {
        bail!(
            "{}: scenario.robot: expected the robot's name or URDF path (a string)",
            summary.display()
        );
    };
    let (model, urdf) = load_model(&summary, robot, sc["tip"].as_str())?;
    // The path as the run resolved it; without it the page draws the recorded r and no frame.
    let path = match serde_json::from_value::<frenet_path::PathSpec>(sc["path"].clone()) {
        Ok(spec) => match spec.build() {
            Ok(p) => Some(std::sync::Arc::new(p)),
            Err(e) => {
                eprintln!(
                    "warning: {}: scenario.path: {e}; the page shows the recorded r only",
                    summary.display()
                );
                None
            }
        },
        Err(e) => {
            eprintln!(
                "warning: {}: scenario.path: {e}; the page shows the recorded r only",
                summary.display()
            );
            None
        }
    };
    let bands = json["metrics"]["bands"]
        .as_array()
        .map(|bs| {
            bs.iter()
                .filter_map(|b| Some((b["column"].as_str()?.to_string(), b["bound"].as_f64()?)))
                .collect()
        })
        .unwrap_or_default();
    Ok(LoadedRun {
        label: sc["name"].as_str().unwrap_or("run").to_string(),
        table,
        model,
        urdf,
        path,
        bands,
    })
}

/// Writes the page for `runs` to `file` (refused if it exists, unless `force`); returns its size [bytes].
pub fn write_page(
    file: &Path,
    runs: &[LoadedRun],
    opts: &ViewOptions,
    force: bool,
) -> anyhow::Result<usize> {
    if file.exists() && !force {
        bail!("{}: exists (pass --force to replace it)", file.display());
    }
    if file.is_dir() {
        bail!(
            "{}: is a directory; --out names the page's file",
            file.display()
        );
    }
    let view_runs: Vec<ViewRun> = runs
        .iter()
        .map(|r| ViewRun {
            label: r.label.clone(),
            model: &r.model,
            urdf: r.urdf.clone(),
            names: &r.table.names,
            cols: &r.table.cols,
            path: r.path.as_deref(),
            bands: r.bands.clone(),
        })
        .collect();
    let html = frenet_view::render_html(&view_runs, opts)?;
    if let Some(parent) = file.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent)
            .with_context(|| format!("cannot create {}", parent.display()))?;
    }
    // Written beside and renamed, so that a failed write leaves no half page.
    let tmp = file.with_extension("html.partial");
    std::fs::write(&tmp, &html).with_context(|| format!("cannot write {}", tmp.display()))?;
    std::fs::rename(&tmp, file).with_context(|| format!("cannot write {}", file.display()))?;
    Ok(html.len())
}

pub fn run(args: ViewArgs, out: &mut dyn Write) -> anyhow::Result<u8> {
    if !(args.frame_step.is_finite() && args.frame_step > 0.0) {
        bail!(
            "--frame-step: expected a positive number of seconds, found {}",
            args.frame_step
        );
    }
    if args.max_frames < 3 {
        bail!(
            "--max-frames: expected at least 3, found {}",
            args.max_frames
        );
    }
    if !args.labels.is_empty() && args.labels.len() != args.runs.len() {
        bail!(
            "--labels: {} labels for {} runs (give one per run)",
            args.labels.len(),
            args.runs.len()
        );
    }
    let scenario = args
        .scenario
        .as_deref()
        .map(frenet_sim::Scenario::from_file)
        .transpose()?;
    let mut runs = args
        .runs
        .iter()
        .map(|d| {
            if d.is_file() {
                load_log(d, scenario.as_ref())
            } else {
                load_run(d)
            }
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    for (r, l) in runs.iter_mut().zip(&args.labels) {
        r.label = l.clone();
    }
    let file = match &args.out {
        Some(f) => f.clone(),
        None if runs.len() == 1 => args.runs[0].join("view.html"),
        None => {
            let labels: Vec<&str> = runs.iter().map(|r| r.label.as_str()).collect();
            crate::outdir::default_result_dir(&format!("view-{}", labels.join("-vs-")))?
                .join("view.html")
        }
    };
    let opts = ViewOptions {
        frame_step: args.frame_step,
        max_frames: args.max_frames,
    };
    let bytes = write_page(&file, &runs, &opts, args.force)?;
    writeln!(
        out,
        "wrote {} ({:.2} MB)",
        file.display(),
        bytes as f64 / 1e6
    )?;
    Ok(0)
}
